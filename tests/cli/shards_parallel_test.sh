#!/usr/bin/env bash
# Three shards of one batch run at once by GNU parallel into one folder, merged by
# `facexfer report`, give what one batch gives: the same rows in the same order with the same
# outcomes, one summary and one report page.
# usage: shards_parallel_test.sh FACEXFER_BINARY SHARED_DIR      (exit 77: skipped)
set -euo pipefail
facexfer=$1; shared=$2
fail() { echo "FAIL: $*"; exit 1; }
if ! command -v parallel > /dev/null || [[ ! -d "$shared/bench/ict-dev" ]]; then
  [[ -z "${CI:-}" ]] || fail "CI is set but GNU parallel or the shared data ($shared) is missing"
  echo "skipped: GNU parallel or the shared data missing"; exit 77
fi
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
export FACEXFER_DATA="$shared/data" FACEXFER_CACHE="$work/cache"
case_dir="$shared/bench/ict-dev/ict-04-coarse-zup"
{ echo "mesh,landmarks,name"
  for i in 0 1 2 3 4 5; do echo "$case_dir/target.obj,$case_dir/manual_landmarks.pp,head$i"; done
  echo "broken.obj,,broken"; } > "$work/list.csv"
echo "v 1 2" > "$work/broken.obj"
options=(--no-expressions --no-glb --no-previews -q)

set +e
"$facexfer" batch --targets "$work/list.csv" --out "$work/whole" "${options[@]}"; whole_code=$?
parallel --halt never "$facexfer" batch --targets "$work/list.csv" --out "$work/sharded" --shard {}/3 "${options[@]}" ::: 1 2 3
"$facexfer" report "$work/sharded" -q; report_code=$?
set -e
[[ $whole_code -eq 6 && $report_code -eq 6 ]] || fail "exit codes: one batch $whole_code, merged shards $report_code (both 6: one target failed)"
for k in 1 2 3; do [[ -f "$work/sharded/summary-shard-$k-of-3.json" ]] || fail "shard $k wrote no summary"; done
for f in summary.json summary.csv report.html viewer.html; do [[ -f "$work/sharded/$f" ]] || fail "merged $f missing"; done
/usr/bin/python3 - "$work/whole/summary.json" "$work/sharded/summary.json" <<'PY'
import json, sys
whole, merged = (json.load(open(p)) for p in sys.argv[1:])
key = lambda r: (r['name'], r['status'], r['folded_triangles'], round(r['surface_distance_mean_iod'], 12))
assert [key(r) for r in whole['rows']] == [key(r) for r in merged['rows']], (whole['rows'], merged['rows'])
for k in ('targets', 'done', 'flagged', 'failed'):
    assert whole[k] == merged[k], k
assert merged['targets'] == 7 and merged['failed'] == 1
print('ok   merged %d rows = one batch\'s, in list order' % merged['targets'])
PY
lines=$(wc -l < "$work/sharded/summary.csv")
[[ $lines -eq 8 ]] || fail "merged summary.csv has $lines lines, expected 8"
rows=$(grep -c '<tr class=' "$work/sharded/report.html")
[[ $rows -eq 7 ]] || fail "merged report.html has $rows target rows, expected 7"
echo "ok   merged summary.csv and report.html"
