#!/usr/bin/env bash
# Installs every Debian 12 package armctl needs to build, test and plot. Idempotent:
# packages already present are skipped, so a second call does no network work.
set -euo pipefail

# python3: scripts/compare_sweep.sh (tables of docs/reproduction.md) and the Python bindings
# (pybind11, NumPy, pytest); doxygen: the API reference (build target docs); liburdfdom-dev: the
# `urdf` robot type reads URDF files; chromium: a real browser, headless, that renders report.html
# to a screenshot in the tests (the report is checked as a reader sees it, not only parsed).
# clang-14 and libclang-rt-14-dev: the libFuzzer targets of the readers (scripts/fuzz.sh, fuzz/).
# clang-format: the ctest `clang_format` checks every C/C++ file against .clang-format.
packages=(
  build-essential cmake pkg-config git ccache
  libeigen3-dev libboost-dev libsundials-dev libnlopt-cxx-dev
  libyaml-cpp-dev libcli11-dev nlohmann-json3-dev libfmt-dev libtbb-dev
  libgtest-dev libbenchmark-dev
  libmujoco-dev liborocos-kdl-dev
  liburdfdom-dev
  gnuplot-nox
  python3 python3-dev pybind11-dev python3-numpy python3-pytest
  doxygen
  chromium
  libopenmpi-dev openmpi-bin
  clang-14 libclang-rt-14-dev clang-format
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
