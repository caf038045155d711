"""Running variants with `liqsph run`, reusing results that hold the same case JSON."""
import concurrent.futures as cf
import json
import os
import subprocess
import sys
import time

from thesis.results import h5py  # the h5py check lives there
from thesis.variants import CLI


def stored_case(h5path):
    try:
        with h5py.File(h5path, "r") as f:
            if "run" not in f:
                return None
            return json.loads(f["case"][()].decode())
    except Exception:
        return None


def run_one(name, case, out, threads, force):
    cdir = os.path.join(out, "cases")
    rdir = os.path.join(out, "runs", name)
    os.makedirs(cdir, exist_ok=True)
    os.makedirs(rdir, exist_ok=True)
    cpath = os.path.join(cdir, name + ".json")
    with open(cpath, "w") as f:
        json.dump(case, f, indent=1)
    h5 = os.path.join(rdir, "results.h5")
    if not force and stored_case(h5) == case:
        return name, "reused", 0.0
    t0 = time.time()
    p = subprocess.run([CLI, "run", cpath, "--out", rdir, "--quiet", "--threads", str(threads)],
                       capture_output=True, text=True)
    with open(os.path.join(rdir, "cli.log"), "w") as f:
        f.write(p.stdout + p.stderr)
    first = (p.stdout.strip().splitlines() or [""])[0]
    return name, "rc=%d %s" % (p.returncode, first), time.time() - t0


def run_all(cases, out, threads, jobs, force):
    # longest first: estimated particle-steps
    def cost(item):
        c = item[1]
        ts = c["numerics"]["time_step"]
        dt = ts.get("dt", 1e-5)
        return c["numerics"]["end_time"] / dt
    items = sorted(cases.items(), key=cost, reverse=True)
    with cf.ThreadPoolExecutor(max_workers=jobs) as ex:
        futs = [ex.submit(run_one, n, c, out, threads, force) for n, c in items]
        for fu in cf.as_completed(futs):
            n, msg, w = fu.result()
            print("[run] %-28s %s (%.0f s)" % (n, msg, w), file=sys.stderr, flush=True)


