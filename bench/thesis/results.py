"""Reading one run's results.h5, and the small formatting helpers the reports share."""
import json
import math
import os
import sys

import numpy as np

try:
    import h5py
except ImportError:  # pragma: no cover
    sys.exit("h5py is needed: run with /usr/bin/python3")


class Run:
    def __init__(self, out, name):
        self.name = name
        self.path = os.path.join(out, "runs", name, "results.h5")
        if not os.path.exists(self.path) and os.path.exists(self.path + ".partial"):
            self.path += ".partial"
        self.f = h5py.File(self.path, "r")
        self.case = json.loads(self.f["case"][()].decode())
        r = self.f.get("run")
        a = r.attrs if r is not None else {}
        self.outcome = str(a.get("outcome", "crashed (no /run)"))
        self.reason = str(a.get("reason", ""))
        self.t_end = float(a.get("time", float("nan")))
        self.steps = int(a.get("steps", -1))
        self.wall = float(a.get("wall_seconds", float("nan")))
        self.psps = float(a.get("particle_steps_per_second", float("nan")))
        self.fluid = int(self.f.attrs.get("fluid_particles", 0))

    def status(self):
        s = self.outcome
        if self.outcome != "completed":
            a = self.f["run"].attrs if "run" in self.f else {}
            mon = str(a.get("monitor", ""))
            if mon:
                s += " (%s %.4g > %.4g)" % (mon, float(a.get("value", float("nan"))), float(a.get("limit", float("nan"))))
            else:
                s += " (%s)" % self.reason
            s += " at t = %.3g s" % self.t_end
        return s

    def probe(self, name, q):
        g = self.f["probes"][name]
        return g["time"][()], g[q][()]

    def snaps(self):
        return sorted(self.f["snapshots"]) if "snapshots" in self.f else []

    def snap(self, key):
        g = self.f["snapshots"][key]
        return float(g.attrs["time"]), g

    def last_snap(self):
        return self.snap(self.snaps()[-1])

    def snap_at(self, t):
        best = None
        for k in self.snaps():
            tt = float(self.f["snapshots"][k].attrs["time"])
            if best is None or abs(tt - t) < abs(best[0] - t):
                best = (tt, k)
        return self.snap(best[1])

    def fluid_mask(self, g):
        if "kind" in g:
            k = g["kind"][()]
            return k == 0 if k.dtype.kind in "iuf" else np.array([str(x) == "fluid" for x in k])
        return np.ones(len(g["position"]), bool)


def speed(v):
    v = np.asarray(v)
    return np.sqrt((v ** 2).sum(axis=-1)) if v.ndim >= 2 and v.shape[-1] in (2, 3) else np.abs(v)


def fmt(x, p=3):
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return "—"
    return "%.*g" % (p, x)


def pct_err(ours, ref):
    if ref is None or ours is None or not math.isfinite(ours) or ref == 0:
        return "—"
    return "%+.0f %%" % (100.0 * (ours - ref) / ref)


def table(head, rows):
    s = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    s += ["| " + " | ".join(str(c) for c in r) + " |" for r in rows]
    return "\n".join(s)


def open_runs(out, names):
    runs = {}
    for n in names:
        try:
            runs[n] = Run(out, n)
        except Exception as e:  # missing run
            print("[extract] %s: %s" % (n, e), file=sys.stderr)
    return runs


