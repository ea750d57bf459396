#!/usr/bin/env bash
# Runs every committed scenario into OUT/<scenario>/ with the given armctl, so that two builds'
# outputs can be compared:  scripts/scenario-outputs.sh build/armctl OUT [REF]
# With REF (an earlier OUT), diffs log.csv byte for byte and summary.json without stats.wall_s
# and git_revision (wall-clock time and the build differ between any two runs); exit 1 on any
# difference.
set -euo pipefail
cd "$(dirname "$0")/.."
armctl=$(realpath "$1"); out=$2; ref=${3:-}
mkdir -p "$out"
for f in scenarios/*.yaml; do
  name=$(basename "$f" .yaml)
  rc=0
  "$armctl" run "$f" --out "$out/$name" --quiet || rc=$?
  echo "$name exit $rc"
done
[ -z "$ref" ] && exit 0
status=0
strip() { python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); d["stats"].pop("wall_s",None); d.pop("git_revision",None); print(json.dumps(d,indent=1,sort_keys=True))' "$1"; }
for d in "$ref"/*/; do
  name=$(basename "$d")
  cmp -s "$d/log.csv" "$out/$name/log.csv" || { echo "DIFF $name/log.csv"; status=1; }
  diff <(strip "$d/summary.json") <(strip "$out/$name/summary.json") >/dev/null ||
    { echo "DIFF $name/summary.json"; status=1; }
done
[ $status = 0 ] && echo "all outputs identical"
exit $status
