# The training preset of models/nova-tiny-nuscenes-sim (scripts/train_bundled_nuscenes_model.sh):
# configs/nuscenes.yaml with the track lifecycle the model was trained under (its on-policy pairs
# are the pairs the kinematic tracker asks about on the training scenes, so they depend on it).
# The preset's longer lifecycle (max_age 12, motorcycle min_hits 1) came after; a model retrained
# under it scored lower on the choice seed (docs/experiments/crossval.md), so this one stays.
# The script trains this recipe (20 epochs, the preset's train: section) with seeds 0, 1, 2 and
# ensembles the members that converged (docs/experiments/crossval.md, "An ensemble of trainings").
extends: nuscenes.yaml
tracker:
  max_age: 3
  classes:
    motorcycle: {min_hits: 2}
