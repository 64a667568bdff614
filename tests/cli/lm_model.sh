#!/usr/bin/env bash
# `nova model init/info` and `nova track --scorer lm` end to end: a random tiny model directory is
# written, loads back, tracks the first frames of a real KITTI sequence (skipped without the data),
# and bad model directories are one-line errors with exit code 2.
# usage: lm_model.sh <nova-binary> <source-dir> <shared-data-dir>
set -u
nova="$1"; src="$2"; shared="$3"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

"$nova" version | grep -q "language-model scorer: built" || { echo "built without libtorch"; exit 77; }
"$nova" model init --arch tiny --out "$tmp/tiny" --seed 3 --config "$src/configs/kitti.yaml" > "$tmp/init.txt" || fail "model init"
for f in config.json model.safetensors tokenizer.json geo_components.safetensors; do
  [ -s "$tmp/tiny/$f" ] || fail "missing $f"
done
grep -q '"num_hidden_layers": 4' "$tmp/tiny/config.json" || fail "config.json layers"
# The model gets the preset's train.geometry_frame (configs/kitti.yaml: track_extrapolated), in its
# geo_components metadata, so that the preset scores it; a preset that states none gives absolute.
grep -qx "geometry frame: track_extrapolated" "$tmp/init.txt" || fail "init frame: $(cat "$tmp/init.txt")"
grep -q '"nova.geometry_frame":"track_extrapolated"' "$tmp/tiny/geo_components.safetensors" || fail "frame not in the metadata"
"$nova" model info --model "$tmp/tiny" > "$tmp/info.txt" || fail "model info"
grep -q "4 layers, hidden 128, heads 4/2" "$tmp/info.txt" || fail "info: $(cat "$tmp/info.txt")"
# A second init into the same directory refuses to overwrite it.
"$nova" model init --arch tiny --out "$tmp/tiny" 2> "$tmp/err.txt"; rc=$?
[ $rc -eq 2 ] || fail "overwrite: exit $rc"
# Overridden shapes.
"$nova" model init --arch tiny --layers 2 --hidden 64 --heads 4 --kv-heads 1 --out "$tmp/small" \
  --config "$src/configs/kitti.yaml" > /dev/null || fail "init with overrides"
grep -q '"head_dim": 16' "$tmp/small/config.json" || fail "head_dim override"
"$nova" model init --arch tiny --hidden 60 --heads 8 --out "$tmp/bad" 2> "$tmp/err.txt"; rc=$?
[ $rc -eq 2 ] && [ $(wc -l < "$tmp/err.txt") -eq 1 ] || fail "bad shape: exit $rc, $(cat "$tmp/err.txt")"
# A truncated checkpoint is a one-line error.
cp -r "$tmp/tiny" "$tmp/broken"
head -c 1000 "$tmp/tiny/model.safetensors" > "$tmp/broken/model.safetensors"
"$nova" model info --model "$tmp/broken" 2> "$tmp/err.txt"; rc=$?
[ $rc -eq 2 ] && [ $(wc -l < "$tmp/err.txt") -eq 1 ] || fail "broken checkpoint: exit $rc, $(cat "$tmp/err.txt")"

source "$src/tests/cli/lib/kitti_subset.sh"
kitti_subset "$shared" "$tmp/data"
echo "0003 empty 000000 000008" > "$tmp/data/seqmap.txt"
"$nova" track --config "$src/configs/kitti.yaml" --data "$tmp/data" --out "$tmp/out" --scorer lm \
  --model "$tmp/tiny" > "$tmp/track.txt" 2>&1 || fail "track: $(tail -3 "$tmp/track.txt")"
[ -s "$tmp/out/0003.txt" ] || ls "$tmp/out" | grep -q . || fail "no tracking output"
grep -q "geometry: box" "$tmp/track.txt" || fail "effective lm config not printed"
# The Llama family at the tiny shape: written, described, and tracking the same frames.
"$nova" model init --arch llama-tiny --out "$tmp/llama" --seed 3 --config "$src/configs/kitti.yaml" > /dev/null || fail "llama init"
grep -q '"model_type": "llama"' "$tmp/llama/config.json" || fail "llama config.json model_type"
grep -q '"rope_type": "llama3"' "$tmp/llama/config.json" || fail "llama config.json rope_scaling"
"$nova" model info --model "$tmp/llama" > "$tmp/info.txt" || fail "llama model info"
"$nova" track --config "$src/configs/kitti.yaml" --data "$tmp/data" --out "$tmp/out_llama" --scorer lm \
  --model "$tmp/llama" > "$tmp/track.txt" 2>&1 || fail "llama track: $(tail -3 "$tmp/track.txt")"
