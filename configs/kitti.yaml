# KITTI tracking preset (docs/design.md §1.1, §1.5). Classes follow the KITTI tracking benchmark;
# the Base/Novel split is the NOVA paper's.
dataset: kitti
classes: [car, pedestrian, cyclist]
aliases: {van: car, truck: car, tram: car, person_sitting: pedestrian}
base: [car, cyclist]
novel: [pedestrian]

# Tracker loop (docs/design.md §1.5), the NOVA release's KITTI settings. Keys: src/nova/track/tracker_config.hpp.
tracker:
  history: 3
  class_gate: false          # the release matches across labels (hybrid prompting shows Unknown)
  rule: yes_threshold        # cells with p_yes < yes_threshold are infeasible before Hungarian
  yes_threshold: 0.42
  distance_weight: 0.1       # [1/m]
  detection_threshold: 0.1
  birth_threshold: 0.1
  gate: none
  min_hits: 1
  max_age: 3                 # [frames] removed once misses > 3 (the paper states 30)
  motion: none               # or constant_velocity (ours); the kinematic scorer always runs its CV (kinematic:)
  assignment: hungarian
  emit_lost: true
  lost_score: 0
  classes:
    pedestrian: {detection_threshold: 0.06}
  # Every row of a track carries the track's mean score, rounded to 1/64 (ours, for every scorer of
  # this preset): the protocol ranks tracks by that mean, and rounding makes the reference's
  # repeated re-averaging exact (track/track_mean_scores.hpp). `frame` keeps per-frame scores (online).
  output_score: track_mean

# Kinematic baseline (AB3DMOT, KITTI, PointRCNN). Keys: src/nova/assoc/kinematic_config.hpp.
# AB3DMOT's max_age counts "time since update < max_age"; ours removes once misses > max_age, so
# AB3DMOT's max_age 2 / 4 are 1 / 3 here. rule threshold_after = AB3DMOT's assign-then-threshold.
kinematic:
  distance_scale: 50         # [m]
  default: {metric: giou_3d, threshold: -0.2}
  classes:
    car: {metric: giou_3d, threshold: -0.2}
    pedestrian: {metric: giou_3d, threshold: -0.4}
    cyclist: {metric: dist_3d, threshold: 2.0}
  tracker:
    class_gate: true         # one tracker per class, as AB3DMOT
    rule: threshold_after
    distance_weight: 0
    detection_threshold: none  # PointRCNN scores are raw logits; AB3DMOT filters none
    birth_threshold: none
    gate: none
    emit_lost: true            # AB3DMOT reports predicted boxes while time_since_update < max_age
    lost_score: kept
    warmup_output: true        # ... and every track while frame <= min_hits
    # Per class as AB3DMOT (Car min_hits 3, max_age 2→1; Pedestrian 1, 4→3; Cyclist 3, 4→3;
    # faithful copy: configs/kitti_ab3dmot.yaml) with these changes (why, and what each measured:
    # docs/experiments/kinematic_tuning.md):
    # - car min_hits 2: a car seen twice is confirmed.
    # - pedestrian max_age 2: a constant-velocity guess of a ~0.6 m box rarely holds 3 frames.
    # - hit_bonus / hit_cap: the reported score grows with a track's hits, so that the protocol,
    #   which ranks whole tracks by their mean score, ranks long tracks above short ones.
    # - cyclist emit_lost false: no predicted boxes after a miss.
    classes:
      car: {min_hits: 2, max_age: 1, assignment: hungarian, score: detection, hit_bonus: 0.5, hit_cap: 6}
      pedestrian: {min_hits: 1, max_age: 2, assignment: greedy, score: detection, hit_bonus: 0.5, hit_cap: 6}
      cyclist: {min_hits: 3, max_age: 3, assignment: hungarian, emit_lost: false, score: mean, hit_bonus: 1.0,
                hit_cap: 10}

