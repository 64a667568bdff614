#!/usr/bin/env bash
# The bundled model (models/nova-tiny-kitti) with configs/kitti.yaml's motion-gated association
# tracks two dev sequences it was not trained on (0011: cars, 0017: pedestrians + a cyclist) to
# the sAMOTA measured when it was committed, within a small margin (docs/lm_tracking.md); the
# faithful preset (configs/kitti_nova_release.yaml) keeps the release's ungated settings.
# Skipped without libtorch or the shared KITTI data.
# usage: lm_track_kitti.sh <nova-binary> <source-dir> <shared-data-dir>
set -u
nova="$1"; src="$2"; shared="$3"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
"$nova" version | grep -q "language-model scorer: built" || { echo "built without libtorch"; exit 77; }
kitti="$shared/kitti-tracking-train"
[ -f "$kitti/seqmap.txt" ] || { echo "no KITTI data"; exit 77; }
kitti=$(cd "$kitti" && pwd)
mkdir -p "$tmp/data"
for d in calib detections label_02; do ln -s "$kitti/$d" "$tmp/data/$d"; done
printf "0011 empty 000000 000373\n0017 empty 000000 000145\n" > "$tmp/data/seqmap.txt"
cd "$src"  # the preset names the bundled model relative to the repository
"$nova" track --config configs/kitti.yaml --data "$tmp/data" --out "$tmp/out" --scorer lm > "$tmp/track.txt" 2>&1 \
  || fail "track: $(tail -3 "$tmp/track.txt")"
grep -q "motion: constant_velocity" "$tmp/track.txt" || fail "lm.tracker overlay not in effect"
"$nova" eval --protocol kitti --config configs/kitti.yaml --gt "$tmp/data" --results "$tmp/out" > "$tmp/eval.txt" 2>&1 \
  || fail "eval: $(tail -3 "$tmp/eval.txt")"
samota() { awk -v c="$1" '$1 == c { print $2; exit }' "$tmp/eval.txt"; }
# Measured at commit on 0011 + 0017: Car 87.99, Pedestrian 75.99, Cyclist 47.50.
for pair in "Car 87.0" "Pedestrian 74.0" "Cyclist 45.0"; do
  set -- $pair
  v=$(samota "$1")
  [ -n "$v" ] || fail "no $1 row: $(cat "$tmp/eval.txt")"
  awk -v v="$v" -v f="$2" 'BEGIN { exit !(v >= f) }' || fail "$1 sAMOTA $v below $2"
done
# The faithful preset: no class gate, no motion model (first frames only: it scores every pair).
printf "0017 empty 000000 000010\n" > "$tmp/data/seqmap.txt"
"$nova" track --config configs/kitti_nova_release.yaml --data "$tmp/data" --out "$tmp/rel" --scorer lm \
  > "$tmp/rel.txt" 2>&1 || fail "release preset: $(tail -3 "$tmp/rel.txt")"
grep -q "class_gate: false" "$tmp/rel.txt" && grep -q "motion: none" "$tmp/rel.txt" || fail "release settings not in effect"
echo "ok"
