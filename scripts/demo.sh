#!/usr/bin/env bash
# The main job: set up, build, and reproduce the paper's case study on its defaults.
# Outputs go to out/ (run directories, figures, report.md).
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/build.sh
./build/armctl run scenarios/paper.yaml --out out/paper || test $? -eq 3
./build/armctl run scenarios/paper-zero-error.yaml --out out/paper-zero-error
