#!/usr/bin/env bash
# `nova config`: docs/config_reference.md is exactly what `nova config keys` prints (the page is
# generated from the key table the parser uses, so it cannot drift); `nova config show` prints a
# preset with its `extends:` chain merged; an extending preset tracks byte-identically to the same
# settings written out in full; bad values (tracker, kinematic, eval, sim) get the tables' one-line
# errors.
# usage: config_keys.sh <nova> <source-dir> [<shared-data-dir>]
set -u
NOVA=$1
SRC=$2
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fail=0
die() { echo "FAIL: $*"; exit 1; }
cd "$SRC"
source "$SRC/tests/cli/lib/check_error.sh"

"$NOVA" config keys > "$T/ref.md" || die "config keys"
cp docs/config_reference.md "$T/expect.md"
# A build without libtorch has no LM module, so its page ends before the `lm:` section.
if "$NOVA" version | grep -q "not built"; then
  awk '/^## `lm:`/{exit} {print}' docs/config_reference.md | sed '${/^$/d}' > "$T/expect.md"
fi
diff -u "$T/expect.md" "$T/ref.md" > "$T/ref.diff" ||
  die "docs/config_reference.md is stale: regenerate it with 'nova config keys > docs/config_reference.md' ($(head -c 600 "$T/ref.diff"))"
grep -q '^| `hit_bonus` | number >= 0 | `0` |' "$T/ref.md" || die "the reference lacks hit_bonus's row"
# Every section parsed by a key table has its rows (train: only where the LM module is built).
for row in '| `distance_scale` | number > 0 | `50` |' '| `noise.q` | 10 numbers > 0 |' \
           '| `iou_threshold` | number | `0.25` |' '| `lane_width` | number in [2, 6] | `3.5` |' \
           '| `classes[].size` | 3 numbers >= 0.05 |' '| `fp_range` | [min, max], 0 <= min < max | `[5, 60]` |'; do
  grep -qF -- "$row" "$T/ref.md" || die "the reference lacks the row '$row'"
done
if ! "$NOVA" version | grep -q "not built"; then
  grep -qF -- '| `lora.dropout` | number in [0, 1) | `0` |' "$T/ref.md" || die "the reference lacks train.lora.dropout's row"
fi

# show: the release preset extends kitti.yaml and removes its kinematic prior.
"$NOVA" config show --config configs/kitti_nova_release.yaml > "$T/show.txt" || die "config show"
grep -q "kinematic_prior" "$T/show.txt" && die "show: kinematic_prior should be removed by the release preset"
grep -q "^  model: models/nova-tiny-kitti" "$T/show.txt" || die "show: lm.model not inherited"
grep -q "^  output_score: frame" "$T/show.txt" || die "show: tracker.output_score not overridden"

# An extending preset = the same settings in full: same track output, byte for byte.
"$NOVA" simulate --preset configs/sim/kitti_demo.yaml --format kitti --scenes 2 --seed 11 --out "$T/data" --quiet || die "simulate"
mkdir -p "$T/cfg"
cp configs/kitti.yaml "$T/cfg/kitti.yaml"
sed 's/^  max_age: 3 .*/  max_age: 1/' configs/kitti.yaml > "$T/cfg/full.yaml"
grep -q "^  max_age: 1$" "$T/cfg/full.yaml" || die "could not write the full preset"
printf 'extends: kitti.yaml\ntracker:\n  max_age: 1\n' > "$T/cfg/child.yaml"
for p in full child; do
  "$NOVA" track --config "$T/cfg/$p.yaml" --data "$T/data" --detector sim_ov --scorer kinematic --out "$T/res_$p" --quiet \
    || die "track $p"
done
diff -r "$T/res_full" "$T/res_child" > /dev/null || die "an extending preset tracks differently from the same settings in full"

# The table's errors: one line naming the file and key.
printf 'extends: kitti.yaml\ntracker: {hit_cap: 99999999999}\n' > "$T/cfg/big.yaml"
check big_int "big.yaml: tracker.hit_cap: must be <= 2147483647" "$NOVA" track --config "$T/cfg/big.yaml" --data "$T/data" \
  --detector sim_ov --scorer kinematic --out "$T/out_big_int" --quiet
printf 'extends: kitti.yaml\ntracker: {classes: {car: {assignment: auction}}}\n' > "$T/cfg/word.yaml"
check enum_word "word.yaml: tracker.classes.car.assignment: expected hungarian or greedy, got 'auction'" "$NOVA" track \
  --config "$T/cfg/word.yaml" --data "$T/data" --detector sim_ov --scorer kinematic --out "$T/out_enum_word" --quiet
printf 'extends: kitti.yaml\nkinematic: {distance_scale: 0}\n' > "$T/cfg/scale.yaml"
check kinematic_range "scale.yaml: kinematic.distance_scale: must be > 0" "$NOVA" track --config "$T/cfg/scale.yaml" \
  --data "$T/data" --detector sim_ov --scorer kinematic --out "$T/out_kinematic_range" --quiet
printf 'extends: kitti.yaml\nkinematic: {noise: {q: [1, 1]}}\n' > "$T/cfg/noise.yaml"
check kinematic_list "noise.yaml: kinematic.noise.q: expected 10 values, got 2" "$NOVA" track --config "$T/cfg/noise.yaml" \
  --data "$T/data" --detector sim_ov --scorer kinematic --out "$T/out_kinematic_list" --quiet
printf 'extends: kitti.yaml\neval: {iou: 0.5}\n' > "$T/cfg/eval.yaml"
check eval_unknown "eval.yaml: eval.iou: unknown key" "$NOVA" eval --protocol kitti --config "$T/cfg/eval.yaml" \
  --gt "$T/data" --results "$T/res_full"
sed 's/^  frames: 100 *$/  frames: 0/' configs/sim/kitti_demo.yaml > "$T/cfg/sim.yaml"
grep -q "^  frames: 0$" "$T/cfg/sim.yaml" || die "could not write the bad simulator preset"
check sim_range "sim.yaml: sim.frames: must be in [1, 100000]" "$NOVA" simulate --preset "$T/cfg/sim.yaml" --format kitti \
  --out "$T/out_sim_range" --quiet
printf 'extends: nope.yaml\n' > "$T/cfg/orphan.yaml"
check orphan "orphan.yaml: extends: " "$NOVA" config show --config "$T/cfg/orphan.yaml"
exit $fail
