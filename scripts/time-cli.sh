#!/usr/bin/env bash
# Whole-process timing of armctl commands (start-up, scenario parsing, simulation, file output):
# runs each command N times (default 7) and prints the median and min wall time.
# Usage: scripts/time-cli.sh [N]
set -euo pipefail
cd "$(dirname "$0")/.."
n=${1:-7}
bin=./build/armctl
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
time_cmd() {
  local label=$1
  shift
  local times=()
  for _ in $(seq "$n"); do
    local t0 t1
    t0=$(date +%s.%N)
    "$@" >/dev/null 2>&1 || true
    t1=$(date +%s.%N)
    times+=("$(awk -v a="$t0" -v b="$t1" 'BEGIN{print b - a}')")
  done
  printf "%s\n" "${times[@]}" | sort -g | awk -v l="$label" '{a[NR]=$1} END{printf "%-44s median %8.4f s   min %8.4f s   (n=%d)\n", l, a[int((NR+1)/2)], a[1], NR}'
}
time_cmd "run paper.yaml (continuous)" $bin run scenarios/paper.yaml --quiet --out "$out/a"
time_cmd "run paper-zero-error.yaml (continuous)" $bin run scenarios/paper-zero-error.yaml --quiet --out "$out/b"
time_cmd "run paper.yaml (sampled 1 kHz)" $bin run scenarios/paper.yaml --quiet --out "$out/c" --set simulation.mode=sampled
time_cmd "run paper-zero-error.yaml (sampled 1 kHz)" $bin run scenarios/paper-zero-error.yaml --quiet --out "$out/d" --set simulation.mode=sampled
time_cmd "bad input (exit 2)" $bin run scenarios/paper.yaml --set controller.Kpp=1
