# nuScenes tracking preset (docs/design.md §1.1). Classes are the devkit's 7 tracking classes; the
# Base/Novel split is the NOVA paper's. The paper uses no aliases for nuScenes.
dataset: nuscenes
classes: [car, truck, bus, trailer, pedestrian, motorcycle, bicycle]
aliases: {}
base: [car, trailer, pedestrian, bicycle]
novel: [truck, bus, motorcycle]

# Tracker loop (docs/design.md §1.5), the NOVA release's nuScenes settings. Keys: src/nova/track/tracker_config.hpp.
tracker:
  history: 3
  class_gate: false
  track_class: vote          # ours: a track's class is the most frequent label of its matches, so a car
                             # the detector calls "truck" now and then stays one car track (last = release)
  rule: yes_threshold
  yes_threshold: 0.5
  distance_weight: 0.05      # [1/m]
  detection_threshold: 0.1
  birth_threshold: 0.1
  gate: 4.0                  # [m] 3D centre distance
  min_hits: 2
  max_age: 12                # [frames] removed once misses > 12 (the release: 3, the paper states 30); ours:
                             # the Novel detector misses often, and a track lost after 3 frames (0.3 s at the
                             # simulator's 10 Hz) is reborn with a new id (docs/experiments/crossval.md)
  motion: none               # or constant_velocity (ours); the kinematic scorer always runs its CV (kinematic:)
  assignment: hungarian
  emit_lost: true
  lost_score: kept
  hit_bonus: 0.4             # ours: + 0.4 per hit, up to 10 hits, on the reported score, so a track with
  hit_cap: 10                # more evidence ranks higher (0 = the release; docs/experiments/crossval.md)
  classes:
    truck: {gate: 8.0}
    bus: {gate: 8.0}
    pedestrian: {gate: 3.0}
    bicycle: {gate: 3.0}
    motorcycle: {min_hits: 1}  # ours: a Novel class seen ~half the time; confirmed on its first hit

# Kinematic scorer (the baseline, and the prior the LM refines). Keys: src/nova/assoc/kinematic_config.hpp.
# Ours: small objects are matched by bird's-eye-view centre distance instead of GIoU — a jittery
# pedestrian, bicycle or motorcycle box a metre off its track has a GIoU far below −0.2 but is
# still that object. Chosen on simulator seed 205 (Base + Novel AMOTA 85.72 → 90.17), confirmed
# once on held-out seed 406: Base 59.45 → 61.37, Novel 22.25 → 26.35 (docs/experiments/crossval.md).
kinematic:
  distance_scale: 50         # [m]
  default: {metric: giou_3d, threshold: -0.2}
  classes:
    pedestrian: {metric: dist_bev, threshold: 1.5}   # [m]
    bicycle: {metric: dist_bev, threshold: 1.5}
    motorcycle: {metric: dist_bev, threshold: 2.0}

# Language-model scorer (docs/design.md §1.2, §2.1). Keys: src/nova/assoc/lm/lm_config.hpp. The model
# directory comes from `nova track --model DIR` (or a `model:` key here).
lm:
  model: models/nova-tiny-nuscenes-sim  # bundled open-vocabulary model (simulated scenes); --model overrides
  hybrid: true               # Novel / unlisted labels shown as Unknown in the prompt
  geometry: box              # <box> embeddings from the Geometry Encoder (text: numbers in the prompt)
  bf16: false                # fp32 reference; true = bf16 autocast (oneDNN)
  threads: 1                 # torch threads (0 = all cores)
  max_tokens_per_forward: 6144
  max_candidates_per_row: 48
  # The LM refines the kinematic scorer (assoc/prior_fused_scorer.hpp): of the pairs the kinematic
  # scorer accepts, a clear "No" (p_yes < veto) makes the pair infeasible; of the pairs inside the
  # tracker's gate that it rejects, p_yes >= rescue makes the pair feasible, ranked below every
  # accepted one (ours; chosen on simulator seed 205, docs/experiments/crossval.md; 0 = veto only).
  # `tracker: {hit_credit: p_yes}` would credit each match's hit by its p_yes (docs/experiments/crossval.md).
  kinematic_prior: {weight: 0, veto: 0.2, veto_margin: 1, suppress_vetoed: false, rescue: 0.5}

# Training the open-vocabulary model on simulated scenes (nova simulate --preset
# configs/sim/nuscenes.yaml --format nuscenes): detections tied to GT by BEV centre distance (any label),
# Novel classes (truck, bus, motorcycle) and unlisted labels trained as Unknown.
train:
  seed: 0
  source: detections
  detector: sim_ov
  match: {metric: centre_distance, distance: 2.0, same_class: false}  # a flipped label is still the object
  history_length: 3
  ratios: {positive: 0.5, hard: 0.4, local: 0.0, random: 0.1, on_policy: 1.0}  # on_policy: the pairs the
                             # kinematic tracker asks about on the training scenes (ours; 0 = the release)
  on_policy_cells: gated     # ours: every pair inside the tracker's gate, also those the kinematic scorer
                             # rejects (what lm.kinematic_prior.rescue asks the model about)
  hard_k: 3
  jitter: {centre: 0.2, size: 0.02, yaw: 0.02}   # [m, m, rad]
  hybrid_prompting: true
  geometry_frame: absolute
  val_samples: 2000
  scratch: {hidden_size: 128, num_layers: 2, num_heads: 4, num_kv_heads: 2, intermediate_size: 256,
            vocab_size: 1000, lr_lm: 1.0e-3, lr_head: 1.0e-3, batch: 16, accumulation: 2, epochs: 20,
            max_samples_per_epoch: 7200}   # 20 epochs: ~6 min on this 2-core machine (one member of the bundled ensemble)
