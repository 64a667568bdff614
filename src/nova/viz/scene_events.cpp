#include "nova/viz/scene_events.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>

#include "nova/core/error.hpp"

namespace nova {
namespace fs = std::filesystem;
namespace {

// A KITTI camera-frame box seen from above: x right → u, z forward → v; the length axis points
// along (cos ry, −sin ry) in (x, z) (kitti_iou.cpp's footprint), i.e. heading −ry from +u.
BevBox kitti_bev(const KittiTrackingRow& r) {
  BevBox b;
  b.id = r.track_id;
  b.type = r.type;
  b.u = r.box.x;
  b.v = r.box.z;
  b.length = r.box.l;
  b.width = r.box.w;
  b.heading = -r.box.ry;
  b.score = r.score;
  return b;
}

BoxVerdict verdict_of(GtOutcome o) {
  switch (o) {
    case GtOutcome::Matched: return BoxVerdict::Matched;
    case GtOutcome::Missed: return BoxVerdict::Missed;
    case GtOutcome::Ignored: return BoxVerdict::Ignored;
  }
  return BoxVerdict::NotEvaluated;
}

BoxVerdict verdict_of(PredOutcome o) {
  switch (o) {
    case PredOutcome::Dropped: return BoxVerdict::Dropped;
    case PredOutcome::Matched: return BoxVerdict::Matched;
    case PredOutcome::MatchedIgnored:
    case PredOutcome::Ignored: return BoxVerdict::Ignored;
    case PredOutcome::FalsePositive: return BoxVerdict::FalsePositive;
  }
  return BoxVerdict::NotEvaluated;
}

std::string sequence_list(const KittiEvalData& data) {
  std::string s;
  for (const auto& q : data.sequences) {
    if (s.size() > 120) return s + ", …";
    s += (s.empty() ? "" : ", ") + q.seqmap.name;
  }
  return s;
}

std::string format_score(double score) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", score);
  return buf;
}

}  // namespace

const char* scene_event_key(SceneEventKind kind) {
  switch (kind) {
    case SceneEventKind::IdSwitch: return "ids";
    case SceneEventKind::Fragmentation: return "frag";
    case SceneEventKind::FalsePositive: return "fp";
    case SceneEventKind::Miss: return "miss";
    case SceneEventKind::ClassSwitch: return "class";
  }
  return "?";
}

std::string keep_sequences_with_results(KittiEvalData& data, const std::string& required) {
  // An unknown sequence is named against the whole seqmap, before any is dropped.
  if (!required.empty() && std::none_of(data.sequences.begin(), data.sequences.end(),
                                        [&](const KittiSequenceFiles& s) { return s.seqmap.name == required; }))
    throw Error((fs::path(data.gt_dir) / "seqmap.txt").string() + ": no sequence '" + required +
                "' (sequences: " + sequence_list(data) + ")");
  const size_t listed = data.sequences.size();
  std::string dropped;
  std::vector<KittiSequenceFiles> kept;
  for (auto& s : data.sequences) {
    if (!s.results_missing) {
      kept.push_back(std::move(s));
      continue;
    }
    if (s.seqmap.name == required)
      throw Error(s.results_path + ": no result file for sequence " + required + " (tracked sequences need OUT/<seq>.txt)");
    dropped += (dropped.empty() ? "" : ", ") + s.seqmap.name;
  }
  if (kept.empty()) throw Error(data.results_dir + ": no result file for any sequence of " + data.gt_dir + "/seqmap.txt");
  data.sequences = std::move(kept);
  // The loader's notes only name missing result files, which are now not evaluated at all.
  data.notes.clear();
  if (dropped.empty()) return "";
  return "evaluated the " + std::to_string(data.sequences.size()) + " of " + std::to_string(listed) +
         " seqmap sequences that have result files; no result file for " + dropped;
}

