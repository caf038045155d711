#!/usr/bin/env python3
"""Compares two liqsph result files (the service's download against `liqsph run`'s).

  compare_h5.py A.h5 B.h5 [--rtol R] [--probe-json FILE] [--snapshot-json FILE]

Every dataset under /snapshots and /probes of A must exist in B with the same shape and
values (exactly, unless --rtol; atol is rtol times the dataset's largest magnitude), and
/run must report the same outcome and steps. --probe-json: a GET .../probes/{name} answer
whose time and values must equal A's probe; --snapshot-json: a GET .../snapshots/{k}
answer whose fields must equal A's snapshot k. Exit 0 when all agree, 1 otherwise.
"""
import argparse
import json
import sys

import h5py
import numpy as np


def datasets(group, prefix=""):
    out = {}
    for name, obj in group.items():
        path = f"{prefix}/{name}"
        if isinstance(obj, h5py.Dataset):
            out[path] = obj[()]
        else:
            out.update(datasets(obj, path))
    return out


def same(a, b, rtol):
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    if a.shape != b.shape:
        return False
    if rtol == 0:
        return np.array_equal(a, b)
    scale = max(np.max(np.abs(a)) if a.size else 0.0, 1e-300)
    return np.allclose(a, b, rtol=rtol, atol=rtol * scale)


def main():
    p = argparse.ArgumentParser()
    p.add_argument("a")
    p.add_argument("b")
    p.add_argument("--rtol", type=float, default=0.0)
    p.add_argument("--probe-json")
    p.add_argument("--snapshot-json")
    args = p.parse_args()
    problems = []
    with h5py.File(args.a, "r") as fa, h5py.File(args.b, "r") as fb:
        da = {**datasets(fa["snapshots"], "/snapshots"), **datasets(fa["probes"], "/probes")}
        db = {**datasets(fb["snapshots"], "/snapshots"), **datasets(fb["probes"], "/probes")}
        if not da:
            problems.append("A has no snapshot or probe data")
        for path, va in da.items():
            if path not in db:
                problems.append(f"{path}: missing in B")
            elif not same(va, db[path], args.rtol):
                problems.append(f"{path}: values differ")
        for key in ("outcome", "steps"):
            if fa["run"].attrs[key] != fb["run"].attrs[key]:
                problems.append(f"/run {key}: {fa['run'].attrs[key]} != {fb['run'].attrs[key]}")
        checked = len(da)
        if args.probe_json:
            doc = json.load(open(args.probe_json))
            g = fa["probes"][doc["probe"]]
            if not same(g["time"][()], doc["time"], 0):
                problems.append("probe JSON time differs from the HDF5 file")
            for q, values in doc["values"].items():
                if not same(g[q][()], values, 0):
                    problems.append(f"probe JSON {q} differs from the HDF5 file")
                checked += 1
        if args.snapshot_json:
            doc = json.load(open(args.snapshot_json))
            g = fa["snapshots"][f"{doc['index']:06d}"]
            if abs(g.attrs["time"] - doc["time"]) != 0:
                problems.append("snapshot JSON time differs")
            for name, field in doc["fields"].items():
                if not same(g[name][()], field["values"], 0):
                    problems.append(f"snapshot JSON {name} differs from the HDF5 file")
                checked += 1
    for line in problems:
        print("compare_h5:", line, file=sys.stderr)
    print(f"compare_h5: {checked} datasets compared, {len(problems)} problem(s)")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
