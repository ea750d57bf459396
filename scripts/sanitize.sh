#!/usr/bin/env bash
# AddressSanitizer + UndefinedBehaviorSanitizer (with float-cast-overflow) build of the library,
# the CLI and the test folders named in ARMCTL_SANITIZE_TESTS (CMakeLists.txt), in build-asan/;
# runs those tests, then the hostile corpus (scripts/hostile.py) against the sanitized armctl.
# Any sanitizer report halts the process and fails its test. Called by scripts/test.sh.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=$(nproc)
# -O1: sanitizer builds at -O2 compile far slower for little gain in what they catch.
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g1" \
  -DARMCTL_SANITIZE=ON -DARMCTL_BUILD_BENCH=OFF -DARMCTL_BUILD_PYTHON=OFF -DARMCTL_CROSSCHECK=OFF \
  -DARMCTL_BUILD_DOCS=OFF -DARMCTL_INSTALL=OFF -DARMCTL_MPI=OFF -DPython_EXECUTABLE=/usr/bin/python3 >/dev/null
start=$(date +%s)
cmake --build build-asan -j"$jobs"
echo "sanitize: build took $(( $(date +%s) - start )) s"
export ASAN_OPTIONS=halt_on_error=1:detect_leaks=1:abort_on_error=0:exitcode=86
export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1:exitcode=86
start=$(date +%s)
(cd build-asan && ctest --output-on-failure -j"$jobs" --timeout 900)
echo "sanitize: tests took $(( $(date +%s) - start )) s"
start=$(date +%s)
./scripts/hostile.py build-asan/armctl
echo "sanitize: hostile corpus took $(( $(date +%s) - start )) s"
