#!/usr/bin/env python3
"""Checks that run directories written by two builds differ only where intended.

    scripts/compare-run-dirs.py OLD NEW [--allow-metric NAME ...] [--allow-key KEY ...]

OLD and NEW each hold one run directory per scenario (DIR/<name>/log.csv, summary.json), e.g.
from `armctl run` or `armctl reproduce` with the old and the new build. For every run in OLD:
  - log.csv: the old header must be a prefix of the new one, and on every row the old columns
    must be byte-identical (the new build may only append columns);
  - summary.json: equal except the per-joint metrics named with --allow-metric (their old and
    new values are printed), the top-level keys named with --allow-key, and what always changes
    (stats.wall_s, git_revision).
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


def strip(s, allow_metrics, allow_keys):
    s = dict(s)
    for key in ["git_revision"] + allow_keys:
        s.pop(key, None)
    if isinstance(s.get("stats"), dict):
        s["stats"] = {k: v for k, v in s["stats"].items() if k != "wall_s"}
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
    runs = sorted(d for d in os.listdir(o.old) if os.path.isfile(os.path.join(o.old, d, "log.csv")))
    if not runs:
        sys.exit(f"{o.old}: no run directories")
    for d in runs:
        problems = []
        pa, pb = os.path.join(o.old, d), os.path.join(o.new, d)
        if not os.path.isfile(os.path.join(pb, "log.csv")):
            problems.append("missing in NEW")
        else:
            p = compare_logs(os.path.join(pa, "log.csv"), os.path.join(pb, "log.csv"))
            if p:
                problems.append("log.csv " + p)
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
