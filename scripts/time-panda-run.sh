#!/usr/bin/env bash
# Whole-process `armctl run` of the 7-joint Panda benchmark scenarios (bench/panda/*.yaml: the
# paper's controller adapting 43 base parameters, and PD + gravity; 20 s sampled at 1 kHz, RK4
# plant), including YAML, URDF parsing, base-parameter set-up and writing log.csv. Target: <= 0.5 s.
# Runs N times (after one warm-up run that fills the admissibility cache, see docs/performance.md)
# and prints the median wall and CPU (user + sys of the child, from wait4) times. With a second
# armctl binary REF (e.g. a build of main), runs interleaved pairs so load changes hit both alike
# and prints the median of the per-pair CPU ratios this/REF as well.
# Usage: scripts/time-panda-run.sh [N] [REF]
set -euo pipefail
cd "$(dirname "$0")/.."
n=${1:-7}
ref=${2:-}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
python3 - "$n" "$out" "$ref" <<'PY'
import os, statistics, sys
sys.path.insert(0, "scripts")
from interleaved_runs import binaries, interleaved, medians
n, out, ref = int(sys.argv[1]), sys.argv[2], sys.argv[3]
for scen in ["bench/panda/panda-ofb-sampled.yaml", "bench/panda/panda-pd-gravity-sampled.yaml"]:
    res = interleaved(scen, binaries(ref), n, out)  # after a warm-up run of each
    line = os.path.basename(scen) + ":" + medians(res)
    if ref:
        r = [a / b for a, b in zip(res["this"][1], res["ref"][1])]
        line += f"  CPU ratio this/ref {statistics.median(r):.2f}"
    size = os.path.getsize(f"{out}/this/log.csv") / 1e6
    print(line + f"  (n={n}, log.csv {size:.1f} MB)")
PY
