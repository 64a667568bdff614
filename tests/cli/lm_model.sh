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
# An unsupported family is a one-line error naming the key.
cp -r "$tmp/llama" "$tmp/phi"
sed -i 's/"model_type": "llama"/"model_type": "phi3"/' "$tmp/phi/config.json"
"$nova" model info --model "$tmp/phi" 2> "$tmp/err.txt"; rc=$?
[ $rc -eq 2 ] && [ $(wc -l < "$tmp/err.txt") -eq 1 ] && grep -q "model_type" "$tmp/err.txt" || fail "phi3: exit $rc, $(cat "$tmp/err.txt")"
echo "ok"
