# The paper's Table VII: history length L (observations shown to the LM per track), in training and
# tracking alike. (L = 0 — no history — is not a setting nova's prompt has.)
# nova ablate --grid configs/ablations/table7_history.yaml --data ../shared/data/kitti-tracking-train --out out/ablate/t7
table: VII
title: History length L
preset: kitti_release_features.yaml
scorer: lm
expect: "a longer history helps up to L = 3"
variants:
  - name: L = 1
    set: {train: {history_length: 1}, tracker: {history: 1}}
  - name: L = 3 (the paper)
    set: {}
  - name: L = 5
    set: {train: {history_length: 5}, tracker: {history: 5}}
