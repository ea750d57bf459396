#!/usr/bin/env bash
# Installs the build into BUILD/install-test, builds examples/ against the installed package only
# (find_package(armctl 0.2 REQUIRED)) and runs them; then configures armctl as a subproject and
# checks that its tests, benchmarks and cross-checks are off. Run by ctest (test install_examples).
#   scripts/test-install.sh BUILD_DIR
set -euo pipefail
src="$(cd "$(dirname "$0")/.." && pwd)"
build="$(cd "${1:?usage: test-install.sh BUILD_DIR}" && pwd)"
prefix="$build/install-test"
rm -rf "$prefix" "$build/examples" "$build/subproject"
cmake --install "$build" --prefix "$prefix" > /dev/null
test -f "$prefix/lib/cmake/armctl/armctlConfig.cmake"
test -f "$prefix/include/armctl/rt/controller.hpp"
test -f "$prefix/include/armctl/version.hpp"
test ! -e "$prefix/include/armctl/cli"

# The installed Python package imports and runs (when the build has it).
if [ -d "$build/python/armctl" ]; then
  pkg="$(dirname "$(find "$prefix" -path '*/armctl/__init__.py' | head -1)")"
  PYTHONPATH="$(dirname "$pkg")" /usr/bin/python3 -c \
    "import armctl, sys; sc = armctl.load_scenario(sys.argv[1], ['simulation.duration=0.5']); \
assert armctl.run(sc).status == 'ok'; print('installed Python package:', armctl.__file__)" \
    "$prefix/share/armctl/scenarios/paper.yaml"
fi

# The installed `armctl reproduce` from a directory without ./scenarios: it must use (and name)
# the installed scenarios, not the source tree's, and their ../models paths must resolve there.
work="$build/install-test-reproduce"
rm -rf "$work" && mkdir -p "$work"
(cd "$work" && "$prefix/bin/armctl" reproduce --quick --no-figures --quiet --out out > reproduce.txt)
first="$(head -1 "$work/reproduce.txt")"
installed="$(cd "$prefix/share/armctl/scenarios" && pwd -P)"  # the executable's path is resolved
if [ "$first" != "scenarios: $installed" ]; then
  echo "FAIL: installed armctl reproduce used '$first', not $installed" >&2
  exit 1
fi
test -f "$work/out/report.md"
echo "installed armctl reproduce: $first"

launcher=()
if command -v ccache > /dev/null; then
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
fi
cmake -S "$src/examples" -B "$build/examples" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$prefix" "${launcher[@]}" > /dev/null
cmake --build "$build/examples" -j2
ctest --test-dir "$build/examples" --output-on-failure -V | grep -E "^[0-9]+: |tests passed|Failed"

# As a subproject: only the library and the CLI.
mkdir -p "$build/subproject/src"
cat > "$build/subproject/src/CMakeLists.txt" <<CMAKE
cmake_minimum_required(VERSION 3.25)
project(outer LANGUAGES CXX)
add_subdirectory("$src" armctl)
CMAKE
cmake -S "$build/subproject/src" -B "$build/subproject/build" -DCMAKE_BUILD_TYPE=Release > /dev/null
targets="$(cmake --build "$build/subproject/build" --target help)"
if grep -E "test_|_bench|crosscheck|^\.\.\. docs" <<< "$targets"; then
  echo "FAIL: development targets present when armctl is a subproject" >&2
  exit 1
fi
grep -q "armctl_core" <<< "$targets"
echo "install + examples + subproject: ok"
