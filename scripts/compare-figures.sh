#!/usr/bin/env bash
# Pixel difference of the PNG figures of two `armctl reproduce` output directories (ImageMagick's
# compare): per image the share of pixels that differ at all (AE) and the normalised RMSE of the
# colour channels (0 = the same, 1 = white against black); then the median and the maximum.
#   scripts/compare-figures.sh OUT_BEFORE OUT_AFTER
set -euo pipefail
a=${1:?OUT_BEFORE}; b=${2:?OUT_AFTER}
command -v compare >/dev/null || { echo "needs ImageMagick's compare (apt-get install imagemagick)" >&2; exit 2; }
missing=0
table=$(mktemp)
trap 'rm -f "$table"' EXIT
while IFS= read -r f; do
  if [[ ! -f "$b/$f" ]]; then echo "missing in $b: $f"; missing=$((missing + 1)); continue; fi
  px=$(identify -format '%[fx:w*h]' "$a/$f")
  ae=$(compare -metric AE "$a/$f" "$b/$f" null: 2>&1 || true)
  rmse=$(compare -metric RMSE "$a/$f" "$b/$f" null: 2>&1 | sed -E 's/.*\((.*)\)/\1/' || true)
  awk -v f="$f" -v ae="$ae" -v px="$px" -v r="$rmse" 'BEGIN { printf "%-70s %8.4f %% %.5f\n", f, 100 * ae / px, r }'
done < <(cd "$a" && find . -name '*.png' | sort) | tee "$table"
median_max() {  # column $1 of the table: median and maximum
  sort -g -k"$1" "$table" | awk -v c="$1" '{ v[NR] = $c } END { if (NR) printf "median %s, max %s", v[int((NR + 1) / 2)], v[NR] }'
}
echo "$(wc -l < "$table") images: differing pixels (%) $(median_max 2); RMSE $(median_max 4)"
[[ $missing -eq 0 ]]
