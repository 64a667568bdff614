#!/usr/bin/env bash
# Reproduces models/nova-tiny-nuscenes-sim, the open-vocabulary model of configs/nuscenes.yaml:
# simulates its training scenes (configs/sim/nuscenes.yaml, seed 101, 20 scenes — seeds 201/202
# were used to choose the veto, evaluation uses others), then trains with the preset's train:
# section (mined + on-policy pairs, 8 epochs).
#   bash scripts/train_bundled_nuscenes_model.sh [NOVA_BINARY] [OUT_DIR]
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
NOVA="${1:-$ROOT/build/apps/nova/nova}"
OUT="${2:-$ROOT/models/nova-tiny-nuscenes-sim}"
[ -x "$NOVA" ] || { echo "no nova binary at $NOVA (build first, or pass it)" >&2; exit 2; }
WORK="$(mktemp -d "${TMPDIR:-/tmp}/nova-tiny-nuscenes.XXXXXX")"
trap 'rm -rf "$WORK"' EXIT
"$NOVA" simulate --preset "$ROOT/configs/sim/nuscenes.yaml" --format nuscenes --out "$WORK/data" --seed 101 --scenes 20 --quiet
"$NOVA" train --config "$ROOT/configs/nuscenes_bundled_training.yaml" --data "$WORK/data" --out "$WORK/run" --threads 2 --no-progress \
  --val-sequences none
mkdir -p "$OUT"
for f in config.json model.safetensors tokenizer.json geo_components.safetensors training.json; do
  cp "$WORK/run/$f" "$OUT/$f"
done
echo "bundled model written to $OUT"
