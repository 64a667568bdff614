#include "nova/assoc/prior_fused_scorer.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "nova/core/error.hpp"
#include "nova/core/iou.hpp"

namespace nova {
namespace {

// The prior's margin above its threshold, as a fraction of the room up to 1 (1 when there is no room).
double margin(double p_prior, double thr) {
  const double room = 1.0 - thr;
  return room > 0 ? (p_prior - thr) / room : 1.0;
}

// `value` as a float that is still >= thr (float rounding must not drop an accepted cell).
float at_least(double value, double thr) {
  float f = static_cast<float>(value);
  while (static_cast<double>(f) < thr) f = std::nextafter(f, 2.0f);
  return f;
}

}  // namespace

std::string prior_fusion_error(const PriorFusion& f) {
  if (!(f.weight >= 0) || !std::isfinite(f.weight)) return "weight: must be >= 0";
  if (!(f.veto >= 0 && f.veto <= 1)) return "veto: must be in [0, 1]";
  for (const auto& [label, v] : f.class_veto)
    if (!(v >= 0 && v <= 1)) return "classes: " + label + ": veto: must be in [0, 1]";
  for (const auto& [label, w] : f.class_weight)
    if (!(w >= 0) || !std::isfinite(w)) return "classes: " + label + ": weight: must be >= 0";
  if (!(f.veto_margin >= 0 && f.veto_margin <= 1)) return "veto_margin: must be in [0, 1]";
  if (!(f.rescue >= 0 && f.rescue <= 1)) return "rescue: must be in [0, 1]";
  if (!(f.rescue_distance >= 0) || !std::isfinite(f.rescue_distance)) return "rescue_distance: must be >= 0";
  return "";
}

PriorFusedScorer::PriorFusedScorer(std::unique_ptr<PairScorer> prior, std::unique_ptr<PairScorer> refiner,
                                   PriorFusion fusion)
    : prior_(std::move(prior)), refiner_(std::move(refiner)), fusion_(fusion) {
  if (!prior_ || !refiner_) throw Error("PriorFusedScorer: prior and refiner are both required");
  if (const std::string e = prior_fusion_error(fusion_); !e.empty()) throw Error("prior fusion: " + e);
}

void PriorFusedScorer::begin_sequence(const std::string& name) {
  prior_->begin_sequence(name);
  refiner_->begin_sequence(name);
}

void PriorFusedScorer::score(const ScoreRequest& req, PairScores& scores) {
  prior_->score(req, scores);
  scores.keep_reference();  // the prior's own decision, for the tracker's "changed" count
  const int rows = static_cast<int>(req.tracks.size()), cols = static_cast<int>(req.detections.size());
  refine_mask_.rows = rows;
  refine_mask_.cols = cols;
  refine_mask_.allowed.assign(static_cast<std::size_t>(rows) * cols, 0);
  row_threshold_.resize(static_cast<std::size_t>(rows));
  row_veto_.resize(static_cast<std::size_t>(rows));
  row_weight_.resize(static_cast<std::size_t>(rows));
  std::size_t asked = 0;
  for (int r = 0; r < rows; ++r) {
    const double thr = row_threshold_[r] = prior_->yes_threshold(req.tracks[r]->label).value_or(0.0);
    row_veto_[r] = fusion_.veto_for(req.tracks[r]->label);
    row_weight_[r] = fusion_.weight_for(req.tracks[r]->label);
    for (int c = 0; c < cols; ++c) {
      if (!scores.was_evaluated(r, c)) continue;
      if (!(scores.at(r, c) >= thr)) {
        // Rejected by the prior but inside the tracker's gate: a rescue question when enabled.
        if (fusion_.rescue > 0 &&
            (fusion_.rescue_distance == 0 ||
             centre_distance_bev(req.tracks[r]->predicted, req.detections[c].box) <= fusion_.rescue_distance)) {
          refine_mask_.allowed[static_cast<std::size_t>(r) * cols + c] = 1;
          ++asked;
        }
        continue;
      }
      // Veto only: a cell the veto cannot touch needs no p_yes.
      if (row_weight_[r] == 0 && !(margin(scores.at(r, c), thr) <= fusion_.veto_margin)) continue;
      refine_mask_.allowed[static_cast<std::size_t>(r) * cols + c] = 1;
      ++asked;
    }
  }
  if (asked == 0) return;
  refined_.reset(rows, cols);
  refiner_->score(ScoreRequest{req.frame, req.tracks, req.detections, &refine_mask_}, refined_);
  for (int r = 0; r < rows; ++r) {
    const double thr = row_threshold_[r];
    for (int c = 0; c < cols; ++c) {
      if (!refine_mask_.at(r, c) || !refined_.was_evaluated(r, c)) continue;
      const double q = std::clamp(static_cast<double>(refined_.at(r, c)), 0.0, 1.0);
      // A cell is changed only at its own visit, so its p is still the prior's here: below the
      // threshold, it was asked as a rescue question.
      if (!(scores.at(r, c) >= thr)) {
        ++stats_.rescue_asked;
        const bool rescue = q >= fusion_.rescue;
        if (observer_)  // not vetoed; a rescue question; rescued or not
          observer_(RefinedCell{req.frame, *req.tracks[r], c, req.detections[c], scores.at(r, c), q, false, true, rescue});
        if (!rescue) continue;  // the prior's rejection stands
        ++stats_.rescued;
        scores.set_confidence(r, c, static_cast<float>(q));
        scores.set(r, c, at_least(thr, thr));  // accepted, at the lowest accepted score
        continue;
      }
      ++stats_.refined;
      const double m = margin(scores.at(r, c), thr);
      const bool veto = q < row_veto_[r] && m <= fusion_.veto_margin;
      scores.set_confidence(r, c, static_cast<float>(q));  // the LM's judgement, kept for hit credit
      if (observer_)
        observer_(RefinedCell{req.frame, *req.tracks[r], c, req.detections[c], scores.at(r, c), q, veto});
      if (veto) {
        if (fusion_.suppress_vetoed) scores.veto_birth(c);
        scores.clear(r, c);
        ++stats_.vetoed;
        continue;
      }
      const double weight = row_weight_[r];
      if (weight == 0) continue;  // veto only: the prior's p stays exactly as it was
      // The prior's margin above its threshold, as a fraction of the room up to 1, shrinks by
      // weight · (1 − q) but stays >= 0: the refiner re-ranks, and only the veto rejects.
      scores.set(r, c, at_least(thr + std::max(0.0, m - weight * (1.0 - q)) * (1.0 - thr), thr));
    }
  }
}

std::string PriorFusedScorer::run_summary() const {
  char pct[32];
  std::snprintf(pct, sizeof pct, "%.1f", stats_.vetoed_percent());
  std::string s = refiner_->name() + " scored " + std::to_string(stats_.refined) + " pairs the " + prior_->name() +
                  " scorer accepted and vetoed " + std::to_string(stats_.vetoed) + " (" + pct + " %)";
  if (fusion_.rescue > 0)
    s += ", and rescued " + std::to_string(stats_.rescued) + " of " + std::to_string(stats_.rescue_asked) + " it rejected";
  return s;
}

}  // namespace nova