Scene collect_kitti_scene(const KittiEvalData& data, const KittiEvalOptions& opt, const SceneRequest& req) {
  const std::string seqmap_path = (fs::path(data.gt_dir) / "seqmap.txt").string();
  if (data.sequences.empty()) throw Error(seqmap_path + ": lists no sequences");
  size_t si = 0;
  if (!req.sequence.empty()) {
    while (si < data.sequences.size() && data.sequences[si].seqmap.name != req.sequence) ++si;
    if (si == data.sequences.size())
      throw Error(seqmap_path + ": no sequence '" + req.sequence + "' (sequences: " + sequence_list(data) + ")");
  }
  const KittiSequenceFiles& s = data.sequences[si];

  Scene scene;
  scene.protocol = "kitti";
  scene.sequence = s.seqmap.name;
  scene.frame_note = "KITTI rectified camera frame seen from above: u = x (right), v = z (forward), metres";

  // The protocol, class by class, exactly as `nova eval` runs it, with the best pass logged.
  ClearMotOptions copt;
  copt.iou_threshold = opt.iou_threshold;
  copt.summation = opt.summation;
  struct ClassRun {
    std::string cls;
    ClearMotSequence seq;  // this sequence's evaluator input (its `source` fields locate the rows)
    ClearMotMatchLog log;
    ClearMotResult result;
  };
  std::vector<ClassRun> runs;
  for (const auto& cls : kitti_eval_classes()) {
    ClassRun r;
    r.cls = cls;
    std::vector<ClearMotSequence> seqs = kitti_class_sequences(data, cls, opt);
    r.seq = seqs[si];
    r.result = ClearMotEvaluator(std::move(seqs), copt).evaluate(&r.log);
    scene.sequence_frames = std::max(scene.sequence_frames, static_cast<int>(r.seq.frames.size()));
    runs.push_back(std::move(r));
  }

  const int first = req.first_frame < 0 ? 0 : req.first_frame;
  const int last = req.last_frame < 0 ? scene.sequence_frames - 1 : req.last_frame;
  if (first > last || last >= scene.sequence_frames)
    throw Error("frames " + std::to_string(first) + ":" + std::to_string(last) + ": sequence " + s.seqmap.name +
                " has frames 0:" + std::to_string(scene.sequence_frames - 1));
  auto shown = [&](int f) { return f >= first && f <= last; };
  scene.frames.resize(last - first + 1);
  for (int f = first; f <= last; ++f) scene.frames[f - first].frame = f;

  // Every box of the sequence (DontCare regions are no boxes), remembering where each row went.
  std::vector<int> gt_slot(s.gt.size(), -1), track_slot(s.results.size(), -1);
  for (size_t k = 0; k < s.gt.size(); ++k) {
    const auto& r = s.gt[k];
    if (r.type == "dontcare" || !shown(r.frame)) continue;
    auto& boxes = scene.frames[r.frame - first].gt;
    gt_slot[k] = static_cast<int>(boxes.size());
    boxes.push_back(kitti_bev(r));
  }
  for (size_t k = 0; k < s.results.size(); ++k) {
    const auto& r = s.results[k];
    if (!shown(r.frame)) continue;
    auto& boxes = scene.frames[r.frame - first].tracks;
    track_slot[k] = static_cast<int>(boxes.size());
    boxes.push_back(kitti_bev(r));
  }

  for (const ClassRun& run : runs) {
    SceneClassSummary sum;
    sum.cls = run.cls;
    sum.threshold = run.log.threshold;
    sum.best = run.result.best;
    const auto& frame_log = run.log.frames[si];
    const int n = static_cast<int>(run.seq.frames.size());
    for (int f = first; f <= std::min(last, n - 1); ++f) {
      const ClearMotFrame& fr = run.seq.frames[f];
      const ClearMotFrameMatches& m = frame_log[f];
      SceneFrame& sf = scene.frames[f - first];
      for (size_t i = 0; i < fr.gt.size(); ++i) {
        BevBox& b = sf.gt[gt_slot[fr.gt[i].source]];
        b.verdict = verdict_of(m.gt[i]);
        if (m.gt_pred[i] >= 0) b.partner = fr.preds[m.gt_pred[i]].track_id;
        if (m.gt[i] != GtOutcome::Missed) continue;
        ++sum.fn;
        scene.events.push_back({SceneEventKind::Miss, f, run.cls, b.id, -1, -1, b.u, b.v,
                                "miss: GT " + std::to_string(b.id) + " (" + b.type + ")"});
      }
      for (size_t k = 0; k < fr.preds.size(); ++k) {
        BevBox& b = sf.tracks[track_slot[fr.preds[k].source]];
        b.verdict = verdict_of(m.pred[k]);
        if (m.pred[k] != PredOutcome::FalsePositive) continue;
        ++sum.fp;
        scene.events.push_back({SceneEventKind::FalsePositive, f, run.cls, -1, b.id, -1, b.u, b.v,
                                "false positive: track " + std::to_string(b.id) + " (" + b.type + ", score " +
                                    format_score(b.score) + ")"});
      }
      for (size_t i = 0; i < fr.gt.size(); ++i)
        if (m.gt_pred[i] >= 0) sf.tracks[track_slot[fr.preds[m.gt_pred[i]].source]].partner = fr.gt[i].track_id;
    }
    for (const TrajectoryEvent& e : run.log.events[si]) {
      if (!shown(e.frame)) continue;
      const ClearMotFrame& fr = run.seq.frames[e.frame];
      double u = 0, v = 0;
      for (const auto& g : fr.gt)
        if (g.track_id == e.gt_track_id) {
          const BevBox& b = scene.frames[e.frame - first].gt[gt_slot[g.source]];
          u = b.u, v = b.v;
          break;
        }
      const std::string gt = "GT " + std::to_string(e.gt_track_id) + " (" + run.cls + ")";
      if (e.kind == TrajectoryEventKind::IdSwitch) {
        ++sum.ids;
        scene.events.push_back({SceneEventKind::IdSwitch, e.frame, run.cls, e.gt_track_id, e.track_id,
                                e.previous_track_id, u, v,
                                "ID switch: " + gt + " track " + std::to_string(e.previous_track_id) + " -> " +
                                    std::to_string(e.track_id)});
      } else {
        ++sum.frag;
        scene.events.push_back({SceneEventKind::Fragmentation, e.frame, run.cls, e.gt_track_id, e.track_id,
                                e.previous_track_id, u, v,
                                "fragmentation: " + gt + " tracked again by " + std::to_string(e.track_id) +
                                    (e.previous_track_id < 0 ? " after a miss"
                                                             : " (was " + std::to_string(e.previous_track_id) + ")")});
      }
    }
    scene.classes.push_back(std::move(sum));
  }

  // Class switches come from the results themselves: KITTI evaluates each class on its own, so a
  // track whose type changes leaves one class's evaluation and enters another's there.
  std::map<int, const KittiTrackingRow*> last_row;
  std::vector<const KittiTrackingRow*> rows;
  for (const auto& r : s.results) rows.push_back(&r);
  std::stable_sort(rows.begin(), rows.end(), [](const KittiTrackingRow* a, const KittiTrackingRow* b) { return a->frame < b->frame; });
  for (const auto* r : rows) {
    auto [it, fresh] = last_row.emplace(r->track_id, r);
    if (fresh) continue;
    const KittiTrackingRow* prev = it->second;
    it->second = r;
    if (prev->type == r->type || !shown(r->frame)) continue;
    scene.events.push_back({SceneEventKind::ClassSwitch, r->frame, r->type, -1, r->track_id, -1, r->box.x, r->box.z,
                            "class switch: track " + std::to_string(r->track_id) + " " + prev->type + " -> " + r->type});
  }

  std::stable_sort(scene.events.begin(), scene.events.end(), [](const SceneEvent& a, const SceneEvent& b) {
    if (a.frame != b.frame) return a.frame < b.frame;
    return a.kind < b.kind;
  });
  return scene;
}

}  // namespace nova
