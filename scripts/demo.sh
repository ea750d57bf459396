#!/usr/bin/env bash
# The main job: set up, build, and reproduce the paper's case study on its defaults:
# every paper scenario run, its figures, and out/report.md with the claims table.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/build.sh
./build/armctl reproduce --out out
echo "open out/report.md (figures in out/figures/)"
