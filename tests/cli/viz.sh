#!/usr/bin/env bash
# End-to-end test of `nova viz` on shared KITTI data: track sequence 0000, write the viewer, check
# its files, that its per-class counts are `nova eval`'s on the same input, and that bad input
# gives ONE error line, exit 2 and nothing written.
# usage: viz.sh <nova> <source-dir> <shared-data-dir>
set -u
NOVA=$1
SRC=$2
SHARED=$3
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fail=0
die() { echo "FAIL: $*"; exit 1; }
cd "$SRC"
source "$SRC/tests/cli/lib/kitti_subset.sh"
source "$SRC/tests/cli/lib/check_error.sh"
kitti_subset "$SHARED" "$T/gt0"
head -1 "$kitti/seqmap.txt" > "$T/gt0/seqmap.txt"   # 0000 alone, for nova eval's comparison

"$NOVA" track --config configs/kitti.yaml --data "$kitti" --out "$T/res" --sequences 0000 --scorer kinematic \
  >/dev/null 2>"$T/track.err" || die "track: $(tail -3 "$T/track.err")"

# The whole sequence.
"$NOVA" viz --gt "$kitti" --results "$T/res" --out "$T/v" --seq 0000 >"$T/viz.out" 2>"$T/viz.err" \
  || die "viz exited $?: $(cat "$T/viz.err")"
cat "$T/viz.out"
[ -s "$T/v/index.html" ] || die "no index.html"
n_svg=$(ls "$T/v/frames" | grep -c '^0000_[0-9]\{6\}\.svg$')
[ "$n_svg" -eq 155 ] || die "expected 155 frame SVGs (seqmap frames 0..154), got $n_svg"
grep -q '</svg>' "$T/v/frames/0000_000100.svg" || die "SVG not closed"
grep -q 'id="nova-data"' "$T/v/index.html" || die "no embedded data"
if grep -Eq '(src|href)="?https?:' "$T/v/index.html"; then die "index.html loads from the network"; fi
grep -q 'no result file for 0002' "$T/viz.err" || die "note on the untracked sequences missing: $(cat "$T/viz.err")"
grep -q 'nova viz: kitti sequence 0000 frames 0:154' "$T/viz.out" || die "summary line"

# The counts are nova eval's (the same sequences, the same best-MOTA pass).
"$NOVA" eval --protocol kitti --gt "$T/gt0" --results "$T/res" --no-per-sequence --json "$T/e.json" >/dev/null 2>&1 \
  || die "nova eval failed"
python3 - "$T/e.json" "$T/viz.out" <<'EOF' || fail=1
import json, re, sys
rep = json.load(open(sys.argv[1]))
viz = open(sys.argv[2]).read()
for row in rep["classes"]:
    m = {x["name"]: x["value"] for x in row["metrics"]}
    cls = row["name"].lower()
    line = re.search(r"^\s+%s .*all evaluated sequences: IDS (\d+) FRAG (\d+) FP (\d+) FN (\d+)" % cls, viz, re.M)
    shown = re.search(r"^\s+%s .*shown: IDS (\d+) FRAG (\d+) FP (\d+) FN (\d+)" % cls, viz, re.M)
    want = [int(m["IDS"]), int(m["FRAG"]), int(m["FP"]), int(m["FN"])]
    for got, what in ((line, "all"), (shown, "shown")):
        if not got or [int(g) for g in got.groups()] != want:
            print("FAIL %s %s: viz %s, eval %s" % (cls, what, got.groups() if got else None, want)); sys.exit(1)
    print("ok   %s: IDS/FRAG/FP/FN %s as nova eval" % (cls, want))
EOF

# A frame range: only its SVGs; the viewer holds only its frames.
"$NOVA" viz --gt "$kitti" --results "$T/res" --out "$T/v2" --frames 10:20 >/dev/null 2>"$T/viz2.err" \
  || die "viz --frames: $(cat "$T/viz2.err")"
[ "$(ls "$T/v2/frames" | wc -l)" -eq 11 ] || die "--frames 10:20 should write 11 SVGs"
[ -e "$T/v2/frames/0000_000010.svg" ] && [ -e "$T/v2/frames/0000_000020.svg" ] || die "SVG names"

