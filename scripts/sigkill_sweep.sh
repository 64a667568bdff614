#!/usr/bin/env bash
# SIGKILL sweep (a command to run and report, not a CI step; ~10 min): kills `nova track`,
# `nova eval --json` and `nova train` at N random moments each (default 20) and checks what the
# kill left behind.
#   track: --out is exactly the previous output or exactly the new one, never a mix.
#   eval:  the --json report is absent or a complete JSON document.
#   train: no model file that does not load; `--resume` then finishes the run, and its
#          model.safetensors equals an uninterrupted run's byte for byte (1 thread: deterministic).
# Usage: scripts/sigkill_sweep.sh [N] [SEED]   (from the repository root, after building)
set -uo pipefail
N="${1:-20}"; SEED="${2:-1}"
NOVA="${NOVA:-build/apps/nova/nova}"
DATA="${NOVA_DATA:-../shared/data/kitti-tracking-train}"
[ -x "$NOVA" ] || { echo "no nova binary at $NOVA (build first, or set NOVA=)"; exit 2; }
[ -d "$DATA" ] || { echo "no KITTI data at $DATA (set NOVA_DATA=)"; exit 2; }
T="$(mktemp -d "${TMPDIR:-/tmp}/nova-sweep.XXXXXX")"
trap 'rm -rf "$T"' EXIT
fail=0

# moments D: N random moments in [0.05·D, 1.1·D] (seeded), one per line.
moments() { /usr/bin/python3 -c "
import random, sys
r = random.Random(int(sys.argv[3])); d = float(sys.argv[1])
print('\n'.join('%.3f' % (d * r.uniform(0.05, 1.1)) for _ in range(int(sys.argv[2]))))" "$1" "$N" "$SEED"; }
source "$(dirname "$0")/../tests/cli/lib/kill_after.sh"  # kill_after, duration

# ---- track: OUT starts as the kinematic output; oracle runs into it are killed.
"$NOVA" track --config configs/kitti.yaml --data "$DATA" --scorer kinematic --out "$T/ref_kin" --quiet || exit 1
"$NOVA" track --config configs/kitti.yaml --data "$DATA" --scorer oracle --out "$T/ref_orc" --quiet || exit 1
cp -r "$T/ref_kin" "$T/out"
d=$(duration "$NOVA" track --config configs/kitti.yaml --data "$DATA" --scorer oracle --out "$T/timing" --quiet)
old=0; new=0
for s in $(moments "$d"); do
  kill_after "$s" "$NOVA" track --config configs/kitti.yaml --data "$DATA" --scorer oracle --out "$T/out" --quiet
  if diff -rq "$T/out" "$T/ref_kin" > /dev/null; then old=$((old + 1))
  elif diff -rq "$T/out" "$T/ref_orc" > /dev/null; then new=$((new + 1)); cp -r "$T/ref_kin/." "$T/out/"
  else echo "FAIL track killed after $s s: OUT is a mix"; fail=1; cp -r "$T/ref_kin/." "$T/out/"; fi
done
echo "track (a run takes $d s): $N kills -> $old old output, $new new output, $((N - old - new)) mixed"

# ---- eval --json
d=$(duration "$NOVA" eval --protocol kitti --gt "$DATA" --results "$T/ref_kin" --json "$T/timing.json")
absent=0; whole=0
for s in $(moments "$d"); do
  rm -f "$T/eval.json"
  kill_after "$s" "$NOVA" eval --protocol kitti --gt "$DATA" --results "$T/ref_kin" --json "$T/eval.json"
  if [ ! -e "$T/eval.json" ]; then absent=$((absent + 1))
  elif /usr/bin/python3 -c "import json,sys; json.load(open(sys.argv[1]))" "$T/eval.json" 2> /dev/null; then whole=$((whole + 1))
  else echo "FAIL eval killed after $s s: half-written report"; fail=1; fi
done
echo "eval --json (a run takes $d s): $N kills -> $absent no report, $whole complete, $((N - absent - whole)) half-written"

# ---- train: killed, then resumed; compared with an uninterrupted run.
if "$NOVA" version | grep -q 'not built'; then echo "skip train: no LM module"; exit $fail; fi
sed -e 's/max_samples_per_epoch: 7200/max_samples_per_epoch: 1600/' configs/kitti.yaml > "$T/short.yaml"
args=(train --config "$T/short.yaml" --data "$DATA" --sequences 0000,0005 --val-sequences none
      --threads 1 --no-progress --checkpoint-every 5 --epochs 2)
d=$(duration "$NOVA" "${args[@]}" --out "$T/ref_model")
[ -f "$T/ref_model/model.safetensors" ] || { echo "FAIL: the uninterrupted training run wrote no model"; exit 1; }
same=0; fresh=0
for s in $(moments "$d"); do
  rm -rf "$T/model"
  kill_after "$s" "$NOVA" "${args[@]}" --out "$T/model"
  if [ -e "$T/model/model.safetensors" ] && ! "$NOVA" model info --model "$T/model" > /dev/null 2>&1; then
    echo "FAIL train killed after $s s: a model file that does not load"; fail=1; continue
  fi
  if [ -d "$T/model/checkpoint" ] && [ -n "$(ls -A "$T/model/checkpoint" 2> /dev/null)" ]; then
    "$NOVA" "${args[@]}" --out "$T/model" --resume > "$T/resume.log" 2>&1 || { echo "FAIL train --resume after $s s: $(tail -1 "$T/resume.log")"; fail=1; continue; }
  else
    fresh=$((fresh + 1))  # killed before its first checkpoint: nothing to resume, start again
    rm -rf "$T/model"
    "$NOVA" "${args[@]}" --out "$T/model" > /dev/null 2>&1 || { echo "FAIL train rerun after $s s"; fail=1; continue; }
  fi
  if cmp -s "$T/model/model.safetensors" "$T/ref_model/model.safetensors"; then same=$((same + 1))
  else echo "FAIL train killed after $s s: the finished weights differ from the uninterrupted run's"; fail=1; fi
done
echo "train (a run takes $d s): $N kills -> $same finished with the uninterrupted run's weights byte for byte ($fresh of them killed before the first checkpoint and rerun)"
exit $fail
