#!/usr/bin/env bash
# `nova config`: docs/config_reference.md is exactly what `nova config keys` prints (the page is
# generated from the key table the parser uses, so it cannot drift); `nova config show` prints a
# preset with its `extends:` chain merged; an extending preset tracks byte-identically to the same
# settings written out in full; bad tracker values get the table's one-line errors.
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
printf 'extends: nope.yaml\n' > "$T/cfg/orphan.yaml"
check orphan "orphan.yaml: extends: " "$NOVA" config show --config "$T/cfg/orphan.yaml"
exit $fail
