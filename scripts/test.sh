#!/usr/bin/env bash
# Set up, build, and run the whole test suite.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/build.sh
(cd build && ctest --output-on-failure -j"$(nproc)" --timeout 600)
# Hardening (docs/security.md): the ASan + UBSan build of the library, the CLI and the input-facing
# tests, the hostile corpus against that armctl (time limit, RSS limit), and a short libFuzzer run
# of the YAML and log readers. Each step prints how long it took.
./scripts/sanitize.sh
start=$(date +%s)
FUZZ_SECONDS=${FUZZ_SECONDS:-30} ./scripts/fuzz.sh
echo "test: fuzz build and runs took $(( $(date +%s) - start )) s"
