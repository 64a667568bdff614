#!/usr/bin/env bash
# `nova ablate` end to end on a small simulated KITTI set with a kinematic-only grid (no training,
# so it runs in seconds): the table has one row per variant with the out-of-fold numbers of
# `nova crossval`, a second run reuses every row, a changed row alone is run again, and a bad grid
# is one line of error, exit 2, nothing written.
# usage: ablate.sh <nova> <source-dir> <shared-data-dir>
set -u
NOVA=$1
SRC=$2
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fail=0
"$NOVA" simulate --preset "$SRC/configs/sim/kitti_demo.yaml" --format kitti --scenes 4 --out "$T/data" --quiet || { echo "simulate failed"; exit 1; }
cat > "$T/grid.yaml" <<YAML
table: T
title: Reporting lost and young tracks
preset: $SRC/configs/kitti.yaml
scorer: kinematic
expect: "reporting them helps"
variants:
  - name: reported (the preset)
  - name: not reported
    set: {kinematic: {tracker: {warmup_output: false, emit_lost: false}}}
    paper: {All: 50}
YAML
run() { "$NOVA" ablate --grid "$T/grid.yaml" --data "$T/data" --detector sim_ov --folds 2 --out "$T/out" --quiet; }
run > "$T/table1.txt" 2> "$T/log1.txt" || { echo "FAIL: ablate exited $?"; cat "$T/log1.txt"; exit 1; }
cat "$T/table1.txt"
rows=$(grep -c '^| \(reported\|not reported\)' "$T/table1.txt")
[ "$rows" -eq 2 ] || { echo "FAIL: expected 2 rows, got $rows"; fail=1; }
# Every row has numbers (no dash) and the second shows the paper's value next to ours.
if grep '^| \(reported\|not reported\)' "$T/table1.txt" | grep -q '| – |'; then echo "FAIL: a row has no numbers"; fail=1; fi
grep -q '(paper 50.00)' "$T/table1.txt" || { echo "FAIL: the paper's value is not shown"; fail=1; }
# The row numbers are crossval's pooled All sAMOTA.
want=$(/usr/bin/python3 -c "import json;print('%.2f'%(100*json.load(open('$T/out/reported_the_preset/summary.json'))['scorers']['kinematic']['rows']['All']['sAMOTA']['pooled']))")
grep -q "^| reported (the preset) | $want |" "$T/table1.txt" || { echo "FAIL: row 1 does not show the summary's All sAMOTA $want"; fail=1; }
# The row's setting took effect: the two rows' All MOTA differ.
[ "$(grep '^| \(reported\|not reported\)' "$T/table1.txt" | cut -d'|' -f6 | sort -u | wc -l)" -eq 2 ] || { echo "FAIL: both rows have the same MOTA"; fail=1; }
cmp -s "$T/table1.txt" "$T/out/table.md" || { echo "FAIL: table.md differs from the printed table"; fail=1; }
# A rerun reuses both rows and prints the same table.
run > "$T/table2.txt" 2> "$T/log2.txt" || { echo "FAIL: rerun exited $?"; fail=1; }
[ "$(grep -c ': cached in' "$T/log2.txt")" -eq 2 ] || { echo "FAIL: the rerun did not reuse both rows"; cat "$T/log2.txt"; fail=1; }
cmp -s "$T/table1.txt" "$T/table2.txt" || { echo "FAIL: the rerun's table differs"; fail=1; }
# Changing one row's keys runs that row alone again.
sed -i 's/emit_lost: false}/emit_lost: true}/' "$T/grid.yaml"
run > "$T/table3.txt" 2> "$T/log3.txt" || { echo "FAIL: third run exited $?"; fail=1; }
[ "$(grep -c ': cached in' "$T/log3.txt")" -eq 1 ] || { echo "FAIL: expected exactly one cached row"; cat "$T/log3.txt"; fail=1; }
grep -q 'emit_lost: true' "$T/out/not_reported/preset.yaml" || { echo "FAIL: the changed row's preset was not rewritten"; fail=1; }
# --preset lays the same rows over another base preset, and the table says which.
"$NOVA" ablate --grid "$T/grid.yaml" --preset "$SRC/configs/kitti_ab3dmot.yaml" --data "$T/data" --detector sim_ov \
  --folds 2 --out "$T/out_preset" --quiet > "$T/table4.txt" 2> "$T/log4.txt" || { echo "FAIL: --preset run exited $?"; cat "$T/log4.txt"; fail=1; }
grep -q '^Base preset: kitti_ab3dmot.yaml$' "$T/table4.txt" || { echo "FAIL: the table does not name the --preset"; fail=1; }
grep -q "extends: .*configs/kitti_ab3dmot.yaml" "$T/out_preset/not_reported/preset.yaml" || { echo "FAIL: the row does not extend --preset"; fail=1; }

source "$SRC/tests/cli/lib/check_error.sh"
printf 'table: T\ntitle: t\npreset: %s\nvariants:\n  - name: a\n  - name: a\n' "$SRC/configs/kitti.yaml" > "$T/dup.yaml"
check duplicate_row "variants[1].name: 'a' appears twice" \
  "$NOVA" ablate --grid "$T/dup.yaml" --data "$T/data" --detector sim_ov --out "$T/out_duplicate_row"
check missing_preset "--preset: $T/nope.yaml is not a file" \
  "$NOVA" ablate --grid "$T/grid.yaml" --preset "$T/nope.yaml" --data "$T/data" --out "$T/out_missing_preset"
check bad_budget "--budget must be a number in (0, 100]" \
  "$NOVA" ablate --grid "$T/grid.yaml" --data "$T/data" --budget 0 --out "$T/out_bad_budget"
check nan_budget "--budget: must be a finite number, got 'nan'" \
  "$NOVA" ablate --grid "$T/grid.yaml" --data "$T/data" --budget nan --out "$T/out_nan_budget"
check trailing_budget "--budget: not a number: '1abc'" \
  "$NOVA" ablate --grid "$T/grid.yaml" --data "$T/data" --budget 1abc --out "$T/out_trailing_budget"
exit $fail
