#!/usr/bin/env python3
"""Checks that run directories written by two builds differ only where intended.

    scripts/compare-run-dirs.py OLD NEW [--allow-metric NAME ...] [--allow-key KEY ...]

OLD and NEW each hold one run directory per scenario (DIR/<name>/ with log.csv or log.npy, and
summary.json), e.g. from `armctl run` or `armctl reproduce` with the old and the new build. For
every run in OLD:
  - the log: the old columns must be a prefix of the new ones, and on every row the old columns
    must be the same (the new build may only append columns). Two log.csv files are compared as
    text, byte for byte; when either side has log.npy (output.log_format npy or both; it is read
    first, as armctl reads it), both logs are compared as doubles, bit for bit (log.csv's shortest
    round-trip digits parse back to the same doubles);
  - summary.json: equal except the per-joint metrics named with --allow-metric (their old and
    new values are printed), the top-level keys named with --allow-key, and what always changes
    (stats.wall_s, git_revision) and the log's format (scenario.output.log_format).
Exit 0 when every run passes, 1 otherwise.
"""
import argparse
import json
import os
import sys


def compare_logs(old, new):
    with open(old, newline="") as a, open(new, newline="") as b:
        ha, hb = a.readline().rstrip("\n").split(","), b.readline().rstrip("\n").split(",")
        if hb[: len(ha)] != ha:
            return f"header: old columns are not a prefix of the new ({ha[:3]}... vs {hb[:3]}...)"
        k, row = len(ha), 1
        for la, lb in zip(a, b):
            row += 1
            if lb.rstrip("\n").split(",")[:k] != la.rstrip("\n").split(","):
                return f"line {row}: old columns differ"
        if a.readline() or b.readline():
            return "row counts differ"
    return None


def has_log(run):
    return any(os.path.isfile(os.path.join(run, f)) for f in ("log.npy", "log.csv"))


def load_doubles(run):
    """The log of a run directory as (column names, rows x columns uint64 bit patterns)."""
    try:
        import numpy as np
    except ImportError:
        sys.exit(f"{run}: comparing a log.npy needs NumPy (Debian: python3-numpy)")

    npy = os.path.join(run, "log.npy")
    if os.path.isfile(npy):
        with open(os.path.join(run, "log.columns.json")) as f:
            columns = json.load(f)["columns"]
        data = np.load(npy, allow_pickle=False)
    else:
        with open(os.path.join(run, "log.csv"), newline="") as f:
            columns = f.readline().rstrip("\n").split(",")
            data = np.array([[float(x) for x in line.rstrip("\n").split(",")] for line in f], dtype=np.float64)
    data = data.reshape(-1, len(columns))
    return columns, data.view(np.uint64)


def compare_doubles(old_run, new_run):
    ca, a = load_doubles(old_run)
    cb, b = load_doubles(new_run)
    if cb[: len(ca)] != ca:
        return f"header: old columns are not a prefix of the new ({ca[:3]}... vs {cb[:3]}...)"
    if a.shape[0] != b.shape[0]:
        return "row counts differ"
    rows = (a != b[:, : len(ca)]).any(axis=1).nonzero()[0]
    if rows.size:
        return f"data row {rows[0] + 1} (log.csv line {rows[0] + 2}): old columns differ"
    return None


def compare_run_logs(old_run, new_run):
    if any(os.path.isfile(os.path.join(r, "log.npy")) for r in (old_run, new_run)):
        return compare_doubles(old_run, new_run)
    return compare_logs(os.path.join(old_run, "log.csv"), os.path.join(new_run, "log.csv"))


def strip(s, allow_metrics, allow_keys):
    s = dict(s)
    for key in ["git_revision"] + allow_keys:
        s.pop(key, None)
    if isinstance(s.get("stats"), dict):
        s["stats"] = {k: v for k, v in s["stats"].items() if k != "wall_s"}
    # The log's file format is not a result: runs written as log.csv and as log.npy compare equal.
    sc = s.get("scenario")
    if isinstance(sc, dict) and isinstance(sc.get("output"), dict):
        out = {k: v for k, v in sc["output"].items() if k != "log_format"}
        s["scenario"] = {**sc, "output": out} if out else {k: v for k, v in sc.items() if k != "output"}
    m = s.get("metrics")
    if isinstance(m, dict):
        m = dict(m)
        m["joints"] = [{k: v for k, v in j.items() if k not in allow_metrics} for j in m.get("joints", [])]
        s["metrics"] = m
    return s


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("old")
    ap.add_argument("new")
    ap.add_argument("--allow-metric", action="append", default=[])
    ap.add_argument("--allow-key", action="append", default=[])
    o = ap.parse_args()
    failed = 0
    runs = sorted(d for d in os.listdir(o.old) if has_log(os.path.join(o.old, d)))
    if not runs:
        sys.exit(f"{o.old}: no run directories")
    for d in runs:
        problems = []
        pa, pb = os.path.join(o.old, d), os.path.join(o.new, d)
        if not has_log(pb):
            problems.append("missing in NEW")
        else:
            p = compare_run_logs(pa, pb)
            if p:
                problems.append("log " + p)
            sa = json.load(open(os.path.join(pa, "summary.json")))
            sb = json.load(open(os.path.join(pb, "summary.json")))
            if strip(sa, o.allow_metric, o.allow_key) != strip(sb, o.allow_metric, o.allow_key):
                problems.append("summary.json differs beyond the allowed metrics")
            for i, (ja, jb) in enumerate(zip(sa["metrics"]["joints"], sb["metrics"]["joints"]) if sa.get("metrics") and sb.get("metrics") else []):
                for k in o.allow_metric:
                    if ja.get(k) != jb.get(k):
                        print(f"  {d} joint {i + 1} {k}: {ja.get(k)!r} -> {jb.get(k)!r}")
        print(f"{d}: {'ok' if not problems else 'FAIL: ' + '; '.join(problems)}")
        failed += bool(problems)
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
