#!/usr/bin/env python3
"""The cheap estimate of `armctl run`'s warning (or `check --quick`'s) against the full `armctl check`.

For every scenario given (default: scenarios/*.yaml) runs `armctl check --warning --json` (with
`--estimate quick`: `armctl check --quick --json`) and `armctl check --json` (no cache) and prints one Markdown table row per scenario: the relative
difference (warning - check) / check of each model constant, of sup|G_i| and of the trajectory
bounds (the largest in magnitude over joints), whether the warning's estimate is near a verdict's
edge (then `run` takes the estimate of `check --quick` instead), and the conditions whose verdict
differs between the cheap estimate and check.
Exit 0 if every verdict of the cheap estimate agrees with check or is near its edge, 1 otherwise,
2 if a scenario could not be checked.
Usage: scripts/compare-warning-check.py [--estimate warning|quick] [ARMCTL] [SCENARIO.yaml ...]
"""
import glob
import json
import os
import subprocess
import sys
import tempfile

CONSTANTS = ["lambda_min_M", "lambda_max_M", "kM", "kC1", "kC2", "kG", "k1"]
NEAR = "near its edge"


def report(armctl, scenario, estimate, out):
    """check's JSON report for `scenario`: the full estimate, or `--warning` / `--quick`'s."""
    cmd = [armctl, "check", scenario, "--quiet", "--json", out] + ([estimate] if estimate else [])
    env = dict(os.environ, ARMCTL_CACHE_DIR="off")
    p = subprocess.run(cmd, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    if p.returncode not in (0, 1) or not os.path.exists(out):
        raise RuntimeError(f"{' '.join(cmd)}: exit {p.returncode}: {p.stderr.strip()}")
    with open(out) as f:
        return json.load(f)


def label(c):
    return f"{c['equation']} {c['name']}" + (f" joint {c['joint']}" if c.get("joint") else "")


def rel(a, b):
    if a is None or b is None:
        return float("nan")
    return (a - b) / b if b != 0 else (0.0 if a == 0 else float("inf"))


def worst(xs, ys):
    d = [rel(a, b) for a, b in zip(xs, ys)]
    return max(d, key=abs) if d else float("nan")


def pct(x):
    if x != x or abs(x) >= 1e-3:
        return f"{100 * x:+.1f} %"
    return "0" if x == 0 else f"{x:+.1e}"


def main():
    args = sys.argv[1:]
    estimate = "--warning"
    if args[:1] == ["--estimate"] and len(args) > 1 and args[1] in ("warning", "quick"):
        estimate = "--" + args[1]
        args = args[2:]
    armctl = args.pop(0) if args and not args[0].endswith(".yaml") else "./build/armctl"
    scenarios = args or sorted(glob.glob("scenarios/*.yaml"))
    status = 0
    print("| scenario | " + " | ".join(CONSTANTS) + " | sup abs(G_i) | qd bounds | Yd rows "
          "| near edge | verdicts differing |")
    print("|" + "---|" * (len(CONSTANTS) + 6))
    with tempfile.TemporaryDirectory() as tmp:
        for s in scenarios:
            try:
                w = report(armctl, s, estimate, f"{tmp}/w.json")
                f = report(armctl, s, None, f"{tmp}/f.json")
            except RuntimeError as e:
                print(f"{s}: not checked ({e})")
                status = 2
                continue
            wc, fc = w["constants"], f["constants"]
            wt, ft = w["trajectory"], f["trajectory"]
            cells = [pct(rel(wc[k], fc[k])) for k in CONSTANTS]
            cells.append(pct(worst(wc["gravity_sup"], fc["gravity_sup"])))
            keys = ["qd_dot_max", "qd_ddot_max", "qd_dddot_max"]
            cells.append(pct(worst([wt[k] for k in keys], [ft[k] for k in keys])))
            cells.append(pct(worst(wt["Yd_row_max"], ft["Yd_row_max"])))
            near = any(NEAR in n for n in w["notes"])
            cells.append("yes" if near else "no")
            if [label(c) for c in w["conditions"]] != [label(c) for c in f["conditions"]]:
                cells.append("different condition lists")
                status = max(status, 1)
            else:
                diff = [label(b) for a, b in zip(w["conditions"], f["conditions"])
                        if a["pass"] != b["pass"]]
                cells.append(", ".join(diff) if diff else "none")
                if diff and not near:
                    status = max(status, 1)
            print(f"| {os.path.basename(s)[:-5]} | " + " | ".join(cells) + " |", flush=True)
    return status


if __name__ == "__main__":
    sys.exit(main())
