#!/usr/bin/env bash
# The bundled models track two dev sequences they were not trained on (0011: cars, 0017:
# pedestrians + a cyclist) to the sAMOTA measured when they were committed, within a small margin:
# configs/kitti.yaml's default (models/nova-tiny-kitti-extrapolated vetoing the kinematic scorer's
# pairs; within 0.5 of the kinematic scorer on every class there, and changing >= 1 % of its
# associations) and configs/kitti_lm_motion_gated.yaml (models/nova-tiny-kitti); the faithful preset
# (configs/kitti_nova_release.yaml) keeps the release's ungated settings.
# Skipped without libtorch or the shared KITTI data.
# usage: lm_track_kitti.sh <nova-binary> <source-dir> <shared-data-dir>
set -u
nova="$1"; src="$2"; shared="$3"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
"$nova" version | grep -q "language-model scorer: built" || { echo "built without libtorch"; exit 77; }
source "$src/tests/cli/lib/kitti_subset.sh"
kitti_subset "$shared" "$tmp/data"
printf "0011 empty 000000 000373\n0017 empty 000000 000145\n" > "$tmp/data/seqmap.txt"
cd "$src"  # the preset names the bundled model relative to the repository
# samota EVAL-OUTPUT CLASS: the class's sAMOTA column of a `nova eval` table.
samota() { awk -v c="$2" '$1 == c { print $2; exit }' "$1"; }
# track_and_check PRESET EXPECTED-LINE "Class floor" ...
track_and_check() {
  local preset="$1" expect="$2"; shift 2
  "$nova" track --config "$preset" --data "$tmp/data" --out "$tmp/out" --scorer lm > "$tmp/track.txt" 2>&1 \
    || fail "$preset: track: $(tail -3 "$tmp/track.txt")"
  grep -q "$expect" "$tmp/track.txt" || fail "$preset: '$expect' not in effect"
  "$nova" eval --protocol kitti --config "$preset" --gt "$tmp/data" --results "$tmp/out" > "$tmp/eval.txt" 2>&1 \
    || fail "$preset: eval: $(tail -3 "$tmp/eval.txt")"
  for pair in "$@"; do
    set -- $pair
    v=$(samota "$tmp/eval.txt" "$1")
    [ -n "$v" ] || fail "$preset: no $1 row: $(cat "$tmp/eval.txt")"
    awk -v v="$v" -v f="$2" 'BEGIN { exit !(v >= f) }' || fail "$preset: $1 sAMOTA $v below $2"
  done
  rm -rf "$tmp/out"
}
# Measured at commit on 0011 + 0017, with track-mean output scores (the kinematic tracker: Car
# 88.64, Pedestrian 80.73, Cyclist 47.45): default Car 88.95, Pedestrian 80.45, Cyclist 47.40
# (the model before, absolute features: 89.02, 80.73, 47.45); motion-gated 88.76, 80.72, 47.50.
track_and_check configs/kitti.yaml "kinematic_prior: {weight: 0, veto: 0.08, veto_margin: 1, suppress_vetoed: false, rescue: 0, rescue_distance: 0}" "Car 88.8" "Pedestrian 80.0" "Cyclist 45.0"
grep -q "output_score: track_mean" "$tmp/track.txt" || fail "configs/kitti.yaml: track-mean output scores not in effect"
cp "$tmp/eval.txt" "$tmp/eval_lm.txt"
# The default LM setting is within 0.5 sAMOTA of the kinematic scorer on every class of this subset
# (two sequences; the out-of-fold comparison over all ten is docs/experiments/crossval.md's).
"$nova" track --config configs/kitti.yaml --data "$tmp/data" --out "$tmp/kin" --scorer kinematic > "$tmp/kin.txt" 2>&1 \
  || fail "kinematic: $(tail -3 "$tmp/kin.txt")"
"$nova" eval --protocol kitti --config configs/kitti.yaml --gt "$tmp/data" --results "$tmp/kin" > "$tmp/eval_kin.txt" 2>&1 \
  || fail "kinematic eval: $(tail -3 "$tmp/eval_kin.txt")"
for c in Car Pedestrian Cyclist; do
  l=$(samota "$tmp/eval_lm.txt" "$c")
  k=$(samota "$tmp/eval_kin.txt" "$c")
  [ -n "$l" ] && [ -n "$k" ] && awk -v l="$l" -v k="$k" 'BEGIN { exit !(l >= k - 0.5) }' || fail "$c: lm $l below kinematic $k - 0.5"
done
# The LM did take part: it was asked about the kinematic scorer's pairs and vetoed some (194 of 5410
# at commit), and changed at least 1 % of the associations (83 of 4775, 1.74 %, at commit).
grep -Eq "^# lm scored [0-9]{4,} pairs the kinematic scorer accepted and vetoed [1-9][0-9]* " "$tmp/track.txt" \
  || fail "no LM summary: $(grep '^# lm' "$tmp/track.txt")"
changed=$(sed -n 's/^# lm changed [0-9]* of [0-9]* associations (\([0-9.]*\) %)$/\1/p' "$tmp/track.txt")
awk -v p="$changed" 'BEGIN { exit !(p != "" && p >= 1.0) }' || fail "lm changed '$changed' % of the associations (want >= 1)"
track_and_check configs/kitti_lm_motion_gated.yaml "motion: constant_velocity" "Car 88.0" "Pedestrian 80.0" "Cyclist 45.0"
# --pair-log: one CSV row per pair the LM was asked about (first frames of 0017 only); the LM
# alone has no prior, so there it is a one-line error and nothing is written.
printf "0017 empty 000000 000010\n" > "$tmp/data/seqmap.txt"
"$nova" track --config configs/kitti.yaml --data "$tmp/data" --out "$tmp/pl" --scorer lm --pair-log "$tmp/pairs.csv" \
  > "$tmp/pl.txt" 2>&1 || fail "pair log: $(tail -3 "$tmp/pl.txt")"
n=$(sed -n 's/^# lm scored \([0-9]*\) pairs.*/\1/p' "$tmp/pl.txt")
[ -n "$n" ] && [ "$n" -gt 0 ] || fail "no pair count: $(grep '^# lm' "$tmp/pl.txt")"
head -1 "$tmp/pairs.csv" | grep -q "^sequence,frame,track_id,detection,label,p_prior,p_refiner,vetoed," || fail "pair log header"
[ $(($(wc -l < "$tmp/pairs.csv") - 1)) -eq "$n" ] || fail "pair log rows $(wc -l < "$tmp/pairs.csv") for $n pairs"
"$nova" track --config configs/kitti_lm_motion_gated.yaml --data "$tmp/data" --out "$tmp/pl2" --scorer lm \
  --pair-log "$tmp/pairs2.csv" 2> "$tmp/err.txt"; rc=$?
[ $rc -eq 2 ] && [ $(wc -l < "$tmp/err.txt") -eq 1 ] && [ ! -e "$tmp/pairs2.csv" ] \
  || fail "pair log without a prior: exit $rc, $(cat "$tmp/err.txt")"
# The faithful preset: no class gate, no motion model (first frames only: it scores every pair).
printf "0017 empty 000000 000010\n" > "$tmp/data/seqmap.txt"
"$nova" track --config configs/kitti_nova_release.yaml --data "$tmp/data" --out "$tmp/rel" --scorer lm \
  > "$tmp/rel.txt" 2>&1 || fail "release preset: $(tail -3 "$tmp/rel.txt")"
grep -q "class_gate: false" "$tmp/rel.txt" && grep -q "motion: none" "$tmp/rel.txt" || fail "release settings not in effect"
echo "ok"
