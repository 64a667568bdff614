# The base of the paper-table ablation grids in this folder: configs/kitti.yaml with the training
# recipe its bundled model had before 2026-12-22 (the release's absolute geometry frame, 1 epoch;
# models/nova-tiny-kitti), so each table compares one change against the paper's features, and the
# numbers in docs/experiments/ablations.md stay reproducible.
extends: ../kitti.yaml

lm:
  model: ../models/nova-tiny-kitti

train:
  geometry_frame: absolute
  scratch: {epochs: 1}
