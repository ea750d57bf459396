#!/usr/bin/env bash
# Installs dependencies (Debian 12, idempotent), configures a Release build in build/ and builds.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)"
