#include "nova/eval/clear_mot_lidar.hpp"

#include <algorithm>
#include <cstdio>
#include <map>
#include <set>

#include "nova/core/error.hpp"
#include "nova/core/iou.hpp"
#include "nova/eval/clear_mot_hota.hpp"
#include "nova/eval/clear_mot_report.hpp"

namespace nova {

ClearMotSequence lidar_class_sequence(const Sequence& g, const SequenceResult* res, const std::string& cls) {
  ClearMotSequence seq;
  seq.name = g.name;
  const int n_frames = static_cast<int>(std::max(g.gt.size(), static_cast<size_t>(std::max(0, g.num_frames))));
  seq.far_frames = n_frames;
  seq.frames.resize(n_frames);
  for (int f = 0; f < n_frames; ++f) {
    ClearMotFrame& fr = seq.frames[f];
    std::vector<const GtObject*> gts;
    if (static_cast<size_t>(f) < g.gt.size())
      for (const auto& o : g.gt[f])
        if (o.track_id >= 0 && o.label == cls) gts.push_back(&o);
    std::vector<const TrackedObject*> preds;
    if (res && static_cast<size_t>(f) < res->frames.size()) {
      std::set<int> ids;
      for (const auto& t : res->frames[f]) {
        if (t.det.label != cls) continue;
        if (!ids.insert(t.track_id).second)
          throw Error("results " + g.name + ": frame " + std::to_string(f) + ": track id " +
                      std::to_string(t.track_id) + " occurs twice (class " + cls + ")");
        preds.push_back(&t);
      }
    }
    // source: the box's index in its frame's list (g.gt[f], res->frames[f]).
    for (const auto* o : gts) fr.gt.push_back({o->track_id, false, static_cast<long>(o - g.gt[f].data())});
    for (const auto* t : preds) fr.preds.push_back({t->track_id, t->det.score, false, static_cast<long>(t - res->frames[f].data())});
    fr.iou.resize(gts.size() * preds.size());
    for (size_t i = 0; i < gts.size(); ++i)
      for (size_t k = 0; k < preds.size(); ++k) fr.iou[i * preds.size() + k] = iou_3d(gts[i]->box, preds[k]->det.box);
  }
  if (res)
    for (size_t f = n_frames; f < res->frames.size(); ++f)
      for (const auto& t : res->frames[f])
        if (t.det.label == cls) seq.unevaluated.push_back({t.track_id, t.det.score, false});
  return seq;
}

std::vector<ClearMotSequence> lidar_class_sequences(const std::vector<Sequence>& gt,
                                                    const std::vector<SequenceResult>& results,
                                                    const std::string& cls) {
  std::map<std::string, const SequenceResult*> by_name;
  for (const auto& r : results) by_name[r.name] = &r;
  std::vector<ClearMotSequence> out;
  for (const auto& g : gt) {
    const auto it = by_name.find(g.name);
    out.push_back(lidar_class_sequence(g, it == by_name.end() ? nullptr : it->second, cls));
  }
  return out;
}

namespace {
ClearMotOptions clear_mot_options(const LidarEvalOptions& opt) {
  ClearMotOptions copt;
  copt.iou_threshold = opt.iou_threshold;
  copt.summation = opt.summation;
  return copt;
}
}  // namespace

LidarEvalStream::LidarEvalStream(const std::vector<std::string>& classes, const LidarEvalOptions& opt,
                                 const std::string& scratch_dir)
    : classes_(classes) {
  for (const auto& cls : classes_)
    streams_.push_back(std::make_unique<ClassEvaluationStream>(cls, clear_mot_options(opt), opt.hota, opt.per_sequence, scratch_dir));
}

LidarEvalStream::~LidarEvalStream() = default;

void LidarEvalStream::add(const Sequence& gt, const SequenceResult* result) {
  for (size_t c = 0; c < classes_.size(); ++c) streams_[c]->add(lidar_class_sequence(gt, result, classes_[c]));
}

std::vector<LidarClassEvaluation> LidarEvalStream::finish() {
  std::vector<LidarClassEvaluation> out;
  for (auto& s : streams_) out.push_back(s->finish());
  return out;
}

std::vector<LidarClassEvaluation> evaluate_lidar_protocol(const std::vector<Sequence>& gt,
                                                          const std::vector<SequenceResult>& results,
                                                          const std::vector<std::string>& classes,
                                                          const LidarEvalOptions& opt) {
  std::map<std::string, const SequenceResult*> by_name;
  for (const auto& r : results) by_name[r.name] = &r;
  LidarEvalStream stream(classes, opt);
  for (const auto& g : gt) {
    const auto it = by_name.find(g.name);
    stream.add(g, it == by_name.end() ? nullptr : it->second);
  }
  return stream.finish();
}

EvalReport lidar_protocol_report(const std::string& protocol, const std::vector<std::string>& sequence_names,
                                 const std::vector<LidarClassEvaluation>& evs, const ClassSplit& split,
                                 const LidarEvalOptions& opt) {
  EvalReport rep;
  rep.protocol = protocol;
  char buf[64];
  std::snprintf(buf, sizeof buf, "%g", opt.iou_threshold);
  rep.settings = {{"iou_threshold", buf},
                  {"matching", "3D IoU (LiDAR frame), Hungarian per frame"},
                  {"ignore_rules", "none"},
                  {"recall_levels", "40"},
                  {"sequences", std::to_string(sequence_names.size())}};
  // A class with neither ground truth nor predictions has nothing to score: left out of the
  // rows and aggregates instead of adding zeros.
  auto absent = [](const LidarClassEvaluation& ev) {
    return ev.num_predictions == 0 && ev.result.best.n_gt + ev.result.best.n_igt == 0;
  };
  for (const auto& ev : evs) {
    if (absent(ev)) {
      rep.notes.push_back(ev.cls + ": neither ground truth nor predictions (left out)");
      continue;
    }
    rep.classes.push_back(clear_mot_row(ev.cls, ev.result, opt.hota ? &ev.hota : nullptr));
    rep.curves.push_back(clear_mot_curve(ev.cls, ev.result));
    if (ev.num_predictions == 0) rep.notes.push_back(ev.cls + ": no predictions");
  }
  rep.aggregates = split_aggregates(rep.classes, split);
  for (size_t si = 0; si < sequence_names.size(); ++si) {
    SequenceRows sr;
    sr.sequence = sequence_names[si];
    for (const auto& ev : evs)
      if (!absent(ev) && si < ev.per_sequence.size())
        sr.rows.push_back(clear_mot_row(ev.cls, ev.per_sequence[si],
                                        si < ev.per_sequence_hota.size() ? &ev.per_sequence_hota[si] : nullptr));
    if (!sr.rows.empty()) rep.sequences.push_back(std::move(sr));
  }
  return rep;
}

}  // namespace nova
