#!/usr/bin/env bash
# Reproduces models/nova-tiny-nuscenes-sim, the open-vocabulary model of configs/nuscenes.yaml: an
# ensemble of trainings of one recipe (src/nova/assoc/lm/model_ensemble.hpp). It simulates the
# training scenes (configs/sim/nuscenes.yaml, seed 101, 20 scenes — the seeds of choices and
# evaluation are others), trains configs/nuscenes_bundled_training.yaml (mined + on-policy pairs,
# 20 epochs) with seeds 0, 1 and 2, and keeps as members the trainings whose last-epoch training
# loss is within 25 % of the lowest: the recipe sometimes settles in a poor solution (seed 1: loss
# 0.57 against 0.34–0.37, Novel AMOTA below the kinematic tracker's), which its training loss
# shows without looking at any evaluation scene. ~20 min on this 2-core machine.
#   bash scripts/train_bundled_nuscenes_model.sh [NOVA_BINARY] [OUT_DIR]
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
NOVA="${1:-$ROOT/build/apps/nova/nova}"
OUT="${2:-$ROOT/models/nova-tiny-nuscenes-sim}"
SEEDS=(0 1 2)
[ -x "$NOVA" ] || { echo "no nova binary at $NOVA (build first, or pass it)" >&2; exit 2; }
WORK="$(mktemp -d "${TMPDIR:-/tmp}/nova-tiny-nuscenes.XXXXXX")"
trap 'rm -rf "$WORK"' EXIT
"$NOVA" simulate --preset "$ROOT/configs/sim/nuscenes.yaml" --format nuscenes --out "$WORK/data" --seed 101 --scenes 20 --quiet
declare -A loss
for s in "${SEEDS[@]}"; do
  echo "training member seed $s" >&2
  "$NOVA" train --config "$ROOT/configs/nuscenes_bundled_training.yaml" --data "$WORK/data" --out "$WORK/seed$s" \
    --seed "$s" --threads 2 --no-progress --val-sequences none 2>&1 | tee "$WORK/seed$s.log" | grep --line-buffered -E "^epoch" >&2
  # "epoch 20/20: train loss 0.3745 (ce ...)": the last epoch's loss.
  loss[$s]=$(grep -E "^epoch [0-9]+/[0-9]+: train loss" "$WORK/seed$s.log" | tail -1 | awk '{print $5}')
  [ -n "${loss[$s]}" ] || { echo "seed $s: no training loss in its log" >&2; exit 1; }
done
best=$(for s in "${SEEDS[@]}"; do echo "${loss[$s]}"; done | sort -g | head -1)
members=()
for s in "${SEEDS[@]}"; do
  if awk -v l="${loss[$s]}" -v b="$best" 'BEGIN { exit !(l <= 1.25 * b) }'; then
    members+=("seed$s"); echo "seed $s: last-epoch loss ${loss[$s]}, kept" >&2
  else
    echo "seed $s: last-epoch loss ${loss[$s]} > 1.25 x $best, dropped" >&2
  fi
done
# Assemble the whole model folder aside, then put it in place: no half-written model on failure.
STAGE="$WORK/model"
mkdir -p "$STAGE"
list=""
for m in "${members[@]}"; do
  mkdir -p "$STAGE/$m"
  for f in config.json model.safetensors tokenizer.json geo_components.safetensors training.json; do
    cp "$WORK/$m/$f" "$STAGE/$m/$f"
  done
  list+="${list:+, }\"$m\""
done
printf '{"members": [%s]}\n' "$list" > "$STAGE/ensemble.json"
mkdir -p "$OUT"
[ -f "$OUT/README.md" ] && cp "$OUT/README.md" "$STAGE/README.md"
rm -rf "$OUT.new" && cp -r "$STAGE" "$OUT.new" && rm -rf "$OUT" && mv "$OUT.new" "$OUT"
echo "bundled model written to $OUT (members: ${members[*]})"
