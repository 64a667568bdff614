#!/usr/bin/env bash
# Reproduces the two bundled KITTI models from the shared KITTI train split: each trains on
# sequences 0000 0002 0003 0004 0005 0007 0009 and validates on 0011 0017 0020 (the train: section
# of its preset), then keeps only the inference files.
# - models/nova-tiny-kitti-extrapolated: configs/kitti.yaml's recipe (the default lm.model; the
#   track-extrapolated geometry frame, 4 epochs, ~1.5 min);
# - models/nova-tiny-kitti: the release's features (absolute frame, 1 epoch, ~25 s), the model of
#   configs/kitti_nova_release.yaml and configs/kitti_lm_motion_gated.yaml (their train: sections).
# Usage: bash scripts/train_bundled_model.sh [NOVA_BINARY] [KITTI_DIR] [MODELS_DIR]
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
NOVA="${1:-$ROOT/build/apps/nova/nova}"
DATA="${2:-$ROOT/../shared/data/kitti-tracking-train}"
MODELS="${3:-$ROOT/models}"
[ -x "$NOVA" ] || { echo "no nova binary at $NOVA (build first, or pass it)" >&2; exit 2; }
[ -d "$DATA" ] || { echo "no KITTI data at $DATA" >&2; exit 2; }
WORK="$(mktemp -d "${TMPDIR:-/tmp}/nova-tiny-kitti.XXXXXX")"
trap 'rm -rf "$WORK"' EXIT
train_one() {  # PRESET MODEL_NAME
  "$NOVA" train --config "$ROOT/configs/$1" --data "$DATA" --out "$WORK/$2" --threads 2 --no-progress
  mkdir -p "$MODELS/$2"
  for f in config.json model.safetensors tokenizer.json geo_components.safetensors training.json; do
    cp "$WORK/$2/$f" "$MODELS/$2/$f"
  done
  echo "bundled model written to $MODELS/$2"
}
train_one kitti.yaml nova-tiny-kitti-extrapolated
train_one kitti_lm_motion_gated.yaml nova-tiny-kitti
