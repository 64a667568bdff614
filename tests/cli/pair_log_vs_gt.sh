#!/usr/bin/env bash
# scripts/pair_log_vs_gt.py on a real pair log: `nova track --pair-log` on the first 100 frames
# of 0011 (cars), labelled with its ground truth; the car ROC-AUCs of the LM and of the prior must
# be numbers above chance (the bundled model's was 0.747 on the train sequences), the counts must add up, and a file that
# is not a pair log is a one-line error. Skipped without libtorch, python3 or the shared KITTI data.
# usage: pair_log_vs_gt.sh <nova-binary> <source-dir> <shared-data-dir>
set -u
nova="$1"; src="$2"; shared="$3"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
"$nova" version | grep -q "language-model scorer: built" || { echo "built without libtorch"; exit 77; }
command -v python3 > /dev/null || { echo "no python3"; exit 77; }
source "$src/tests/cli/lib/kitti_subset.sh"
kitti_subset "$shared" "$tmp/data"
printf "0011 empty 000000 000100\n" > "$tmp/data/seqmap.txt"
cd "$src"
"$nova" track --config configs/kitti.yaml --data "$tmp/data" --out "$tmp/out" --scorer lm --pair-log "$tmp/pairs.csv" \
  --quiet > "$tmp/track.txt" 2>&1 || fail "track: $(tail -3 "$tmp/track.txt")"
python3 scripts/pair_log_vs_gt.py "$kitti" "$tmp/pairs.csv" > "$tmp/report.txt" 2>&1 || fail "script: $(cat "$tmp/report.txt")"
rows=$(($(wc -l < "$tmp/pairs.csv") - 1))
read -r labelled unlabelled < <(awk 'NR == 1 { print $1, $4 }' "$tmp/report.txt")
[ $((labelled + unlabelled)) -eq "$rows" ] || fail "$labelled + $unlabelled labelled/unlabelled pairs for $rows rows"
car=$(awk '$1 == "car" { print }' "$tmp/report.txt")
[ -n "$car" ] || fail "no car row: $(cat "$tmp/report.txt")"
auc=$(echo "$car" | awk '{ for (i = 1; i < NF; ++i) if ($i == "AUC") print $(i + 1) }')
awk -v a="$auc" 'BEGIN { exit !(a > 0.5 && a <= 1) }' || fail "car AUC '$auc': $car"
true_n=$(echo "$car" | awk '{ print $5 }'); false_n=$(echo "$car" | awk '{ print $7 }'); pairs=$(echo "$car" | awk '{ print $3 }')
[ $((true_n + false_n)) -eq "$pairs" ] || fail "car true + false != pairs: $car"
# The kinematic prior's own p on the pairs it accepted ranks them too (its AUC is ~0.95 on cars),
# and the false pairs are clutter or other objects, nothing else.
prior_auc=$(echo "$car" | awk '{ for (i = 1; i < NF; ++i) if ($i == "prior-AUC") print $(i + 1) }')
awk -v a="$prior_auc" 'BEGIN { exit !(a > 0.5 && a <= 1) }' || fail "car prior-AUC '$prior_auc': $car"
clutter=$(echo "$car" | awk '{ for (i = 1; i < NF; ++i) if ($i == "clutter") print $(i + 1) }')
other=$(echo "$car" | awk '{ for (i = 1; i < NF; ++i) if ($i == "other") print $(i + 1) }')
[ $((clutter + other)) -eq "$false_n" ] || fail "car clutter + other != false: $car"
printf "a,b\n1,2\n" > "$tmp/not_a_log.csv"
python3 scripts/pair_log_vs_gt.py "$kitti" "$tmp/not_a_log.csv" 2> "$tmp/err.txt" > /dev/null && fail "accepted a file that is not a pair log"
[ $(wc -l < "$tmp/err.txt") -eq 1 ] && grep -q "not_a_log.csv:1: not a nova pair log" "$tmp/err.txt" || fail "error: $(cat "$tmp/err.txt")"
echo "ok"
