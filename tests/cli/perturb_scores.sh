#!/usr/bin/env bash
# scripts/perturb_scores.py: only the score field changes, by at most the relative scale, the
# order of the scores is kept, the same seed gives the same files, and a malformed score is a
# one-line error naming the file and line with nothing written. Skipped without python3.
# usage: perturb_scores.sh <nova-binary> <source-dir> <shared-data-dir>
set -u
src="$2"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
command -v python3 > /dev/null || { echo "no python3"; exit 77; }
mkdir "$tmp/in"
row() { echo "$1 $2 Car 0 0 -1.5 10 10 50 50 1.5 1.6 4.0 1.0 1.5 20.0 0.1 $3"; }
{ row 0 1 0.700000; row 0 2 3.250000; row 1 1 0.700000; row 1 2 -1.125000; echo "2 3 Car 0 0 -1.5 10 10 50 50 1.5 1.6 4.0 1.0 1.5 20.0 0.1"; } > "$tmp/in/0000.txt"
row 0 7 12.5 > "$tmp/in/0001.txt"
py() { python3 "$src/scripts/perturb_scores.py" "$@"; }
py "$tmp/in" "$tmp/a" --seed 3 > "$tmp/log.txt" 2>&1 || fail "run: $(cat "$tmp/log.txt")"
grep -q "perturbed 6 rows in 2 files" "$tmp/log.txt" || fail "summary: $(cat "$tmp/log.txt")"
py "$tmp/in" "$tmp/b" --seed 3 > /dev/null 2>&1 && cmp -s "$tmp/a/0000.txt" "$tmp/b/0000.txt" || fail "same seed, other files"
py "$tmp/in" "$tmp/c" --seed 4 > /dev/null 2>&1 && ! cmp -s "$tmp/a/0000.txt" "$tmp/c/0000.txt" || fail "another seed, same files"
for f in 0000 0001; do
  paste -d'|' "$tmp/in/$f.txt" "$tmp/a/$f.txt" | awk -F'|' '{
    n = split($1, x, " "); m = split($2, y, " ")
    if (n != m) { print "field count " n " vs " m; exit 1 }
    for (i = 1; i <= n; ++i) if (i != 18 && x[i] != y[i]) { print "field " i " changed"; exit 1 }
    if (n == 18) { r = (y[18] - x[18]) / x[18]; if (r < 0) r = -r; if (r > 1e-12) { print "relative change " r; exit 1 }
                   if (y[18] == x[18]) { print "score unchanged: " x[18]; exit 1 } }
  }' || fail "$f: rows differ beyond the score"
done
# The order of the scores is kept (here -1.125 < 0.7 < 3.25).
sort -g -k18 "$tmp/in/0000.txt" | awk 'NF == 18 { print $2 }' > "$tmp/o1"
sort -g -k18 "$tmp/a/0000.txt" | awk 'NF == 18 { print $2 }' > "$tmp/o2"
cmp -s "$tmp/o1" "$tmp/o2" || fail "score order changed"
# A malformed score: one line naming file:line, exit != 0, no output folder.
{ row 0 1 0.5; row 1 1 abc; } > "$tmp/in/0002.txt"
py "$tmp/in" "$tmp/d" 2> "$tmp/err.txt" > /dev/null && fail "accepted a malformed score"
[ "$(wc -l < "$tmp/err.txt")" -eq 1 ] && grep -q "0002.txt:2: score 'abc'" "$tmp/err.txt" || fail "error: $(cat "$tmp/err.txt")"
[ ! -e "$tmp/d" ] || fail "wrote output despite the error"
echo "ok"
