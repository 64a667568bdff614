#!/usr/bin/env bash
# Hostile input (issue 14): each case prints ONE error line of at most 300 characters naming the
# file and line or the flag, exits 2, writes nothing, and leaves what was at an output path alone.
# usage: hostile_input.sh <nova> <source-dir> <shared-data-dir>
set -u
NOVA=$1
SRC=$2
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fail=0
"$NOVA" simulate --preset "$SRC/configs/sim/kitti_demo.yaml" --format kitti --scenes 2 --out "$T/kitti" --quiet || { echo "simulate failed"; exit 1; }
"$NOVA" track --config "$SRC/configs/kitti.yaml" --data "$T/kitti" --detector sim_ov --out "$T/results" --quiet 2>/dev/null || { echo "track failed"; exit 1; }

source "$SRC/tests/cli/lib/check_error.sh"

# A copy of the simulated dataset with one file changed by the given command (run in the copy).
variant() {  # variant <name> <shell command>
  rm -rf "$T/$1"
  cp -r "$T/kitti" "$T/$1"
  (cd "$T/$1" && eval "$2")
}
det=$(cd "$T/kitti" && find detections -name '*.txt' | sort | head -1)
seq=$(basename "$det" .txt)

# Finding 5: integers are never cut to 32 bits; flags must be finite.
check scenes_overflow "--scenes: 99999999999 is out of range" \
  "$NOVA" simulate --preset "$SRC/configs/sim/kitti_demo.yaml" --format kitti --scenes 99999999999 --out "$T/out_scenes_overflow"
check scenes_bound "--scenes: must be between 1 and 1000000" \
  "$NOVA" simulate --preset "$SRC/configs/sim/kitti_demo.yaml" --format kitti --scenes 2000000 --out "$T/out_scenes_bound"
if "$NOVA" model --help >/dev/null 2>&1; then
  check vocab_overflow "--vocab: 1000000000000 is out of range" \
    "$NOVA" model init --arch tiny --out "$T/out_vocab_overflow" --vocab 1000000000000 --config "$SRC/configs/kitti.yaml"
  # Finding 4: a shape is checked against the machine's memory before anything is allocated.
  check hidden_budget "for its fp32 parameters, more than the" \
    "$NOVA" model init --arch tiny --out "$T/out_hidden_budget" --hidden 1048576 --config "$SRC/configs/kitti.yaml"
  check init_std_nan "--init-std: must be a finite number, got 'nan'" \
    "$NOVA" model init --arch tiny --out "$T/out_init_std_nan" --init-std nan --config "$SRC/configs/kitti.yaml"
  # Finding 4: config.json against the checkpoint's shapes, before the decoder is built.
  cp -r "$SRC/models/nova-tiny-kitti" "$T/wide_model"
  sed -i 's/"hidden_size": *[0-9]*/"hidden_size": 8192/' "$T/wide_model/config.json"
  check config_vs_checkpoint "config.json: the config implies model.embed_tokens.weight" \
    "$NOVA" track --config "$SRC/configs/kitti.yaml" --data "$T/kitti" --detector sim_ov --scorer lm --model "$T/wide_model" --out "$T/out_config_vs_checkpoint"  # Finding 8: --resume with no checkpoint in --out is refused before the scratch model is written
  # into OUT/init/ (it left 6 MB there).
  check resume_fresh "out_resume_fresh/checkpoint: no checkpoint to resume" \
    "$NOVA" train --config "$SRC/configs/kitti.yaml" --data "$T/kitti" --detector sim_ov --out "$T/out_resume_fresh" --resume
  check train_seed "--seed: must be >= 0" \
    "$NOVA" train --config "$SRC/configs/kitti.yaml" --data "$T/kitti" --detector sim_ov --out "$T/out_train_seed" --seed -1
  # An ensemble directory whose list names a path outside it (model_ensemble.hpp).
  mkdir -p "$T/bad_ensemble" && cp -r "$SRC/models/nova-tiny-kitti" "$T/bad_ensemble/a"
  echo '{"members": ["a", "../wide_model"]}' > "$T/bad_ensemble/ensemble.json"
  check ensemble_escape "bad_ensemble/ensemble.json: members[1] '../wide_model'" \
    "$NOVA" track --config "$SRC/configs/kitti.yaml" --data "$T/kitti" --detector sim_ov --scorer lm --model "$T/bad_ensemble" --out "$T/out_ensemble_escape"
  # Commands that read one model (not the LM scorer) say what an ensemble directory is.
  check ensemble_as_one_model "an ensemble of models (ensemble.json); here give one member's directory" \
    "$NOVA" model info --model "$SRC/models/nova-tiny-nuscenes-sim"
