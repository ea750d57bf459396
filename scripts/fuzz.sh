#!/usr/bin/env bash
# Builds the libFuzzer targets (clang-14, fuzz/) in build-fuzz/ and fuzzes each reader for
# FUZZ_RUNS inputs (default 2000) with a fixed seed (FUZZ_SEED, default 1), so a CI run is
# repeatable, capped at FUZZ_SECONDS (default 45), from its committed corpus fuzz/corpus/<reader>/. New inputs go to a
# scratch directory (the committed corpus stays as it is); a crash leaves its input in build-fuzz/.
# -rss_limit_mb=0: libFuzzer's RSS watcher is a thread, and the YAML reader checks text in a forked
# child only in a single-threaded process (as the armctl CLI is), so with that thread the reader's
# guard against yaml-cpp's parser loops would not be the one fuzzed. One allocation is still capped
# (-malloc_limit_mb) and the child parse is limited to 2 s of CPU.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${FUZZ_SECONDS:-45}
CC=clang-14 CXX=clang++-14 cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=Release -DARMCTL_FUZZ=ON \
  -DARMCTL_BUILD_TESTS=OFF -DARMCTL_BUILD_BENCH=OFF -DARMCTL_BUILD_PYTHON=OFF -DARMCTL_CROSSCHECK=OFF \
  -DARMCTL_BUILD_DOCS=OFF -DARMCTL_INSTALL=OFF -DARMCTL_MPI=OFF >/dev/null
cmake --build build-fuzz -j"$(nproc)" --target fuzz_yaml_reader fuzz_log_reader
export ASAN_OPTIONS=detect_leaks=1
for reader in yaml log; do
  work=$(mktemp -d)
  cp fuzz/corpus/$reader/* "$work"/
  (cd build-fuzz && ./fuzz/fuzz_${reader}_reader -seed="${FUZZ_SEED:-1}" -runs="${FUZZ_RUNS:-2000}" -max_total_time="$seconds" -max_len=65536 -rss_limit_mb=0 -malloc_limit_mb=2048 \
     -timeout=10 -print_final_stats=1 "$work" 2>&1 | tail -n 12)
  rm -rf "$work"
done
