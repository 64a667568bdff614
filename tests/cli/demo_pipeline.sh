#!/usr/bin/env bash
# The README's main job end to end: simulate → track → eval → viz; the evaluation must be real
# (sAMOTA of the kinematic tracker on the demo set well above zero for Car) and deterministic.
# usage: demo_pipeline.sh <nova> <source-dir> <shared-data-dir>
set -eu
NOVA=$1
SRC=$2
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
for run in a b; do
  "$NOVA" simulate --preset "$SRC/configs/sim/kitti_demo.yaml" --format kitti --out "$T/$run/data" --quiet
  "$NOVA" track --config "$SRC/configs/kitti.yaml" --data "$T/$run/data" --detector sim_ov --out "$T/$run/res" 2>/dev/null
  "$NOVA" eval --protocol kitti --config "$SRC/configs/kitti.yaml" --gt "$T/$run/data" --results "$T/$run/res" \
    --json "$T/$run/eval.json" > "$T/$run/table.txt" 2>/dev/null
  "$NOVA" viz --config "$SRC/configs/kitti.yaml" --gt "$T/$run/data" --results "$T/$run/res" --out "$T/$run/viewer" >/dev/null
done
cmp "$T/a/table.txt" "$T/b/table.txt" || { echo "FAIL: demo not deterministic"; exit 1; }
cmp "$T/a/viewer/index.html" "$T/b/viewer/index.html" || { echo "FAIL: demo viewer not deterministic"; exit 1; }
cat "$T/a/table.txt"
car=$(awk '$1 == "Car" {print $2}' "$T/a/table.txt")
awk -v s="$car" 'BEGIN { if (s + 0 < 30) { print "FAIL: Car sAMOTA " s " below 30"; exit 1 } }'
grep -q '^Base' "$T/a/table.txt" && grep -q '^Novel' "$T/a/table.txt" || { echo "FAIL: no Base/Novel rows"; exit 1; }
echo "ok: demo pipeline deterministic, Car sAMOTA $car"
