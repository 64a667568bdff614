# KITTI preset with the kinematic tracker set exactly as AB3DMOT's KITTI / PointRCNN release
# (docs/design.md Appendix A; AB3DMOT_libs/model.py get_param, configs/KITTI.yml): the faithful
# baseline that configs/kitti.yaml's tuned `kinematic:` section is measured against.
#   nova track --config configs/kitti_ab3dmot.yaml --data DIR --out OUT --scorer kinematic
# Dataset keys are identical to configs/kitti.yaml.
dataset: kitti
classes: [car, pedestrian, cyclist]
aliases: {van: car, truck: car, tram: car, person_sitting: pedestrian}
base: [car, cyclist]
novel: [pedestrian]

# Keys: src/nova/assoc/kinematic_config.hpp, src/nova/track/tracker_config.hpp.
# AB3DMOT's max_age counts "time since update < max_age"; ours removes once misses > max_age, so
# AB3DMOT's max_age 2 / 4 are 1 / 3 here. Not reproduced: ego-motion compensation (off in
# AB3DMOT's KITTI.yml, ego_com: false).
kinematic:
  distance_scale: 50         # [m] p = 1 − d / 50 (monotone, so the assignment is unchanged)
  # The tracker's motion model when this scorer runs: constant velocity, with these settings.
  report: state              # matched tracks report the Kalman state after the update
  noise:                     # P0 = diag(10·1₇, 10⁴·1₃), Q = diag(1₇, 0.01·1₃), R = I₇
    p0: [10, 10, 10, 10, 10, 10, 10, 10000, 10000, 10000]
    q: [1, 1, 1, 1, 1, 1, 1, 0.01, 0.01, 0.01]
    r: [1, 1, 1, 1, 1, 1, 1]
  default: {metric: giou_3d, threshold: -0.2}
  classes:
    car: {metric: giou_3d, threshold: -0.2}
    pedestrian: {metric: giou_3d, threshold: -0.4}
    cyclist: {metric: dist_3d, threshold: 2.0}
  tracker:
    history: 3
    class_gate: true         # one tracker per class
    rule: threshold_after    # assign on every pair, then drop matches below the threshold
    distance_weight: 0
    warmup_output: true      # every track is reported while frame <= min_hits
    detection_threshold: none  # PointRCNN scores are raw logits; AB3DMOT filters none
    birth_threshold: none
    gate: none
    emit_lost: true          # predicted boxes reported while time_since_update < max_age
    lost_score: kept         # ... with the last detection's score (trk.info)
    score: detection
    hit_bonus: 0
    confirm_score: none
    classes:
      car: {min_hits: 3, max_age: 1, assignment: hungarian}
      pedestrian: {min_hits: 1, max_age: 3, assignment: greedy}
      cyclist: {min_hits: 3, max_age: 3, assignment: hungarian}
