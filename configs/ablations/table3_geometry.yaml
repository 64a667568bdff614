# The paper's Table III: boxes as Geometry Encoder `<box>` embeddings against numbers written into
# the prompt ("Box:[x,y,z,l,w,h,yaw,score]", 2 decimals), in training and scoring alike.
# nova ablate --grid configs/ablations/table3_geometry.yaml --data ../shared/data/kitti-tracking-train --out out/ablate/t3
table: III
title: Geometry Encoder against text coordinates
preset: kitti_release_features.yaml
scorer: lm
expect: "the Geometry Encoder beats text coordinates"
variants:
  - name: Geometry Encoder (the paper)
    set: {}
  - name: text coordinates
    set: {train: {geometry: text}, lm: {geometry: text}}