fi

# Finding 2: the report writers refuse to replace a symlink or a device, before evaluating.
echo "keep" > "$T/target.json"
ln -s "$T/target.json" "$T/link.json"
check json_symlink "link.json: is a symbolic link; refusing to replace it" \
  "$NOVA" eval --protocol kitti --gt "$T/kitti" --results "$T/results" --json "$T/link.json"
[ -L "$T/link.json" ] && [ "$(cat "$T/target.json")" = keep ] || { echo "FAIL json_symlink: the symlink or its target changed"; fail=1; }
check json_device "/dev/null: exists and is not a regular file" \
  "$NOVA" eval --protocol kitti --gt "$T/kitti" --results "$T/results" --json /dev/null
[ -c /dev/null ] || { echo "FAIL json_device: /dev/null is no longer a device"; fail=1; }

# Findings 6 and 7: a directory in place of a file, NUL bytes, duplicate keys and entries.
mkdir -p "$T/preset_dir"
check preset_is_dir "preset_dir: is a directory, expected a file (the preset)" \
  "$NOVA" track --config "$T/preset_dir" --data "$T/kitti" --detector sim_ov --out "$T/out_preset_is_dir"
{ cat "$SRC/configs/kitti.yaml"; printf 'dataset: kitti\n'; } > "$T/dup.yaml"
check preset_duplicate_key "duplicate key 'dataset'" \
  "$NOVA" track --config "$T/dup.yaml" --data "$T/kitti" --detector sim_ov --out "$T/out_preset_duplicate_key"
variant seqmap_twice "head -1 seqmap.txt >> seqmap.txt"
check seqmap_twice "is listed twice" \
  "$NOVA" track --config "$SRC/configs/kitti.yaml" --data "$T/seqmap_twice" --detector sim_ov --out "$T/out_seqmap_twice"
variant det_dir "rm '$det' && mkdir '$det'"
check det_dir "$seq.txt: is a directory, expected a file" \
  "$NOVA" track --config "$SRC/configs/kitti.yaml" --data "$T/det_dir" --detector sim_ov --out "$T/out_det_dir"
variant det_nul "printf '0,2,1,2,3,4,0.5,1.5,1.6,4,0,1.5,10\\0,0,0\\n' >> '$det'"
check det_nul "contains a NUL byte" \
  "$NOVA" track --config "$SRC/configs/kitti.yaml" --data "$T/det_nul" --detector sim_ov --out "$T/out_det_nul"
# Finding 4: a frame number sizes no allocation.
variant det_frame "printf '100000000,2,1,2,3,4,0.5,1.5,1.6,4,0,1.5,10,0,0\\n' >> '$det'"
check det_frame "field 'frame': 100000000 exceeds the largest supported frame index 1000000" \
  "$NOVA" track --config "$SRC/configs/kitti.yaml" --data "$T/det_frame" --detector sim_ov --out "$T/out_det_frame"
# Finding 6: a 1 MB field is not echoed whole.
variant det_huge "head -c 1000000 /dev/zero | tr '\\0' 'x' > big && { printf '0,2,1,2,3,4,0.5,1.5,1.6,4,0,1.5,'; cat big; printf ',0,0\\n'; } >> '$det' && rm big"
check det_huge "field" \
  "$NOVA" track --config "$SRC/configs/kitti.yaml" --data "$T/det_huge" --detector sim_ov --out "$T/out_det_huge"
# Finding 9: simulating over an existing dataset would orphan its old sequence files.
mkdir -p "$T/out_existing"; echo old > "$T/out_existing/0000.txt"
err=$("$NOVA" simulate --preset "$SRC/configs/sim/kitti_demo.yaml" --format kitti --scenes 1 --out "$T/out_existing" 2>&1 >/dev/null)
if [ $? -eq 2 ] && printf '%s' "$err" | grep -qF "already holds files" && [ "$(cat "$T/out_existing/0000.txt")" = old ]; then
  echo "ok   simulate_existing: $err"
else
  echo "FAIL simulate_existing: $err"; fail=1
fi
"$NOVA" simulate --preset "$SRC/configs/sim/kitti_demo.yaml" --format kitti --scenes 1 --out "$T/out_existing" --overwrite --quiet > /dev/null \
  && [ -f "$T/out_existing/seqmap.txt" ] && [ "$(wc -l < "$T/out_existing/seqmap.txt")" -eq 1 ] || { echo "FAIL simulate --overwrite"; fail=1; }
exit $fail
