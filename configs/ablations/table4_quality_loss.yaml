# The paper's Table IV: the IoU-quality auxiliary loss (loss = CE + w · MSE of the quality head).
# nova ablate --grid configs/ablations/table4_quality_loss.yaml --data ../shared/data/kitti-tracking-train --out out/ablate/t4
table: IV
title: IoU-quality auxiliary loss
preset: kitti_release_features.yaml
scorer: lm
expect: "the auxiliary loss (w = 1) helps association over CE alone"
variants:
  - name: CE + quality loss (w = 1, the paper)
    set: {}
  - name: CE only (w = 0)
    set: {train: {scratch: {quality_weight: 0}}}
