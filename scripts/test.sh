#!/usr/bin/env bash
# Set up, build, and run the whole test suite.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/build.sh
(cd build && ctest --output-on-failure -j"$(nproc)" --timeout 600)
# Hardening (docs/security.md): the hostile corpus against this armctl (time and memory limits) and
# a short libFuzzer run of the YAML and log readers. Each step prints how long it took.
start=$(date +%s)
./scripts/hostile.py build/armctl
echo "test: hostile corpus took $(( $(date +%s) - start )) s"
start=$(date +%s)
FUZZ_SECONDS=${FUZZ_SECONDS:-30} ./scripts/fuzz.sh
echo "test: fuzz build and runs took $(( $(date +%s) - start )) s"
# The AddressSanitizer + UndefinedBehaviorSanitizer build of the library, the CLI and most test
# folders, with the hostile corpus again (a second build: the longest step). ARMCTL_SANITIZE=0 skips it.
if [ "${ARMCTL_SANITIZE:-1}" != 0 ]; then
  start=$(date +%s)
  ./scripts/sanitize.sh
  echo "test: sanitizer build, tests and corpus took $(( $(date +%s) - start )) s"
fi
