# The paper's Table V: hybrid prompting (Novel classes shown as Unknown) against showing every class
# by its label, and against discarding Novel objects from training (train.discard_novel).
# nova ablate --grid configs/ablations/table5_hybrid.yaml --data ../shared/data/kitti-tracking-train --out out/ablate/t5
table: V
title: Hybrid prompting
preset: kitti_release_features.yaml
scorer: lm
expect: "hybrid prompting helps the Novel classes"
variants:
  - name: hybrid prompting (Novel as Unknown, the paper)
    set: {}
  - name: every class by its label
    set: {train: {hybrid_prompting: false}, lm: {hybrid: false}}
  - name: Novel objects discarded from training
    set: {train: {discard_novel: true}}
