#!/usr/bin/env bash
# Bad KITTI input to `nova track` / `nova eval`: each case must print ONE line naming path:line
# (or path + field), exit with code 2, and leave no result file behind.
# usage: kitti_bad_input.sh <nova> <source-dir> <shared-data-dir>
set -u
NOVA=$1
SRC=$2
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fail=0

"$NOVA" simulate --preset "$SRC/configs/sim/kitti_demo.yaml" --format kitti --scenes 1 --out "$T/good" --quiet || { echo "simulate failed"; exit 1; }
SEQ=$(awk '{print $1; exit}' "$T/good/seqmap.txt")
DET=$(ls "$T/good/detections")

source "$SRC/tests/cli/lib/check_error.sh"

fresh() { rm -rf "$T/case"; cp -r "$T/good" "$T/case"; }
CARF="$T/case/detections/$DET/Car/$SEQ.txt"
LAB="$T/case/label_02/$SEQ.txt"
track() { "$NOVA" track --config "$SRC/configs/kitti.yaml" --data "$T/case" --detector "$DET" --out "$T/out_$1"; }

fresh; sed -i '3s/^\([^,]*\),\([^,]*\),.*/\1,\2,1,2,3/' "$CARF"
check det_columns "$SEQ.txt:3: expected 15 fields, got 5" track det_columns
fresh; sed -i '2s/^\(\([^,]*,\)\{6\}\)[^,]*/\1nan/' "$CARF"
check det_nan "$SEQ.txt:2: field 'score': not finite" track det_nan
fresh; sed -i '2s/^\(\([^,]*,\)\{6\}\)[^,]*/\1abc/' "$CARF"
check det_text "$SEQ.txt:2: field 'score': not a number" track det_text
fresh; sed -i '2s/^\(\([^,]*,\)\{8\}\)[^,]*/\1-1.5/' "$CARF"
check det_negative_size "$SEQ.txt:2: field 'h/w/l': non-positive box size" track det_negative_size
fresh; sed -i '1s/^\([^,]*\),[^,]*,/\1,9,/' "$CARF"
check det_unknown_class "$SEQ.txt:1: field 'type': unknown class code 9" track det_unknown_class
fresh; sed -i '/^Tr_velo_to_cam/d' "$T/case/calib/$SEQ.txt"
check calib_missing_key "missing calibration key 'Tr_velo_to_cam'" track calib_missing_key
fresh; echo "9999 empty 000000 000010" >> "$T/case/seqmap.txt"
check seqmap_missing_file "seqmap.txt:2: sequence 9999: missing file" track seqmap_missing_file

# The evaluator on bad ground truth and bad results.
"$NOVA" track --config "$SRC/configs/kitti.yaml" --data "$T/good" --detector "$DET" --out "$T/res" >/dev/null 2>&1 || { echo "FAIL: tracking the good data"; exit 1; }
evaluate() { "$NOVA" eval --protocol kitti --config "$SRC/configs/kitti.yaml" --gt "$T/case" --results "$1" --json "$T/out_$2/eval.json"; }
fresh; sed -i '1s/ Car / Spaceship /; 1s/ Pedestrian / Spaceship /; 1s/ Cyclist / Spaceship /; 1s/ Van / Spaceship /; 1s/ DontCare / Spaceship /' "$LAB"
check gt_unknown_class "$SEQ.txt:1:" evaluate "$T/res" gt_unknown_class
fresh; cp -r "$T/res" "$T/badres"; sed -i '2s/^\(\([^ ]* \)\{12\}\)[^ ]*/\1nan/' "$T/badres/$SEQ.txt"
check result_nan "$SEQ.txt:2:" evaluate "$T/badres" result_nan

exit $fail