# A non-empty --out is refused (and left as it was) unless --overwrite.
before=$(ls -R "$T/v2" | md5sum)
check_keeps() {
  local err rc
  err=$("$NOVA" viz --gt "$kitti" --results "$T/res" --out "$T/v2" 2>&1 >/dev/null); rc=$?
  [ $rc -eq 2 ] || die "non-empty --out: exit $rc"
  echo "$err" | grep -q 'already holds files' || die "non-empty --out: '$err'"
  [ "$(ls -R "$T/v2" | md5sum)" = "$before" ] || die "non-empty --out was changed"
  echo "ok   non-empty --out refused: $err"
}
check_keeps
"$NOVA" viz --gt "$kitti" --results "$T/res" --out "$T/v2" --frames 5:6 --overwrite >/dev/null 2>&1 || die "--overwrite"
[ "$(ls "$T/v2/frames" | wc -l)" -eq 2 ] || die "--overwrite should replace the old frames"

viz() { local name=$1; shift; "$NOVA" viz --out "$T/out_$name" "$@"; }
check missing_gt "$T/nope: ground-truth folder not found" viz missing_gt --gt "$T/nope" --results "$T/res"
check missing_results "$T/nope: results folder not found" viz missing_results --gt "$kitti" --results "$T/nope"
check frames_syntax "--frames: expected FIRST:LAST" viz frames_syntax --gt "$kitti" --results "$T/res" --frames 10-20
check frames_order "--frames: first frame 20 after last frame 10" viz frames_order --gt "$kitti" --results "$T/res" --frames 20:10
check frames_range "sequence 0000 has frames 0:154" viz frames_range --gt "$kitti" --results "$T/res" --frames 100:999
check unknown_seq "seqmap.txt: no sequence '9999' (sequences: 0000" viz unknown_seq --gt "$kitti" --results "$T/res" --seq 9999
check untracked_seq "no result file for sequence 0002" viz untracked_seq --gt "$kitti" --results "$T/res" --seq 0002
check protocol "'lidar' is not supported by nova viz" viz protocol --gt "$kitti" --results "$T/res" --protocol lidar
check tail "--tail: must be between 0 and 1000" viz tail --gt "$kitti" --results "$T/res" --tail -1
"$NOVA" viz --help | grep -q -- '--frames' || { echo "FAIL --help"; fail=1; }

# V2X-Seq-SPD (simulated, LiDAR boxes): the same counts as nova eval --protocol v2x.
"$NOVA" simulate --preset configs/sim/v2x.yaml --format v2x --out "$T/v2x" --scenes 1 --quiet || die "simulate v2x"
"$NOVA" track --config configs/v2x.yaml --dataset v2x --data "$T/v2x" --detector sim_ov --scorer kinematic --out "$T/v2xres" \
  >/dev/null 2>&1 || die "track v2x"
"$NOVA" viz --protocol v2x --gt "$T/v2x" --results "$T/v2xres" --out "$T/v2xv" >"$T/v2x.out" 2>&1 || die "viz v2x: $(cat "$T/v2x.out")"
[ -s "$T/v2xv/index.html" ] && [ -s "$T/v2xv/frames/0000_000000.svg" ] || die "v2x viewer files"
"$NOVA" eval --protocol v2x --gt "$T/v2x" --results "$T/v2xres" --no-per-sequence >"$T/v2xeval.txt" 2>/dev/null || die "eval v2x"
while read -r cls ids frag fp fn; do
  awk -v c="$cls" -v want="$ids $frag $fp $fn" 'NR == 1 { for (i = 1; i <= NF; ++i) col[$i] = i }
    $1 == c { got = $col["IDS"] " " $col["FRAG"] " " $col["FP"] " " $col["FN"]; found = 1
              if (got != want) { print "FAIL v2x " c ": viz " want ", eval " got; exit 1 } }
    END { if (!found) { print "FAIL v2x " c ": not in eval table"; exit 1 } }' "$T/v2xeval.txt" || fail=1
done < <(sed -n 's/^  \([a-z]*\) .*all evaluated sequences: IDS \([0-9]*\) FRAG \([0-9]*\) FP \([0-9]*\) FN \([0-9]*\)$/\1 \2 \3 \4 \5/p' "$T/v2x.out")
echo "ok   v2x: viz counts as nova eval's"
check v2x_unknown_seq "no sequence '77'" viz v2x_unknown_seq --protocol v2x --gt "$T/v2x" --results "$T/v2xres" --seq 77
[ $fail -eq 0 ] && echo PASS
exit $fail
