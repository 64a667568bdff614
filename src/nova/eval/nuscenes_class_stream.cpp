#include "nova/eval/nuscenes_class_stream.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "nova/core/error.hpp"

namespace nova {
using namespace nuscenes_passes;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

void set_nan(NuThresholdMetrics& m) {
  m.confidence = m.recall_hypo = m.recall = m.motar = m.gt = m.mota = m.motp = m.faf = m.tp = m.mt = m.ml = m.fp =
      m.fn = m.ids = m.frag = m.tid = m.lgd = kNaN;
}

// numpy.interp(x, xp, fp, right=0) with xp[i] = (i + 1) / num_gt (the recall of rank i, increasing)
// and fp[i] = the score of rank i (descending), both computed on demand from the runs.
double interp_score_at_recall(double x, DescendingScoreRuns& scores, long num_gt) {
  const long n = scores.count();
  auto xp = [&](long i) { return static_cast<double>(i + 1) / static_cast<double>(num_gt); };
  if (n == 1) return x < xp(0) ? scores.at(0) : (x > xp(0) ? 0.0 : scores.at(0));
  if (x > xp(n - 1)) return 0.0;
  if (x == xp(n - 1)) return scores.at(n - 1);
  if (x < xp(0)) return scores.at(0);
  // j = the last rank with xp[j] <= x (upper_bound − 1).
  long lo = 0, hi = n;  // first rank with xp > x lies in [lo, hi]
  while (lo < hi) {
    const long mid = lo + (hi - lo) / 2;
    if (xp(mid) > x) hi = mid;
    else lo = mid + 1;
  }
  const long j = lo - 1;
  if (xp(j) == x) return scores.at(j);
  const double slope = (scores.at(j + 1) - scores.at(j)) / (xp(j + 1) - xp(j));
  return slope * (x - xp(j)) + scores.at(j);
}

}  // namespace

NuClassEvaluationStream::NuClassEvaluationStream(std::string cls, const NuScenesTrackingConfig& config, std::string scratch_dir)
    : cls_(std::move(cls)), cfg_(config), scratch_dir_(std::move(scratch_dir)) {}

void NuClassEvaluationStream::add(const NuTrackingScene& scene) {
  ClassData data;
  const bool clean = duplicate_.empty();
  index_scene(scene, cls_, cfg_, data, duplicate_);
  // The class's GT boxes and tracks, as indexed: one object id per distinct instance of the scene.
  for (const auto& f : data.scenes[0].frames) gt_boxes_ += static_cast<long>(f.oids.size());
  gt_tracks_ += data.num_objects;
  // A scene with a repeated id is not given to HOTA: finish() throws for such a class anyway.
  if (clean && duplicate_.empty()) hota_.add(hota_frames(data, cfg_));
  if (data.scenes[0].empty()) return;  // no pass counts anything in it
  match_scores_.add(accumulate(data, kNaN).match_scores);
  data.scenes[0].hyp_names.clear();  // for match logs only
  for (auto& f : data.scenes[0].frames) f.gt_index.clear(), f.pred_index.clear();
  keep(std::move(data));
}

void NuClassEvaluationStream::keep(ClassData scene) {
  ++kept_;
  if (!held_ && !spill_) {
    held_ = std::make_unique<ClassData>(std::move(scene));
    return;
  }
  if (!spill_) {
    spill_ = std::make_unique<ScratchFile>(scratch_dir_);
    spill_scene(*held_, *spill_);
    held_.reset();
  }
  spill_scene(scene, *spill_);
}

