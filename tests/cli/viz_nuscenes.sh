#!/usr/bin/env bash
# End-to-end test of `nova viz --protocol nuscenes` on a simulated nuScenes-layout set (2 scenes):
# track it, write the viewer of each scene, check the files, that each class's IDS/FRAG/FP/FN
# equal `nova eval --protocol nuscenes --json`'s — both the viewer's totals and its per-scene
# event counts summed over the scenes — and that bad input gives ONE error line, exit 2 and
# nothing written.
# usage: viz_nuscenes.sh <nova> <source-dir> <shared-data-dir>
set -u
NOVA=$1
SRC=$2
command -v python3 >/dev/null || exit 77
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
fail=0
die() { echo "FAIL: $*"; exit 1; }
cd "$SRC"
source "$SRC/tests/cli/lib/check_error.sh"

"$NOVA" simulate --preset configs/sim/nuscenes.yaml --format nuscenes --seed 7 --scenes 2 --out "$T/data" --quiet \
  || die "simulate"
"$NOVA" track --config configs/nuscenes.yaml --data "$T/data" --detector sim_ov --scorer kinematic --out "$T/trk" \
  >/dev/null 2>"$T/track.err" || die "track: $(tail -3 "$T/track.err")"
SUB=$T/trk/tracking_submission.json
SPLIT=(--version v1.0-trainval --eval-set all)
"$NOVA" eval --protocol nuscenes --gt "$T/data" "${SPLIT[@]}" --results "$SUB" --no-per-scene --json "$T/e.json" \
  >/dev/null 2>&1 || die "nova eval"

for s in scene-0000 scene-0001; do
  "$NOVA" viz --protocol nuscenes --gt "$T/data" "${SPLIT[@]}" --results "$SUB" --seq $s --out "$T/v_$s" \
    >"$T/$s.out" 2>"$T/$s.err" || die "viz $s exited $?: $(cat "$T/$s.err")"
  [ -s "$T/v_$s/index.html" ] || die "$s: no index.html"
  n_svg=$(ls "$T/v_$s/frames" | grep -c "^${s}_[0-9]\{6\}\.svg$")
  [ "$n_svg" -eq 40 ] || die "$s: expected 40 frame SVGs (one per sample), got $n_svg"
  grep -q '</svg>' "$T/v_$s/frames/${s}_000039.svg" || die "$s: SVG not closed"
  grep -q '"world":true' "$T/v_$s/index.html" || die "$s: scene not in the world frame"
  grep -q '"ego":\[' "$T/v_$s/index.html" || die "$s: no ego poses"
  if grep -Eq '(src|href)="?https?:' "$T/v_$s/index.html"; then die "$s: index.html loads from the network"; fi
  grep -q "nova viz: nuscenes sequence $s frames 0:39" "$T/$s.out" || die "$s: summary line: $(head -1 "$T/$s.out")"
done
cat "$T/scene-0000.out"

python3 - "$T/e.json" "$T/scene-0000.out" "$T/scene-0001.out" <<'PY' || fail=1
import json, re, sys
rep = json.load(open(sys.argv[1]))
outs = [open(p).read() for p in sys.argv[2:]]
def count(v): return "-" if v is None else str(int(v))
for row in rep["classes"]:
    m = {x["name"]: x["value"] for x in row["metrics"]}
    cls = row["name"]
    want = [count(m[k]) for k in ("IDS", "FRAG", "FP", "FN")]
    shown_sum = [0, 0, 0, 0]
    for out in outs:
        line = re.search(r"^\s+%s .*shown: IDS (\d+) FRAG (\d+) FP (\d+) FN (\d+)\s+all evaluated sequences: "
                         r"IDS (\S+) FRAG (\S+) FP (\S+) FN (\S+)$" % cls, out, re.M)
        if not line:
            print("FAIL %s: no summary line" % cls); sys.exit(1)
        if list(line.groups()[4:]) != want:
            print("FAIL %s totals: viz %s, eval %s" % (cls, line.groups()[4:], want)); sys.exit(1)
        shown_sum = [a + int(b) for a, b in zip(shown_sum, line.groups()[:4])]
    # Every counted event is in exactly one scene's viewer (where the values are defined).
    if "-" not in want and [str(x) for x in shown_sum] != want:
        print("FAIL %s: events over both scenes %s, eval %s" % (cls, shown_sum, want)); sys.exit(1)
    print("ok   %s: IDS/FRAG/FP/FN %s as nova eval (totals and events over both scenes)" % (cls, want))
PY

# A sample range: only its SVGs.
"$NOVA" viz --protocol nuscenes --gt "$T/data" "${SPLIT[@]}" --results "$SUB" --frames 5:9 --out "$T/v2" \
  >/dev/null 2>"$T/v2.err" || die "viz --frames: $(cat "$T/v2.err")"
[ "$(ls "$T/v2/frames" | wc -l)" -eq 5 ] || die "--frames 5:9 should write 5 SVGs"
[ -e "$T/v2/frames/scene-0000_000005.svg" ] && [ -e "$T/v2/frames/scene-0000_000009.svg" ] || die "SVG names"

printf '{"meta": {}, "results": {' > "$T/bad.json"
viz() { local name=$1; shift; "$NOVA" viz --protocol nuscenes --out "$T/out_$name" "$@"; }
check unknown_scene "no scene 'scene-9' in the split (scenes: scene-0000, scene-0001)" \
  viz unknown_scene --gt "$T/data" "${SPLIT[@]}" --results "$SUB" --seq scene-9
check frames_range "sequence scene-0000 has frames 0:39" viz frames_range --gt "$T/data" "${SPLIT[@]}" --results "$SUB" --frames 30:45
check missing_results "$T/nope.json: cannot open file" viz missing_results --gt "$T/data" "${SPLIT[@]}" --results "$T/nope.json"
check missing_root "$T/nope/v1.0-trainval: nuScenes version folder not found" \
  viz missing_root --gt "$T/nope" "${SPLIT[@]}" --results "$SUB"
check wrong_version "v1.0-mini: nuScenes version folder not found" viz wrong_version --gt "$T/data" --results "$SUB"
check other_split "sample is not in split 'two'" \
  viz other_split --gt "$T/data" --version v1.0-trainval --eval-set two --scenes scene-0000 --results "$SUB"
check malformed "bad.json: malformed JSON" viz malformed --gt "$T/data" "${SPLIT[@]}" --results "$T/bad.json"
check iou "--iou: the nuscenes protocol matches by BEV centre distance" \
  viz iou --gt "$T/data" "${SPLIT[@]}" --results "$SUB" --iou 0.3
check config "--config: the nuscenes protocol evaluates its 7 tracking classes" \
  viz config --gt "$T/data" "${SPLIT[@]}" --results "$SUB" --config configs/nuscenes.yaml
"$NOVA" viz --help | grep -q -- '--eval-set' || { echo "FAIL --help lacks --eval-set"; fail=1; }
[ $fail -eq 0 ] && echo PASS
exit $fail
