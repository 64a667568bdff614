#pragma once
// What the sample miner draws (docs/design.md §1.4) and how detections get their training labels.
// Parsed from the preset's `train:` section (train_config.hpp); defaults are the release's.
#include <cstdint>
#include <string>

#include "nova/model/prompt.hpp"
#include "nova/track/gt_matching.hpp"  // MatchMetric

namespace nova::train {

// Where the boxes of a training pair come from.
enum class BoxSource {
  Detections,  // detector boxes tied to ground truth by gt_matching (identity-less clutter = negatives)
  GroundTruth, // ground-truth boxes themselves (no detector run); jitter makes positives imperfect
};

struct MiningConfig {
  BoxSource source = BoxSource::Detections;
  MatchMetric match_metric = MatchMetric::Iou3d;
  double match_iou = 0.25;          // [IoU]
  double match_distance = 2.0;      // [m]
  // Tie a detection only to GT of its own label (the release's per-class rule); false ties across
  // labels, so a car the detector calls "truck" is a positive of the car's track (label-robust).
  bool match_same_class = true;
  int history_length = 3;           // L: observations shown before the candidate
  int max_history_gap = 4;          // [frames] a history older than this before the candidate is a dead track
  // Kind ratios (need not sum to 1; normalised): jittered positive, hard, local, random negative.
  double ratio_positive = 0.5;
  double ratio_hard = 0.4;
  double ratio_local = 0.0;
  double ratio_random = 0.1;
  // On-policy pairs (ours): (track, candidate) pairs the tracker itself asks about when run over
  // the training sequences (train/on_policy_pairs.hpp), labelled by GT identity; drawn at this ratio
  // among the kinds when the trainer was given any.
  double ratio_on_policy = 0.0;
  // Which of the tracker's cells become on-policy pairs: those its kinematic scorer accepts (what
  // the LM's veto is asked about), or every cell inside the tracker's gate (also what
  // lm.kinematic_prior.rescue asks about: pairs the prior rejects).
  enum class OnPolicyCells { Accepted, Gated };
  OnPolicyCells on_policy_cells = OnPolicyCells::Accepted;
  int hard_k = 3;                   // hard negative: uniform among the k nearest other identities
  double local_radius = 4.0;        // [m] local negative: any other identity within this centre distance
  double jitter_centre = 0.2;       // [m] σ on each centre axis (positives)
  double jitter_size = 0.02;        // [m] σ on l, w, h
  double jitter_yaw = 0.02;         // [rad] σ on yaw
  bool hybrid_prompting = true;     // Novel / unlisted labels shown as "Unknown"
  // The paper's Table V alternative to hybrid prompting: Novel objects left out of training
  // altogether — detections tied to a Novel GT object or labelled with a Novel class are removed
  // from the pairs' pools (neither tracks nor negatives), Novel GT objects make no tracks, and
  // on-policy pairs that show a Novel label are dropped.
  bool discard_novel = false;
  // Boxes in the prompt as `<box>` embeddings (the method) or as numbers in the text (the paper's
  // Table III ablation); inference must use the same (lm.geometry).
  model::GeometryMode geometry = model::GeometryMode::BoxToken;
  // Frame of the Geometry Encoder features (model/prompt.hpp): absolute is the release's;
  // track_relative is ours. Saved with the model, so inference uses what training used.
  model::GeometryFrame geometry_frame = model::GeometryFrame::Absolute;
  double gt_score = 1.0;            // detector score given to ground-truth boxes (BoxSource::GroundTruth)
  uint64_t seed = 0;
};

}  // namespace nova::train
