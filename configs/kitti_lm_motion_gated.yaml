# KITTI tracking with the LM's "motion-gated" association: the LM alone decides, the paper's cost
# (1 − p_yes) + w·distance, but only for same-class pairs inside a per-class gate around each
# track's constant-velocity prediction, with the kinematic lifecycle. configs/kitti.yaml has the
# default LM setting (the LM vetoing the kinematic scorer), configs/kitti_nova_release.yaml the
# faithful one. Everything not stated here is configs/kitti.yaml's (`extends:`, data/preset.hpp).
extends: kitti.yaml

lm:
  model: models/nova-tiny-kitti  # the release's features (see train: below)
  bf16: false                # fp32, the reference precision
  kinematic_prior: ~         # no kinematic prior: the LM alone decides (`~` removes the key)
  tracker:                   # on top of the `tracker:` section of configs/kitti.yaml
    class_gate: true
    yes_threshold: 0.05      # only clear "No"s are infeasible; the distance term ranks the rest
    distance_weight: 0.3     # [1/m], to the constant-velocity prediction
    detection_threshold: none
    birth_threshold: none
    motion: constant_velocity
    report: state            # Kalman posterior when matched, prediction when lost
    emit_lost: true
    lost_score: kept
    warmup_output: true
    classes:
      car: {gate: 3, min_hits: 2, max_age: 1, score: detection, hit_bonus: 0.5, hit_cap: 6}
      pedestrian: {gate: 2, min_hits: 1, max_age: 2, assignment: greedy, score: detection, hit_bonus: 0.5,
                   hit_cap: 6}
      cyclist: {gate: 3, min_hits: 3, max_age: 3, emit_lost: false, score: mean, hit_bonus: 1.0, hit_cap: 10}

# The bundled model of the release's features (absolute geometry frame, 1 epoch; models/nova-tiny-kitti),
# not configs/kitti.yaml's track-extrapolated one: the faithful run keeps the release's input definition.
train:
  geometry_frame: absolute
  scratch: {epochs: 1}
