#include "nova/eval/nuscenes_protocol.hpp"

#include <cmath>
#include <filesystem>
#include <limits>
#include <set>
#include <unordered_map>
#include <unordered_set>

#include "nova/core/error.hpp"
#include "nova/data/nuscenes_box.hpp"
#include "nova/data/nuscenes_db.hpp"
#include "nova/data/nuscenes_format.hpp"
#include "nova/data/nuscenes_results.hpp"
#include "nova/eval/nuscenes_class_stream.hpp"
#include "nova/eval/nuscenes_eval_scenes.hpp"
#include "nova/eval/nuscenes_splits.hpp"

namespace nova {
namespace fs = std::filesystem;

std::vector<NuTrackingScene> load_nuscenes_tracking_scenes(const NuScenesEvalOptions& o, const NuScenesTrackingConfig& cfg,
                                                           NuScenesEvalResult* info) {
  const NuScenesEvalScenes source(o, cfg);
  NuScenesEvalResult local;
  NuScenesEvalResult& res = info ? *info : local;
  std::vector<NuTrackingScene> out;
  for (std::size_t i = 0; i < source.size(); ++i) out.push_back(source.scene(i, res));
  return out;
}

NuScenesEvalResult evaluate_nuscenes(const NuScenesEvalOptions& o, const NuScenesTrackingConfig& cfg) {
  NuScenesEvalResult res;
  const NuScenesEvalScenes source(o, cfg);
  // Scene by scene: each scene is handed to every class's stream (and, for the breakdown,
  // evaluated on its own), then dropped.
  std::vector<NuClassEvaluationStream> classes;
  for (const auto& name : nuscenes_tracking_names()) classes.emplace_back(name, cfg);
  for (std::size_t i = 0; i < source.size(); ++i) {
    const NuTrackingScene scene = source.scene(i, res);
    for (auto& c : classes) c.add(scene);
    if (!o.per_scene) continue;
    std::vector<NuClassResult> rows;
    for (const auto& name : nuscenes_tracking_names()) {
      NuClassResult c = evaluate_tracking_class({scene}, name, cfg);
      if (c.gt_boxes == 0) continue;
      // A breakdown row shows the best pass, AMOTA/AMOTP and the HOTA means: the rest is dropped.
      c.curve = {};
      c.hota.hota_per_alpha = c.hota.tp_per_alpha = c.hota.fn_per_alpha = c.hota.fp_per_alpha = {};
      rows.push_back(std::move(c));
    }
    res.per_scene.emplace_back(scene.name, std::move(rows));
  }
  for (auto& c : classes) res.classes.push_back(c.finish());
  return res;
}

namespace {

MetricRow class_row(const NuClassResult& c) {
  const NuThresholdMetrics& b = c.best;
  MetricRow r;
  r.name = c.name;
  auto add = [&](const char* n, double v, MetricKind k) { r.metrics.push_back({n, v, k}); };
  // The devkit's label_metrics order (TRACKING_METRICS); "gt" is averaged over classes there.
  add("AMOTA", c.amota, MetricKind::Ratio);
  add("AMOTP", c.amotp, MetricKind::Value);
  add("RECALL", b.recall, MetricKind::Ratio);
  add("MOTAR", b.motar, MetricKind::Ratio);
  add("GT", b.gt, MetricKind::Value);
  add("MOTA", b.mota, MetricKind::Ratio);
  add("MOTP", b.motp, MetricKind::Value);
  add("MT", b.mt, MetricKind::Count);
  add("ML", b.ml, MetricKind::Count);
  add("FAF", b.faf, MetricKind::Value);
  add("TP", b.tp, MetricKind::Count);
  add("FP", b.fp, MetricKind::Count);
  add("FN", b.fn, MetricKind::Count);
  add("IDS", b.ids, MetricKind::Count);
  add("FRAG", b.frag, MetricKind::Count);
  add("TID", b.tid, MetricKind::Value);
  add("LGD", b.lgd, MetricKind::Value);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const bool has = c.gt_boxes > 0;
  add("HOTA", has ? c.hota.hota : nan, MetricKind::Ratio);
  add("DetA", has ? c.hota.deta : nan, MetricKind::Ratio);
  add("AssA", has ? c.hota.assa : nan, MetricKind::Ratio);
  add("LocA", has ? c.hota.loca : nan, MetricKind::Ratio);
  return r;
}

}  // namespace

EvalReport nuscenes_report(const NuScenesEvalResult& result, const ClassSplit& split) {
  EvalReport rep;
  rep.protocol = "nuscenes";
  rep.settings = {{"config", "tracking_nips_2019"},
                  {"dist_th_tp", "2.0 m (BEV centre distance)"},
                  {"recall_levels", "linspace(0.1, 1, 40)"},
                  {"hota_similarity", "max(0, 1 - d / 2 m)"},
                  {"scenes", std::to_string(result.scene_names.size())},
                  {"samples", std::to_string(result.num_samples)}};
  for (const auto& c : result.classes) rep.classes.push_back(class_row(c));
  rep.aggregates = split_aggregates(rep.classes, split);
  for (const auto& [scene, rows] : result.per_scene) {
    SequenceRows sr;
    sr.sequence = scene;
    for (const auto& c : rows) sr.rows.push_back(class_row(c));
    rep.sequences.push_back(std::move(sr));
  }
  for (const auto& c : result.classes) {
    if (c.gt_boxes == 0) continue;
    MetricCurve curve;
    curve.row = c.name;
    curve.x_name = "recall";
    std::vector<double> motar, mota, motp;
    for (auto it = c.curve.rbegin(); it != c.curve.rend(); ++it) {  // ascending recall
      curve.x.push_back(it->recall_hypo);
      motar.push_back(it->motar);
      mota.push_back(it->mota);
      motp.push_back(it->motp);
    }
    curve.series = {{"MOTAR", motar}, {"MOTA", mota}, {"MOTP", motp}};
    rep.curves.push_back(std::move(curve));
  }
  const auto& g = result.gt_counts;
  const auto& p = result.pred_counts;
  rep.notes.push_back("GT boxes: " + std::to_string(g.total) + " → distance " + std::to_string(g.after_distance) +
                      " → points " + std::to_string(g.after_points) + " → bike racks " + std::to_string(g.after_bike_racks));
  rep.notes.push_back("predicted boxes: " + std::to_string(p.total) + " → distance " + std::to_string(p.after_distance) +
                      " → bike racks " + std::to_string(p.after_bike_racks));
  if (p.total == 0) rep.notes.push_back("the submission holds no box: every class with GT scores its worst values");
  return rep;
}

}  // namespace nova
