#!/usr/bin/env bash
# Bad input to the out-of-fold and open-vocabulary paths: each case prints ONE line, exits 2 and
# writes nothing. More folds than sequences; a model trained with another class split; a model
# whose geometry frame disagrees with the preset; --choose values outside [0, 1] or too few folds; lm.geometry unlike train.geometry; a simulator preset naming an unknown class.
# usage: crossval_bad_input.sh <nova> <source-dir> <shared-data-dir>
set -u
NOVA=$1
SRC=$2
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fail=0
"$NOVA" simulate --preset "$SRC/configs/sim/kitti_demo.yaml" --format kitti --scenes 3 --out "$T/kitti" --quiet || { echo "simulate failed"; exit 1; }
"$NOVA" simulate --preset "$SRC/configs/sim/nuscenes.yaml" --format nuscenes --scenes 1 --out "$T/nus" --quiet || { echo "simulate failed"; exit 1; }

source "$SRC/tests/cli/lib/check_error.sh"

check too_many_folds "--folds 4 is more than the 3 sequences" \
  "$NOVA" crossval --config "$SRC/configs/kitti.yaml" --data "$T/kitti" --detector sim_ov --folds 4 --scorers kinematic --out "$T/out_too_many_folds"
check unknown_scorer "unknown scorer 'oracel'" \
  "$NOVA" crossval --config "$SRC/configs/kitti.yaml" --data "$T/kitti" --detector sim_ov --scorers kinematic,oracel --out "$T/out_unknown_scorer"
check choose_veto_value "--choose veto: '1.5' is not a number in [0, 1]" \
  "$NOVA" crossval --config "$SRC/configs/kitti.yaml" --data "$T/kitti" --detector sim_ov --folds 3 --choose veto=0,1.5 --out "$T/out_choose_veto_value"
check choose_veto_folds "--choose needs --folds >= 3" \
  "$NOVA" crossval --config "$SRC/configs/kitti.yaml" --data "$T/kitti" --detector sim_ov --folds 2 --choose veto=0.1 --out "$T/out_choose_veto_folds"
if "$NOVA" version | grep -q "language-model scorer: built"; then  # the LM cases need libtorch
  check model_split "was trained with Base [car, cyclist] / Novel [pedestrian], but $SRC/configs/nuscenes.yaml has Base" \
    "$NOVA" track --config "$SRC/configs/nuscenes.yaml" --data "$T/nus" --detector sim_ov --scorer lm --model "$SRC/models/nova-tiny-kitti" --out "$T/out_model_split"
  sed 's/geometry_frame: track_extrapolated/geometry_frame: track_relative/' "$SRC/configs/kitti.yaml" > "$T/relative.yaml"
  sed -i "s#model: models/nova-tiny-kitti#model: $SRC/models/nova-tiny-kitti#" "$T/relative.yaml"
  check model_frame "uses the track_extrapolated geometry frame, but $T/relative.yaml says train.geometry_frame: track_relative" \
    "$NOVA" track --config "$T/relative.yaml" --data "$T/kitti" --detector sim_ov --scorer lm --out "$T/out_model_frame"
  printf 'extends: %s\ntrain: {geometry: text}\n' "$SRC/configs/kitti.yaml" > "$T/text_trained.yaml"
  check prompt_geometry "$T/text_trained.yaml: lm.geometry is box but train.geometry is text" \
    "$NOVA" track --config "$T/text_trained.yaml" --data "$T/kitti" --detector sim_ov --scorer lm --model "$SRC/models/nova-tiny-kitti-extrapolated" --out "$T/out_prompt_geometry"
fi
sed 's/fp_classes: {car: 3, pedestrian: 2, truck: 1, bicycle: 1}/fp_classes: {car: 3, pedestrain: 2, truck: 1, bicycle: 1}/' \
  "$SRC/configs/sim/nuscenes.yaml" > "$T/sim_bad.yaml"
check sim_unknown_class "detector.fp_classes.pedestrain: not a class of sim.classes" \
  "$NOVA" simulate --preset "$T/sim_bad.yaml" --format nuscenes --out "$T/out_sim_unknown_class" --quiet
exit $fail
