#!/usr/bin/env python3
"""The quick estimate of `armctl run`'s warning against the full `armctl check`, per condition.

For every scenario given (default: scenarios/*.yaml) runs `armctl check --quick --json` and
`armctl check --json` (no cache) and prints, per scenario, whether every condition has the same
verdict, and each condition whose verdict differs with both margins. The quick estimate uses a
subset of check's samples and no refinement, so its suprema can only be lower (and its infima
higher): a difference is a condition the quick estimate passes and check fails.
Exit 0 if every verdict agrees, 1 if some differ, 2 if a scenario could not be checked.
Usage: scripts/compare-quick-check.py [ARMCTL] [SCENARIO.yaml ...]
"""
import glob
import json
import os
import subprocess
import sys
import tempfile


def report(armctl, scenario, quick, out):
    cmd = [armctl, "check", scenario, "--quiet", "--json", out] + (["--quick"] if quick else [])
    env = dict(os.environ, ARMCTL_CACHE_DIR="off")
    p = subprocess.run(cmd, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    if p.returncode not in (0, 1) or not os.path.exists(out):
        raise RuntimeError(f"{' '.join(cmd)}: exit {p.returncode}: {p.stderr.strip()}")
    with open(out) as f:
        return json.load(f)


def label(c):
    return f"{c['equation']} {c['name']}" + (f" joint {c['joint']}" if c.get("joint") else "")


def main():
    args = sys.argv[1:]
    armctl = args.pop(0) if args and not args[0].endswith(".yaml") else "./build/armctl"
    scenarios = args or sorted(glob.glob("scenarios/*.yaml"))
    status = 0
    with tempfile.TemporaryDirectory() as tmp:
        for s in scenarios:
            try:
                q = report(armctl, s, True, f"{tmp}/q.json")
                f = report(armctl, s, False, f"{tmp}/f.json")
            except RuntimeError as e:
                print(f"{s}: not checked ({e})")
                status = 2
                continue
            qc, fc = q["conditions"], f["conditions"]
            if [label(c) for c in qc] != [label(c) for c in fc]:
                print(f"{s}: different condition lists")
                status = max(status, 1)
                continue
            diff = [(a, b) for a, b in zip(qc, fc) if a["pass"] != b["pass"]]
            fails = sum(not c["pass"] for c in fc)
            print(f"{s}: {len(fc)} conditions, {fails} fail in check, "
                  + ("same verdicts" if not diff else f"{len(diff)} differ"))
            for a, b in diff:
                print(f"    {label(b)}: quick {'pass' if a['pass'] else 'FAIL'} (margin {a['margin']}),"
                      f" check {'pass' if b['pass'] else 'FAIL'} (margin {b['margin']})")
            if diff:
                status = max(status, 1)
    return status


if __name__ == "__main__":
    sys.exit(main())
