#!/usr/bin/env bash
# The README's first command: set up, build, and run nova's main job on data it makes itself —
# simulate a small deterministic KITTI-format scene set, track it, evaluate the result.
#   bash scripts/demo.sh            (OUT=demo_out by default; BUILD=build)
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${BUILD:-build}
OUT=${OUT:-demo_out}
JOBS=${JOBS:-$(nproc)}

bash scripts/setup.sh
cmake -S . -B "$BUILD" -DCMAKE_BUILD_TYPE=Release > /dev/null
cmake --build "$BUILD" -j"$JOBS"
NOVA="$BUILD/apps/nova/nova"

echo "[demo] simulating a KITTI-format scene set (configs/sim/kitti_demo.yaml, seed 7)"
rm -rf "$OUT"
"$NOVA" simulate --preset configs/sim/kitti_demo.yaml --format kitti --out "$OUT/data" --quiet
# The language model (bundled models/nova-tiny-kitti-extrapolated) on configs/kitti.yaml's kinematic prior;
# SCORER=kinematic runs the baseline alone.
SCORER=${SCORER:-lm}
echo "[demo] tracking with the $SCORER scorer"
"$NOVA" track --config configs/kitti.yaml --data "$OUT/data" --detector sim_ov --scorer "$SCORER" --out "$OUT/results"
echo "[demo] evaluating (KITTI protocol, 3D IoU 0.25)"
"$NOVA" eval --protocol kitti --config configs/kitti.yaml --gt "$OUT/data" --results "$OUT/results" \
  --json "$OUT/eval.json" --markdown "$OUT/eval.md"
echo "[demo] viewer of the first sequence with the evaluator's events: $OUT/viewer/index.html"
"$NOVA" viz --config configs/kitti.yaml --gt "$OUT/data" --results "$OUT/results" --out "$OUT/viewer" > /dev/null

# The same detections with the kinematic baseline and the oracle (association by ground-truth
# identity: the headroom of any associator), side by side with the LM.
echo "[demo] kinematic, lm and oracle on the same detections (sAMOTA / MOTA / IDS / FRAG / HOTA)"
mkdir -p "$OUT/compare"
for S in kinematic lm oracle; do
  "$NOVA" track --config configs/kitti.yaml --data "$OUT/data" --detector sim_ov --scorer "$S" \
    --out "$OUT/compare/$S" 2> "$OUT/compare/$S.log" || { cat "$OUT/compare/$S.log"; exit 1; }
  "$NOVA" eval --protocol kitti --config configs/kitti.yaml --gt "$OUT/data" --results "$OUT/compare/$S" \
    --no-per-sequence > "$OUT/compare/$S.txt" 2> /dev/null
done
printf "%-12s %-10s %8s %8s %6s %6s %8s\n" class scorer sAMOTA MOTA IDS FRAG HOTA
for row in Car Pedestrian Cyclist Base Novel; do
  for S in kinematic lm oracle; do
    awk -v row="$row" -v s="$S" 'NR == 1 { for (i = 1; i <= NF; ++i) col[$i] = i }
      $1 == row { printf "%-12s %-10s %8s %8s %6s %6s %8s\n", row, s, $col["sAMOTA"], $col["MOTA"], $col["IDS"], $col["FRAG"], $col["HOTA"] }' \
      "$OUT/compare/$S.txt"
  done
done
grep -h "changed" "$OUT/compare/lm.log" | sed 's/^# /[demo] /'

# The paper's setting: open-vocabulary scenes in nuScenes layout (label flips, Novel classes shown
# to the LM as Unknown), the bundled open-vocabulary model (configs/nuscenes.yaml's lm.model).
echo "[demo] open-vocabulary scenes, nuScenes layout (configs/sim/nuscenes.yaml, seed 7): kinematic, lm, oracle (AMOTA / MOTA / IDS / HOTA)"
"$NOVA" simulate --preset configs/sim/nuscenes.yaml --format nuscenes --out "$OUT/ov/data" --seed 7 --scenes 4 --quiet
for S in kinematic lm oracle; do
  "$NOVA" track --config configs/nuscenes.yaml --data "$OUT/ov/data" --detector sim_ov --scorer "$S" \
    --out "$OUT/ov/$S" 2> "$OUT/ov/$S.log" || { cat "$OUT/ov/$S.log"; exit 1; }
  "$NOVA" eval --protocol nuscenes --config configs/nuscenes.yaml --gt "$OUT/ov/data" --version v1.0-trainval \
    --eval-set all --results "$OUT/ov/$S/tracking_submission.json" > "$OUT/ov/$S.txt" 2> /dev/null
done
printf "%-12s %-10s %8s %8s %6s %8s\n" class scorer AMOTA MOTA IDS HOTA
for row in Base Novel; do
  for S in kinematic lm oracle; do
    awk -v row="$row" -v s="$S" '$1 == "class" { for (i = 1; i <= NF; ++i) col[$i] = i }
      $1 == row { printf "%-12s %-10s %8s %8s %6s %8s\n", row, s, $col["AMOTA"], $col["MOTA"], $col["IDS"], $col["HOTA"] }' \
      "$OUT/ov/$S.txt"
  done
done
grep -h "changed" "$OUT/ov/lm.log" | sed 's/^# /[demo] /'
echo "[demo] results in $OUT/ (eval.json, eval.md, viewer/index.html; compare/ and ov/ for the three scorers)"