# Language-model scorer (docs/design.md §1.2, §2.1). Keys: src/nova/assoc/lm/lm_config.hpp. The model
# directory comes from `nova track --model DIR` (or a `model:` key here).
lm:
  model: models/nova-tiny-kitti-extrapolated  # bundled small model, the train: section below
                             # (scripts/train_bundled_model.sh); --model overrides
  hybrid: true               # Novel / unlisted labels shown as Unknown in the prompt
  geometry: box              # <box> embeddings from the Geometry Encoder (text: numbers in the prompt)
  bf16: true                 # score on the decoder's bf16 copy (weights cast once, oneDNN); false = fp32
  threads: 1                 # torch threads (0 = all cores); spinning OpenMP threads collapse when the
                             # cores are shared, and the tiny model gains little from a 2nd thread
  max_tokens_per_forward: 6144
  max_candidates_per_row: 48
  # The LM on a kinematic prior (ours, on top of the release; assoc/prior_fused_scorer.hpp): the
  # kinematic scorer above proposes, with its motion model, thresholds and lifecycle; the LM is
  # asked only about the pairs it accepts, and a clear "No" (p_yes < veto) makes a pair
  # infeasible. weight > 0 also lets p_yes re-rank accepted pairs (0 = veto only); veto_margin < 1
  # vetoes only where the kinematic margin is small (1 = everywhere); suppress_vetoed keeps a
  # vetoed detection from starting a track. How these were chosen: docs/experiments/lm_tracking.md. Other LM
  # settings: configs/kitti_nova_release.yaml (faithful: the LM alone, the release's tracker),
  # configs/kitti_lm_motion_gated.yaml (the LM alone inside constant-velocity distance gates).
  kinematic_prior: {weight: 0, veto: 0.08, veto_margin: 1, suppress_vetoed: false}

# Training (docs/design.md §1.4). Keys: src/nova/train/train_config.hpp. Mining and the lora: block
# are the release's; scratch: is the bundled small model (models/nova-tiny-kitti), trained from
# scratch on the shared train split with the dev sequences held out for validation.
train:
  seed: 0
  source: detections         # PointRCNN boxes tied to GT by Hungarian on 3D IoU >= 0.25
  match: {metric: iou_3d, iou: 0.25}
  history_length: 3
  ratios: {positive: 0.5, hard: 0.4, local: 0.0, random: 0.1}
  hard_k: 3
  jitter: {centre: 0.2, size: 0.02, yaw: 0.02}   # [m, m, rad]
  hybrid_prompting: true     # pedestrian (Novel) trained as Unknown
  geometry_frame: track_extrapolated  # ours: the candidate relative to the track's constant-velocity
                             # extrapolation, history relative to its newest box (absolute = the release;
                             # docs/experiments/crossval.md, "The candidate where the track is going")
  train_sequences: ["0000", "0002", "0003", "0004", "0005", "0007", "0009"]
  val_sequences: ["0011", "0017", "0020"]
  val_samples: 2000
  lora: {r: 16, alpha: 32, dropout: 0, lr_lm: 5.0e-5, lr_head: 2.0e-4, batch: 4, accumulation: 8, epochs: 8}
  scratch: {hidden_size: 128, num_layers: 2, num_heads: 4, num_kv_heads: 2, intermediate_size: 256,
            vocab_size: 1000, lr_lm: 1.0e-3, lr_head: 1.0e-3, batch: 16, accumulation: 2, epochs: 4,
            max_samples_per_epoch: 7200}   # 4 epochs: ~1.5 min on this 2-core machine

# Evaluation, AB3DMOT's KITTI protocol (docs/design.md §1.6). Keys: apps/nova/eval_kitti.cpp;
# `nova eval --iou` overrides iou_threshold.
eval:
  iou_threshold: 0.25        # 3D IoU a match needs, all classes
  min_height_px: 25          # unmatched predictions with a 2D box this short or shorter are ignored
  max_truncation: 0          # GT with larger truncation are ignored
  max_occlusion: 2           # GT with larger occlusion are ignored
