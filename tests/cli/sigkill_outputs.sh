#!/usr/bin/env bash
# SIGKILL at any moment leaves outputs whole: `nova track` killed at spread-out moments leaves its
# --out folder either exactly the previous run's or exactly the new run's (never a mix, never a
# half-written file), and the next run removes the dead runs' temporary folders; `nova eval`
# killed leaves its --json absent or complete; `nova train` killed mid-run leaves no half-written
# model, and --resume finishes it into a loadable model.
# Usage: sigkill_outputs.sh NOVA_BINARY SRC_DIR SHARED_DATA_DIR
set -uo pipefail
NOVA="$1"; SRC="$2"; DATA="$3/kitti-tracking-train"
[ -d "$DATA" ] || { echo "skip: no shared KITTI data"; exit 77; }
T="$(mktemp -d "${TMPDIR:-/tmp}/nova-sigkill.XXXXXX")"
trap 'rm -rf "$T"' EXIT
fail=0
cd "$SRC"

# Two complete reference outputs: the kinematic scorer, and the oracle (different rows).
"$NOVA" track --config configs/kitti.yaml --data "$DATA" --scorer kinematic --out "$T/ref_kin" --quiet || exit 1
"$NOVA" track --config configs/kitti.yaml --data "$DATA" --scorer oracle --out "$T/ref_orc" --quiet || exit 1
if diff -rq "$T/ref_kin" "$T/ref_orc" > /dev/null; then echo "FAIL: the two references are identical"; exit 1; fi

source "$SRC/tests/cli/lib/kill_after.sh"  # kill_after, duration

# spread SECONDS: kill moments spread over a run of that length, most near its end (the writing).
spread() { /usr/bin/python3 -c "import sys; d=float(sys.argv[1]); print(' '.join('%.3f' % (d*f) for f in (0.2,0.5,0.7,0.8,0.85,0.9,0.93,0.95,0.97,0.99,1.01,1.05)))" "$1"; }

# track: OUT starts as the kinematic output; runs of the oracle are killed at spread-out moments.
cp -r "$T/ref_kin" "$T/out"
d=$(duration "$NOVA" track --config configs/kitti.yaml --data "$DATA" --scorer oracle --out "$T/timing" --quiet)
echo "     an oracle run takes $d s"
for s in $(spread "$d"); do
  kill_after "$s" "$NOVA" track --config configs/kitti.yaml --data "$DATA" --scorer oracle --out "$T/out" --quiet
  if diff -rq "$T/out" "$T/ref_kin" > /dev/null; then state=old
  elif diff -rq "$T/out" "$T/ref_orc" > /dev/null; then state=new
  else echo "FAIL track killed after $s s: OUT is neither the old nor the new output"; diff -rq "$T/out" "$T/ref_kin" | head -3; fail=1; state=mixed; fi
  echo "ok   track killed after $s s: OUT is the $state output"
  [ "$state" = new ] && cp -r "$T/ref_kin/." "$T/out/"  # back to the old one for the next round
done
# A finished run cleans up the temporary folders the killed ones left.
"$NOVA" track --config configs/kitti.yaml --data "$DATA" --scorer oracle --out "$T/out" --quiet || fail=1
left=$(find "$T" -maxdepth 1 -name 'out.tmp-*' | wc -l)
if [ "$left" -ne 0 ]; then echo "FAIL: $left temporary folders left after a finished run"; fail=1; else echo "ok   no temporary folder left"; fi
diff -rq "$T/out" "$T/ref_orc" > /dev/null || { echo "FAIL: the finished run's output differs"; fail=1; }

# eval: the JSON report is absent or whole.
d=$(duration "$NOVA" eval --protocol kitti --gt "$DATA" --results "$T/ref_kin" --json "$T/timing.json")
for s in $(spread "$d"); do
  rm -f "$T/eval.json"
  kill_after "$s" "$NOVA" eval --protocol kitti --gt "$DATA" --results "$T/ref_kin" --json "$T/eval.json"
  if [ -e "$T/eval.json" ]; then
    if /usr/bin/python3 -c "import json,sys; json.load(open(sys.argv[1]))" "$T/eval.json" 2> /dev/null; then
      echo "ok   eval killed after $s s: report complete"
    else echo "FAIL eval killed after $s s: half-written report"; fail=1; fi
  else echo "ok   eval killed after $s s: no report"; fi
done

# train (only with the LM module): a short recipe, killed mid-run, then resumed.
if "$NOVA" version | grep -q 'not built'; then
  echo "skip train: no LM module"
else
  sed -e 's/max_samples_per_epoch: 7200/max_samples_per_epoch: 1600/' configs/kitti.yaml > "$T/short.yaml"
  args=(train --config "$T/short.yaml" --data "$DATA" --out "$T/model" --sequences 0000,0005 --val-sequences none
        --threads 2 --no-progress --checkpoint-every 5 --epochs 2)
  # Killed once its first checkpoint is on disk (at most 120 s in), between two later ones.
  "$NOVA" "${args[@]}" > /dev/null 2>&1 &
  pid=$!
  for _ in $(seq 1200); do
    [ -n "$(ls -A "$T/model/checkpoint" 2> /dev/null)" ] && break
    kill -0 "$pid" 2> /dev/null || break
    sleep 0.1
  done
  sleep 0.7
  kill -9 "$pid" 2> /dev/null
  wait "$pid" 2> /dev/null
  ls "$T/model" > "$T/killed_ls.txt" 2>&1
  if [ -e "$T/model/model.safetensors" ] && ! "$NOVA" model info --model "$T/model" > /dev/null 2>&1; then
    echo "FAIL train killed: a model file that does not load"; fail=1
  fi
  if "$NOVA" "${args[@]}" --resume > "$T/resume.log" 2>&1; then
    if "$NOVA" model info --model "$T/model" > /dev/null 2>&1 && [ -f "$T/model/training.json" ]; then
      echo "ok   train killed after its first checkpoint ($(tr '\n' ' ' < "$T/killed_ls.txt")), resumed to a loadable model: $(grep -E 'resum|done' "$T/resume.log" | head -2 | tr '\n' ' ')"
    else echo "FAIL train: resumed model does not load"; fail=1; fi
  else echo "FAIL train --resume: $(tail -1 "$T/resume.log")"; fail=1; fi
fi
exit $fail
