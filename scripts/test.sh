#!/usr/bin/env bash
# Set up, build, and run the whole test suite.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/build.sh
(cd build && ctest --output-on-failure -j"$(nproc)" --timeout 600)
# Hardening (docs/security.md): the hostile corpus against the release build (memory-limited), the
# ASan + UBSan build of the library, CLI and input-facing tests with the corpus again, and a short
# libFuzzer run of the YAML and log readers. Each step prints how long it took.
start=$(date +%s)
./scripts/hostile.py build/armctl
echo "test: hostile corpus (release) took $(( $(date +%s) - start )) s"
./scripts/sanitize.sh
start=$(date +%s)
FUZZ_SECONDS=${FUZZ_SECONDS:-30} ./scripts/fuzz.sh
echo "test: fuzz build and runs took $(( $(date +%s) - start )) s"