ls "$tmp/out_llama" | grep -q . || fail "no llama tracking output"
# The Phi-3 family at the tiny shape: fused qkv_proj / gate_up_proj in the checkpoint, LongRoPE in
# config.json, described and tracking the same frames; a shape override resamples the factor lists.
"$nova" model init --arch phi3-tiny --out "$tmp/phi" --seed 3 --config "$src/configs/kitti.yaml" > /dev/null || fail "phi3 init"
grep -q '"model_type": "phi3"' "$tmp/phi/config.json" || fail "phi3 config.json model_type"
grep -q '"type": "longrope"' "$tmp/phi/config.json" || fail "phi3 config.json rope_scaling"
grep -q 'self_attn.qkv_proj.weight' "$tmp/phi/model.safetensors" || fail "phi3 checkpoint without fused qkv_proj"
grep -q 'self_attn.q_proj.weight' "$tmp/phi/model.safetensors" && fail "phi3 checkpoint holds an unfused q_proj"
"$nova" model info --model "$tmp/phi" > "$tmp/info.txt" || fail "phi3 model info"
grep -q "phi3, 4 layers, hidden 128, heads 4/4" "$tmp/info.txt" || fail "phi3 info: $(cat "$tmp/info.txt")"
"$nova" track --config "$src/configs/kitti.yaml" --data "$tmp/data" --out "$tmp/out_phi" --scorer lm \
  --model "$tmp/phi" > "$tmp/track.txt" 2>&1 || fail "phi3 track: $(tail -3 "$tmp/track.txt")"
ls "$tmp/out_phi" | grep -q . || fail "no phi3 tracking output"
"$nova" model init --arch phi3-tiny --layers 2 --hidden 96 --heads 4 --kv-heads 2 --out "$tmp/phi_small" \
  --config "$src/configs/kitti.yaml" > /dev/null || fail "phi3 init with overrides"
"$nova" model info --model "$tmp/phi_small" > "$tmp/info.txt" || fail "phi3 small info"
grep -q "2 layers, hidden 96, heads 4/2 (head dim 24)" "$tmp/info.txt" || fail "phi3 small info: $(cat "$tmp/info.txt")"
# What nova does not implement is a one-line error naming the key: an unknown family, a partial
# rotary factor, a fused weight of the wrong shape.
cp -r "$tmp/phi" "$tmp/bad_family"
sed -i 's/"model_type": "phi3"/"model_type": "phimoe"/' "$tmp/bad_family/config.json"
"$nova" model info --model "$tmp/bad_family" 2> "$tmp/err.txt"; rc=$?
[ $rc -eq 2 ] && [ $(wc -l < "$tmp/err.txt") -eq 1 ] && grep -q "model_type" "$tmp/err.txt" || fail "phimoe: exit $rc, $(cat "$tmp/err.txt")"
cp -r "$tmp/phi" "$tmp/bad_rotary"
sed -i 's/"attention_bias": false,/"attention_bias": false, "partial_rotary_factor": 0.75,/' "$tmp/bad_rotary/config.json"
"$nova" model info --model "$tmp/bad_rotary" 2> "$tmp/err.txt"; rc=$?
[ $rc -eq 2 ] && [ $(wc -l < "$tmp/err.txt") -eq 1 ] && grep -q "partial_rotary_factor" "$tmp/err.txt" || fail "partial rotary: exit $rc, $(cat "$tmp/err.txt")"
"$nova" model init --arch phi3-tiny --kv-heads 2 --out "$tmp/phi_gqa" --seed 3 --config "$src/configs/kitti.yaml" > /dev/null || fail "phi3 gqa init"
cp -r "$tmp/phi" "$tmp/bad_fused"
cp "$tmp/phi_gqa/model.safetensors" "$tmp/bad_fused/model.safetensors"  # qkv_proj [256, 128] under 4 KV heads
"$nova" model info --model "$tmp/bad_fused" 2> "$tmp/err.txt"; rc=$?
[ $rc -eq 2 ] && [ $(wc -l < "$tmp/err.txt") -eq 1 ] && grep -q "qkv_proj.weight: shape \[256, 128\]" "$tmp/err.txt" || fail "wrong fused shape: exit $rc, $(cat "$tmp/err.txt")"
echo "ok"
