#!/usr/bin/env python3
"""How far two runs of the same scenario differ: max |delta q| (rad or m) over every logged sample
and joint (and the first time it exceeds 1e-12), max |delta| over all shared log columns, and the
largest relative difference of a summary.json metric. For arithmetic changes that move a log in its last bits (docs/performance.md).

Usage: scripts/log-delta.py RUN_DIR_A RUN_DIR_B [more pairs ...]
Each RUN_DIR holds log.csv or log.npy (with log.columns.json) and summary.json (as written by
`armctl run --out`); log.npy is read when present (it needs NumPy).
"""
import csv
import json
import math
import os
import sys


def read_log(run_dir):
    npy = os.path.join(run_dir, "log.npy")
    if os.path.isfile(npy):  # the same doubles as log.csv would hold
        import numpy as np
        with open(os.path.join(run_dir, "log.columns.json")) as f:
            header = json.load(f)["columns"]
        return header, np.load(npy).tolist()
    with open(os.path.join(run_dir, "log.csv"), newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]


def flat(d, p=""):
    out = {}
    if isinstance(d, dict):
        for k, v in d.items():
            out.update(flat(v, p + "/" + k))
    elif isinstance(d, list):
        for i, v in enumerate(d):
            out.update(flat(v, f"{p}/{i}"))
    else:
        out[p] = d
    return out


def compare(a, b):
    ha, ra = read_log(a)
    hb, rb = read_log(b)
    if len(ra) != len(rb):
        return f"row counts differ ({len(ra)} vs {len(rb)})"
    shared = [(i, hb.index(h)) for i, h in enumerate(ha) if h in hb]
    qcols = {i for i, h in enumerate(ha) if h[:1] == "q" and h[1:].isdigit()}
    dq = dall = 0.0
    worst_col, t_first = "", None  # first time |dq| exceeds 1e-12
    for x, y in zip(ra, rb):
        for i, j in shared:
            if x[i] == y[j]:
                continue
            d = abs(float(x[i]) - float(y[j]))
            if math.isnan(d):
                d = math.inf
            if i in qcols:
                dq = max(dq, d)
                if d > 1e-12 and t_first is None:
                    t_first = x[0]
            if d > dall:
                dall, worst_col = d, ha[i]
    ma = flat(json.load(open(os.path.join(a, "summary.json"))).get("metrics", {}))
    mb = flat(json.load(open(os.path.join(b, "summary.json"))).get("metrics", {}))
    rel, worst_metric = 0.0, ""
    for k, v in ma.items():
        w = mb.get(k)
        if isinstance(v, (int, float)) and isinstance(w, (int, float)) and v != w:
            r = abs(v - w) / max(abs(v), abs(w))
            if r > rel:
                rel, worst_metric = r, k
    return (f"max |dq| {dq:.3g} (> 1e-12 from t = {t_first or '-'}), "
            f"max |d| {dall:.3g} ({worst_col or '-'}), "
            f"max rel metric diff {rel:.3g} ({worst_metric or '-'})")


def main(argv):
    if len(argv) < 3 or len(argv) % 2 == 0:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    for a, b in zip(argv[1::2], argv[2::2]):
        print(f"{os.path.basename(os.path.normpath(b))}: {compare(a, b)}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
