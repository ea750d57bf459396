#!/usr/bin/env bash
# Every tracked C/C++ file is formatted as the committed .clang-format says (ctest clang_format);
# names the files that are not. Usage: scripts/check-format.sh [CLANG_FORMAT]
set -euo pipefail
cd "$(dirname "$0")/.."
cf=${1:-clang-format}
if git rev-parse --is-inside-work-tree >/dev/null 2>&1; then
  mapfile -t files < <(git ls-files '*.cpp' '*.hpp' '*.h' '*.c')
else
  mapfile -t files < <(find src tests bench examples fuzz python \( -name '*.cpp' -o -name '*.hpp' \
    -o -name '*.h' -o -name '*.c' \) -type f)
fi
bad=()
for f in "${files[@]}"; do
  "$cf" --dry-run -Werror "$f" >/dev/null 2>&1 || bad+=("$f")
done
if [ ${#bad[@]} -gt 0 ]; then
  echo "check-format: not formatted (fix with: $cf -i FILE): ${bad[*]}" >&2
  exit 1
fi
echo "check-format: ${#files[@]} files formatted as .clang-format says"
