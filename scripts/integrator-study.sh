#!/usr/bin/env bash
# Accuracy and cost of the continuous-mode solvers on a scenario (default: the paper's zero-error
# case), against a dopri5 reference at rtol = 1e-12. Prints one row per (integrator, rtol):
# max |q - q_ref| over the log, wall time (median of 3), right-hand-side evaluations.
# Usage: scripts/integrator-study.sh [SCENARIO] [extra --set ...]
set -euo pipefail
cd "$(dirname "$0")/.."
scenario=${1:-scenarios/paper-zero-error.yaml}
shift || true
bin=./build/armctl
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$bin" run "$scenario" "$@" --quiet --out "$work/ref" --set simulation.rtol=1e-12 --set simulation.atol=1e-14 \
  --set simulation.max_steps=50000000 >/dev/null || true
printf "%-10s %-8s %14s %12s %12s %10s %12s %s\n" integrator rtol "max|q-q_ref|" "max|e1|>=6s" "max|e2|>=6s" "wall[s]" "rhs evals" status
maxe() { grep -o '"max_abs_e_after": [0-9.e+-]*' "$1" | awk '{printf "%.3e ", $2}'; }
printf "%-10s %-8s %14s %12s %12s\n" reference 1e-12 0 $(maxe "$work/ref/summary.json")
for integ in dopri5 cvode_bdf; do
  for rtol in 1e-6 1e-8 1e-10; do
    atol=$(awk -v r="$rtol" 'BEGIN{printf "%g", r/100}')
    walls=()
    for rep in 1 2 3; do
      "$bin" run "$scenario" "$@" --quiet --out "$work/r" --set simulation.integrator=$integ \
        --set simulation.rtol=$rtol --set simulation.atol=$atol >/dev/null || true
      walls+=("$(grep -o '"wall_s": [0-9.e+-]*' "$work/r/summary.json" | awk '{print $2}')")
    done
    wall=$(printf "%s\n" "${walls[@]}" | sort -g | sed -n 2p)
    evals=$(grep -o '"rhs_evals": [0-9]*' "$work/r/summary.json" | awk '{print $2}')
    status=$(grep -o '"status": "[a-z]*"' "$work/r/summary.json" | head -1 | awk -F'"' '{print $4}')
    err=$(paste -d, "$work/r/log.csv" "$work/ref/log.csv" | awk -F, 'NR>1 {w=NF/2; for(i=2;i<=3;i++){d=$i-$(w+i); if(d<0)d=-d; if(d>m)m=d}} END{printf "%.3e", m}')
    printf "%-10s %-8s %14s %12s %12s %10.4f %12s %s\n" "$integ" "$rtol" "$err" $(maxe "$work/r/summary.json") "$wall" "$evals" "$status"
  done
done
