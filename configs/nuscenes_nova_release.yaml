# The NOVA release's nuScenes tracker, faithful (docs/design.md §1.5): the LM alone decides every
# pair inside the centre gates (4 m; truck and bus 8, pedestrian and bicycle 3) with the cost
# (1 − p_yes) + 0.05·d [1/m] and yes-threshold 0.5; a track's class is its last label; tracks are
# confirmed after 2 hits and removed after 3 misses; reported scores are the detections' own.
# Everything else is configs/nuscenes.yaml's (`extends:`, data/preset.hpp), whose additions on top
# of the release this file takes back: the vote over labels, the hit bonus, the longer lifecycle,
# the kinematic prior under the LM, and on-policy training pairs.
extends: nuscenes.yaml
tracker:
  track_class: last
  max_age: 3
  hit_bonus: 0
  classes:
    motorcycle: {min_hits: 2}
lm:
  kinematic_prior: ~
train:
  ratios: {on_policy: 0.0}
