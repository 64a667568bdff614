#!/usr/bin/env bash
# Memory flat in the size of the data (issue 14): peak RSS (/usr/bin/time -v) of `nova track` and
# `nova eval` on N vs 4N simulated kitti_scale scenes, and of `nova track` on one simulated
# sequence of 10^4 vs 4·10^4 frames, grows by less than 10 % (holding the whole set, as before,
# track grew ~0.27 MB per scene and ~1.5 MB per 1000 frames, eval ~0.3 MB per scene), and the
# growth per scene of nuScenes track and eval.
# Usage: streaming_memory.sh NOVA_BINARY SRC_DIR SHARED_DATA_DIR
set -uo pipefail
NOVA="$1"; SRC="$2"
[ -x /usr/bin/time ] || { echo "skip: no /usr/bin/time"; exit 77; }
T="$(mktemp -d "${TMPDIR:-/tmp}/nova-streaming.XXXXXX")"
trap 'rm -rf "$T"' EXIT
fail=0
cd "$SRC"

# rss CMD...: the smaller peak RSS [KB] of two runs (one run's page-cache noise is not growth).
rss() {
  local best=""
  for _ in 1 2; do
    /usr/bin/time -v "$@" > /dev/null 2> "$T/time.txt" || { echo "FAIL: $* exited non-zero"; tail -3 "$T/time.txt"; exit 1; }
    local kb; kb=$(awk -F': ' '/Maximum resident set size/ {print $2}' "$T/time.txt")
    if [ -z "$best" ] || [ "$kb" -lt "$best" ]; then best=$kb; fi
  done
  echo "$best"
}
# flat NAME SMALL_KB LARGE_KB: LARGE within 10 % of SMALL.
flat() {
  local pct; pct=$(( ($3 - $2) * 100 / $2 ))
  if [ $(( $3 * 10 )) -gt $(( $2 * 11 )) ]; then echo "FAIL $1: peak RSS $2 KB -> $3 KB (+$pct %)"; fail=1
  else echo "ok   $1: peak RSS $2 KB -> $3 KB (+$pct %)"; fi
}

for n in 40 160; do
  "$NOVA" simulate --preset configs/sim/kitti_scale.yaml --format kitti --seed 402 --scenes $n --out "$T/sim$n" --quiet || exit 1
done
for n in 40 160; do
  track[$n]=$(rss "$NOVA" track --config configs/kitti.yaml --data "$T/sim$n" --detector sim_ov --scorer kinematic --out "$T/res$n" --quiet)
  [ "$(ls "$T/res$n" | wc -l)" -eq $n ] || { echo "FAIL: track wrote $(ls "$T/res$n" | wc -l) of $n sequences"; fail=1; }
  eval_kb[$n]=$(rss "$NOVA" eval --protocol kitti --config configs/kitti.yaml --gt "$T/sim$n" --results "$T/res$n")
done
flat "track, 40 -> 160 scenes" "${track[40]}" "${track[160]}"
flat "eval, 40 -> 160 scenes" "${eval_kb[40]}" "${eval_kb[160]}"

# One long sequence: the preset's scene count and length changed, nothing else.
for f in 10000 40000; do
  sed -e 's/^  scenes: .*/  scenes: 1/' -e "s/^  frames: .*/  frames: $f/" configs/sim/kitti_scale.yaml > "$T/long$f.yaml"
  grep -q "^  frames: $f" "$T/long$f.yaml" || { echo "FAIL: could not set the frame count in $T/long$f.yaml"; exit 1; }
  "$NOVA" simulate --preset "$T/long$f.yaml" --format kitti --seed 402 --out "$T/long$f" --quiet || exit 1
  long[$f]=$(rss "$NOVA" track --config configs/kitti.yaml --data "$T/long$f" --detector sim_ov --scorer kinematic --out "$T/longres$f" --quiet)
  rows=$(wc -l < "$T/longres$f/0000.txt")
  [ "$(tail -1 "$T/longres$f/0000.txt" | awk '{print $1}')" -gt $(( f * 9 / 10 )) ] || { echo "FAIL: the $f-frame sequence's results end early ($rows rows)"; fail=1; }
