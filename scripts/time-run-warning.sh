#!/usr/bin/env bash
# Whole-process `armctl run` with the admissibility warning computed afresh (ARMCTL_CACHE_DIR=off)
# and read from a warm cache (a fresh cache directory, filled by one run first), for the 7-joint
# Panda, the 6-joint PUMA 560 and the 2-link paper scenario. Prints the median wall and CPU (user +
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
import os, statistics, subprocess, sys, time
n, out, ref = int(sys.argv[1]), sys.argv[2], sys.argv[3]
bins = [("this", "./build/armctl")] + ([("ref", ref)] if ref else [])
def timed(cmd, cache):
    env = dict(os.environ, ARMCTL_CACHE_DIR=cache)
    t0 = time.monotonic()
    p = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env)
    _, status, ru = os.wait4(p.pid, 0)
    return time.monotonic() - t0, ru.ru_utime + ru.ru_stime
print("load average before: %.2f %.2f %.2f" % os.getloadavg())
for scen in ["scenarios/panda-paper-tuned.yaml", "scenarios/puma560-paper-tuned.yaml",
             "scenarios/paper.yaml"]:
    for mode in ["cache off", "cache warm"]:
        res = {k: ([], []) for k, _ in bins}
        caches = {k: "off" if mode == "cache off" else f"{out}/cache-{k}" for k, _ in bins}
        if mode == "cache warm":
            for k, b in bins:
                timed([b, "run", scen, "--quiet", "--out", f"{out}/{k}"], caches[k])
        for _ in range(n):
            for k, b in bins:
                w, c = timed([b, "run", scen, "--quiet", "--out", f"{out}/{k}"], caches[k])
                res[k][0].append(w); res[k][1].append(c)
        line = f"{os.path.basename(scen)}, {mode}:"
        for k, _ in bins:
            line += f"  {k} wall {statistics.median(res[k][0]):.3f} s, CPU {statistics.median(res[k][1]):.3f} s;"
        print(line + f" (n={n})", flush=True)
print("load average after: %.2f %.2f %.2f" % os.getloadavg())
PY
