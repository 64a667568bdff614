# The paper's Table VI: how training pairs are sampled — negatives (hard = among the 3 nearest other
# identities, local = within train.local_radius, random = any other identity) and the jitter on
# positives.
# nova ablate --grid configs/ablations/table6_sampling.yaml --data ../shared/data/kitti-tracking-train --out out/ablate/t6
table: VI
title: Sampling strategy
preset: kitti_release_features.yaml
scorer: lm
expect: "hard negatives and jitter give the best association; random negatives the worst"
variants:
  - name: hard negatives + jitter (the release)
    set: {}
  - name: random negatives
    set: {train: {ratios: {positive: 0.5, hard: 0.0, local: 0.0, random: 0.5}}}
  - name: local negatives
    set: {train: {ratios: {positive: 0.5, hard: 0.0, local: 0.4, random: 0.1}}}
  - name: hard negatives, no jitter
    set: {train: {jitter: {centre: 0.0, size: 0.0, yaw: 0.0}}}