done
flat "track, one sequence of 10^4 -> 4x10^4 frames" "${long[10000]}" "${long[40000]}"

# nuScenes layout: track reads the scene and sample tables and indexes the detections by sample,
# one scene's boxes parsed at a time, and writes the submission scene by scene. What it keeps grows
# with the number of samples (tokens, byte spans: ~1 KB per sample), so the check is a slope:
# under 100 KB per added scene of 40 samples (holding every scene's trees, as before: ~5 MB).
for n in 20 80; do
  "$NOVA" simulate --preset configs/sim/nuscenes.yaml --format nuscenes --seed 402 --scenes $n --out "$T/nu$n" --quiet || exit 1
  nu[$n]=$(rss "$NOVA" track --config configs/nuscenes.yaml --data "$T/nu$n" --detector sim_ov --scorer kinematic --out "$T/nures$n" --quiet)
  nueval[$n]=$(rss "$NOVA" eval --protocol nuscenes --gt "$T/nu$n" --version v1.0-trainval --eval-set all \
    --results "$T/nures$n/tracking_submission.json")
  samples=$(/usr/bin/python3 -c "import json,sys; print(len(json.load(open(sys.argv[1]))['results']))" "$T/nures$n/tracking_submission.json")
  [ "$samples" -eq $(( n * 40 )) ] || { echo "FAIL: the submission of $n scenes holds $samples samples, not $(( n * 40 ))"; fail=1; }
done
per_scene=$(( (nu[80] - nu[20]) / 60 ))
if [ "$per_scene" -lt 100 ]; then echo "ok   nuScenes track, 20 -> 80 scenes: peak RSS ${nu[20]} KB -> ${nu[80]} KB ($per_scene KB per scene)"
else echo "FAIL nuScenes track, 20 -> 80 scenes: peak RSS ${nu[20]} KB -> ${nu[80]} KB ($per_scene KB per scene, limit 100)"; fail=1; fi
# nuScenes eval builds one scene at a time (annotations and submission kept as byte spans, the
# small tables as records) and evaluates each class as a stream; the same slope limit (holding
# every scene, as before: ~1.4 MB per scene).
per_scene=$(( (nueval[80] - nueval[20]) / 60 ))
if [ "$per_scene" -lt 100 ]; then echo "ok   nuScenes eval, 20 -> 80 scenes: peak RSS ${nueval[20]} KB -> ${nueval[80]} KB ($per_scene KB per scene)"
else echo "FAIL nuScenes eval, 20 -> 80 scenes: peak RSS ${nueval[20]} KB -> ${nueval[80]} KB ($per_scene KB per scene, limit 100)"; fail=1; fi
# V2X-Seq-SPD layout: track and eval read, track or evaluate, and write one sequence at a time;
# what they keep is data_info.json's records (one per frame). Slope limit as above (holding every
# sequence, as before: ~2 MB per 100-frame scene).
for n in 10 40; do
  "$NOVA" simulate --preset configs/sim/v2x.yaml --format v2x --seed 402 --scenes $n --out "$T/v2x$n" --quiet || exit 1
  v2xtrack[$n]=$(rss "$NOVA" track --config configs/v2x.yaml --data "$T/v2x$n" --detector sim_ov --scorer kinematic --out "$T/v2xres$n" --quiet)
  [ "$(ls "$T/v2xres$n" | wc -l)" -eq $n ] || { echo "FAIL: v2x track wrote $(ls "$T/v2xres$n" | wc -l) of $n sequences"; fail=1; }
  v2xeval[$n]=$(rss "$NOVA" eval --protocol v2x --config configs/v2x.yaml --gt "$T/v2x$n" --results "$T/v2xres$n")
done
for what in track eval; do
  declare -n kb="v2x$what"
  per_scene=$(( (kb[40] - kb[10]) / 30 ))
  if [ "$per_scene" -lt 100 ]; then echo "ok   V2X $what, 10 -> 40 scenes: peak RSS ${kb[10]} KB -> ${kb[40]} KB ($per_scene KB per scene)"
  else echo "FAIL V2X $what, 10 -> 40 scenes: peak RSS ${kb[10]} KB -> ${kb[40]} KB ($per_scene KB per scene, limit 100)"; fail=1; fi
done
exit $fail