NuClassResult NuClassEvaluationStream::finish() {
  NuClassResult res;
  res.name = cls_;
  const int n_thr = cfg_.num_thresholds;
  res.curve.resize(n_thr);
  for (auto& m : res.curve) set_nan(m);
  set_nan(res.best);
  res.amota = res.amotp = kNaN;
  res.gt_boxes = gt_boxes_;
  if (gt_boxes_ == 0) return res;  // the devkit reports NaN for classes without GT
  if (!duplicate_.empty()) throw Error(duplicate_);

  // Thresholds from the unthresholded pass.
  std::vector<double> thresholds(n_thr, kNaN), recall_hypo(n_thr, kNaN);
  if (match_scores_.count() > 0) {
    const double max_rec = static_cast<double>(match_scores_.count()) / static_cast<double>(gt_boxes_);
    const double step = (1.0 - cfg_.min_recall) / (n_thr - 1);
    for (int k = 0; k < n_thr; ++k) {
      double r = k == n_thr - 1 ? 1.0 : k * step + cfg_.min_recall;
      r = std::nearbyint(r * 1e12) / 1e12;  // numpy round(12)
      const double thr = r > max_rec ? kNaN : interp_score_at_recall(r, match_scores_, gt_boxes_);
      thresholds[n_thr - 1 - k] = thr;  // reversed: index 0 = recall 1.0
      recall_hypo[n_thr - 1 - k] = r;
    }
  }
  // One pass per distinct threshold (the devkit repeats the values of an equal neighbour).
  std::vector<int> pass_of(n_thr, -1);
  std::vector<double> pass_threshold;
  for (int t = 0; t < n_thr; ++t) {
    if (std::isnan(thresholds[t])) continue;
    if (t > 0 && thresholds[t] == thresholds[t - 1]) {
      pass_of[t] = pass_of[t - 1];
      continue;
    }
    pass_of[t] = static_cast<int>(pass_threshold.size());
    pass_threshold.push_back(thresholds[t]);
  }
  std::vector<PassTotals> totals(pass_threshold.size());
  if (!pass_threshold.empty()) {
    if (spill_) spill_->rewind();
    for (long s = 0; s < kept_; ++s) {
      const ClassData scene = spill_ ? unspill_scene(*spill_) : std::move(*held_);
      for (size_t k = 0; k < pass_threshold.size(); ++k) totals[k].add(accumulate(scene, pass_threshold[k]));
    }
  }
  spill_.reset();
  held_.reset();
  std::vector<NuThresholdMetrics> pass_metrics;
  for (auto& t : totals) pass_metrics.push_back(t.metrics());

  bool any = false;
  for (int t = 0; t < n_thr; ++t) {
    res.curve[t].confidence = thresholds[t];
    res.curve[t].recall_hypo = recall_hypo[t];
    if (pass_of[t] < 0) continue;
    any = true;
    res.curve[t] = pass_metrics[pass_of[t]];
    res.curve[t].confidence = thresholds[t];
    res.curve[t].recall_hypo = recall_hypo[t];
  }
  if (!any) {
    // No recall level reached: the config's worst values (counts the devkit cannot know are NaN).
    for (auto& m : res.curve) {
      m.motar = cfg_.worst_motar;
      m.mota = cfg_.worst_mota;
      m.motp = cfg_.worst_motp;
      m.recall = cfg_.worst_recall;
      m.mt = cfg_.worst_mt;
      m.ml = static_cast<double>(gt_tracks_);
      m.faf = cfg_.worst_faf;
      m.gt = static_cast<double>(gt_boxes_);
      m.tp = cfg_.worst_tp;
      m.fp = kNaN;
      m.fn = static_cast<double>(gt_boxes_);
      m.ids = kNaN;
      m.frag = kNaN;
      m.tid = cfg_.worst_tid;
      m.lgd = cfg_.worst_lgd;
    }
  }
  // Best MOTA: first index of the maximum among non-NaN values (numpy.nanargmax).
  for (int t = 0; t < n_thr; ++t) {
    if (std::isnan(res.curve[t].mota)) continue;
    if (res.best_index < 0 || res.curve[t].mota > res.curve[res.best_index].mota) res.best_index = t;
  }
  if (res.best_index >= 0) res.best = res.curve[res.best_index];
  double motar_sum = 0, motp_sum = 0;
  for (const auto& m : res.curve) {
    motar_sum += std::isnan(m.motar) ? cfg_.worst_amota : m.motar;
    motp_sum += std::isnan(m.motp) ? cfg_.worst_amotp : m.motp;
  }
  res.amota = motar_sum / n_thr;
  res.amotp = motp_sum / n_thr;
  res.hota = hota_.result();  // HOTA on all predictions of the class, similarity max(0, 1 − d / 2 m)
  return res;
}

}  // namespace nova
