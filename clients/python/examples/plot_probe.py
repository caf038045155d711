#!/usr/bin/env python3
"""Downloads a job's result file from liqsphd and redraws one probe's history as a PNG.

    plot_probe.py JOB_ID PROBE [QUANTITY] [--server URL] [--token T] [--out probe.png]
    plot_probe.py --file results.h5 PROBE [QUANTITY] [--out probe.png]   # a local file

The probe series live in /probes/<name>/ of the HDF5 file (core/io/LAYOUT.md): `time` (T)
and one dataset per quantity, (T) or (T x width). A vector (width = dimension) is drawn
one line per component against time; a line profile (width = samples, with `coordinates`)
is drawn along the line at a few times. Needs h5py and matplotlib.
"""

import argparse
import os
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))

import h5py  # noqa: E402
import matplotlib  # noqa: E402

matplotlib.use("Agg")  # files only: no display needed
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from liqsph_client import Client  # noqa: E402


def plot(h5_path, probe, quantity, out):
    with h5py.File(h5_path, "r") as f:
        if "probes" not in f or probe not in f["probes"]:
            have = sorted(f["probes"]) if "probes" in f else []
            raise SystemExit("no probe %r in %s (probes: %s)" % (probe, h5_path, ", ".join(have) or "none"))
        g = f["probes"][probe]
        names = [k for k in g if k not in ("time", "coordinates")]
        if quantity is None:
            quantity = names[0]
        if quantity not in g:
            raise SystemExit("probe %r has no quantity %r (it has: %s)" % (probe, quantity, ", ".join(names)))
        t = g["time"][()]
        values = g[quantity][()]
        unit = g[quantity].attrs.get("unit", "")
        unit = unit.decode() if isinstance(unit, bytes) else unit
        kind = g.attrs.get("kind", "")
        kind = kind.decode() if isinstance(kind, bytes) else kind
        coords = g["coordinates"][()] if "coordinates" in g else None
        case = f.attrs.get("case_name", "")
        case = case.decode() if isinstance(case, bytes) else case

    fig, ax = plt.subplots(figsize=(7, 4.2), dpi=120)
    if kind == "line" and coords is not None and values.ndim == 2:
        # a profile along the line: distance from its first point, at up to six times
        s = np.linalg.norm(coords - coords[0], axis=1)
        for k in np.unique(np.linspace(0, len(t) - 1, min(6, len(t))).astype(int)):
            ax.plot(s, values[k], label="t = %.4g s" % t[k])
        ax.set_xlabel("distance along the probe line (m)")
    else:
        if values.ndim == 1:
            ax.plot(t, values, label=quantity)
        else:
            for c in range(values.shape[1]):
                ax.plot(t, values[:, c], label="%s[%s]" % (quantity, "xyz"[c] if values.shape[1] <= 3 else c))
        ax.set_xlabel("time (s)")
    ax.set_ylabel("%s (%s)" % (quantity, unit) if unit else quantity)
    ax.set_title("%s: probe %s (%s)" % (case, probe, kind))
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize="small")
    fig.tight_layout()
    fig.savefig(out)
    plt.close(fig)
    return len(t)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("job", nargs="?", help="job id on the server (or use --file)")
    ap.add_argument("probe", help="probe name, e.g. front or toe")
    ap.add_argument("quantity", nargs="?", help="quantity (default: the probe's first)")
    ap.add_argument("--file", help="plot a local results.h5 instead of downloading one")
    ap.add_argument("--server", help="default $LIQSPH_SERVER or http://127.0.0.1:8080")
    ap.add_argument("--token", help="default $LIQSPH_TOKEN")
    ap.add_argument("--out", default="probe.png", help="PNG to write (default probe.png)")
    args = ap.parse_args()
    if args.file:
        if args.job and not args.quantity:  # "--file F PROBE QUANTITY": shift the positionals
            args.probe, args.quantity = args.job, args.probe
        elif args.job:
            ap.error("give either a job id or --file")
        path = args.file
    else:
        if not args.job:
            ap.error("a job id (or --file) is needed")
        path = os.path.join(tempfile.mkdtemp(prefix="liqsph-"), "results.h5")
        Client(args.server, args.token).download(args.job, "results.h5", path)
    n = plot(path, args.probe, args.quantity, args.out)
    print("%s: %d samples of probe %s from %s" % (args.out, n, args.probe, path))


if __name__ == "__main__":
    main()
