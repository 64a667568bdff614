# The paper's Table V, the half nova runs: hybrid prompting (Novel classes shown as Unknown) against
# showing every class by its label. (The paper's third row, discarding Novel objects from training,
# is not implemented yet.)
# nova ablate --grid configs/ablations/table5_hybrid.yaml --data ../shared/data/kitti-tracking-train --out out/ablate/t5
table: V
title: Hybrid prompting
preset: ../kitti.yaml
scorer: lm
expect: "hybrid prompting helps the Novel classes"
variants:
  - name: hybrid prompting (Novel as Unknown, the paper)
    set: {}
  - name: every class by its label
    set: {train: {hybrid_prompting: false}, lm: {hybrid: false}}
