#!/usr/bin/env bash
# Whole-process `armctl run` writing log.csv against log.npy (--log-format csv | npy) on one
# scenario: N interleaved pairs (csv, npy, csv, npy, ...) so that load changes hit both alike, after
# one warm-up run of each (the admissibility cache, the page cache); CPU time (user + sys of the
# child, from wait4) and wall time per process; prints the medians, the median of the per-pair CPU
# ratios csv/npy and the load average. Extra arguments go to `armctl run` (e.g. --set ...).
# Usage: scripts/time-log-format.sh [N] [scenario] [run options...]
set -euo pipefail
cd "$(dirname "$0")/.."
n=${1:-11}
scenario=${2:-scenarios/paper-zero-error.yaml}
shift $(($# < 2 ? $# : 2))
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
python3 - "$n" "$out" "$scenario" "$@" <<'PY'
import os, statistics, sys
sys.path.insert(0, "scripts")
from interleaved_runs import timed
n, out, scenario, extra = int(sys.argv[1]), sys.argv[2], sys.argv[3], sys.argv[4:]
cmd = lambda f: ["./build/armctl", "run", scenario, "--quiet", "--out", f"{out}/{f}",
                 "--log-format", f] + extra
for f in ("csv", "npy"):
    timed(cmd(f))
res = {"csv": ([], []), "npy": ([], [])}
for _ in range(n):
    for f in ("csv", "npy"):
        w, c = timed(cmd(f))
        res[f][0].append(w), res[f][1].append(c)
med = {f: (statistics.median(w), statistics.median(c)) for f, (w, c) in res.items()}
r = statistics.median(a / b for a, b in zip(res["csv"][1], res["npy"][1]))
size = {f: os.path.getsize(f"{out}/{f}/log.{f}") for f in res}
print(f"{os.path.basename(scenario)} {' '.join(extra)}: csv {med['csv'][1]*1e3:.1f} ms CPU "
      f"({med['csv'][0]*1e3:.1f} ms wall, {size['csv']} B), npy {med['npy'][1]*1e3:.1f} ms CPU "
      f"({med['npy'][0]*1e3:.1f} ms wall, {size['npy']} B); median ratio csv/npy {r:.2f} "
      f"(n={n} pairs, load average {os.getloadavg()[0]:.1f})")
PY
