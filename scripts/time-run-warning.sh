#!/usr/bin/env bash
# Whole-process `armctl run` with the admissibility warning computed afresh (ARMCTL_CACHE_DIR=off)
# and read from a warm cache (a fresh cache directory, filled by one run first), for the 7-joint
# Panda, the 6-joint PUMA 560, the 2-link paper scenario and the 2-link zero-error scenario sampled
# at 1 kHz. Prints the median wall and CPU (user +
# sys of the child, from wait4) of N runs (default 5) and the load average before and after. With a
# second armctl binary REF (e.g. a build of main), runs interleaved pairs so load changes hit both.
# Usage: scripts/time-run-warning.sh [N] [REF]
set -euo pipefail
cd "$(dirname "$0")/.."
n=${1:-5}
ref=${2:-}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
python3 - "$n" "$out" "$ref" <<'PY'
import os, sys
sys.path.insert(0, "scripts")
from interleaved_runs import binaries, interleaved, medians
n, out, ref = int(sys.argv[1]), sys.argv[2], sys.argv[3]
bins = binaries(ref)
print("load average before: %.2f %.2f %.2f" % os.getloadavg())
sampled = ["--set", "simulation.mode=sampled"]
for scen, extra in [("scenarios/panda-paper-tuned.yaml", []),
                    ("scenarios/puma560-paper-tuned.yaml", []), ("scenarios/paper.yaml", []),
                    ("scenarios/paper-zero-error.yaml", sampled)]:
    for mode in ["cache off", "cache warm"]:
        cache = (lambda k: "off") if mode == "cache off" else (lambda k: f"{out}/cache-{k}")
        res = interleaved(scen, bins, n, out, cache, warm_up=(mode == "cache warm"), extra=extra)
        print(f"{os.path.basename(scen)}{' sampled' if extra else ''}, {mode}:" + medians(res)
              + f" (n={n}, load {os.getloadavg()[0]:.2f})", flush=True)
print("load average after: %.2f %.2f %.2f" % os.getloadavg())
PY
