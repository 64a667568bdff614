#include "nova/viz/scene_events.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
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

namespace {

// One class's protocol run, with the best-MOTA pass logged.
struct ClassRun {
  std::string cls;
  ClearMotSequence seq;  // the shown sequence's evaluator input (its `source` fields locate the boxes)
  ClearMotMatchLog log;
  ClearMotResult result;
};

ClassRun run_class(const std::string& cls, std::vector<ClearMotSequence> seqs, size_t si, const ClearMotOptions& copt) {
  ClassRun r;
  r.cls = cls;
  r.seq = seqs[si];
  r.result = ClearMotEvaluator(std::move(seqs), copt).evaluate(&r.log);
  return r;
}

}  // namespace

std::pair<int, int> select_scene_frames(Scene& scene, const SceneRequest& req) {
  const int first = req.first_frame < 0 ? 0 : req.first_frame;
  const int last = req.last_frame < 0 ? scene.sequence_frames - 1 : req.last_frame;
  if (first > last || last >= scene.sequence_frames)
    throw Error("frames " + std::to_string(first) + ":" + std::to_string(last) + ": sequence " + scene.sequence +
                " has frames 0:" + std::to_string(scene.sequence_frames - 1));
  scene.frames.resize(last - first + 1);
  for (int f = first; f <= last; ++f) scene.frames[f - first].frame = f;
  return {first, last};
}

namespace {

// Verdicts, partners and events of one class run on the shown frames. gt_box(f, source) and
// track_box(f, source) give the scene's box for an evaluator box of frame f.
template <class GtBox, class TrackBox>
void add_class_run(Scene& scene, const ClassRun& run, size_t si, int first, int last, GtBox gt_box, TrackBox track_box) {
  SceneClassSummary sum;
  sum.cls = run.cls;
  sum.threshold = run.log.threshold;
  sum.best = run.result.best;
  const auto& frame_log = run.log.frames[si];
  const int n = static_cast<int>(run.seq.frames.size());
  for (int f = first; f <= std::min(last, n - 1); ++f) {
    const ClearMotFrame& fr = run.seq.frames[f];
    const ClearMotFrameMatches& m = frame_log[f];
    for (size_t i = 0; i < fr.gt.size(); ++i) {
      BevBox& b = gt_box(f, fr.gt[i].source);
      b.verdict = verdict_of(m.gt[i]);
      if (m.gt_pred[i] >= 0) {
        b.partner = fr.preds[m.gt_pred[i]].track_id;
        track_box(f, fr.preds[m.gt_pred[i]].source).partner = fr.gt[i].track_id;
      }
      if (m.gt[i] != GtOutcome::Missed) continue;
      ++sum.fn;
      scene.events.push_back({SceneEventKind::Miss, f, run.cls, b.id, -1, -1, b.u, b.v,
                              "miss: GT " + std::to_string(b.id) + " (" + b.type + ")"});
    }
    for (size_t k = 0; k < fr.preds.size(); ++k) {
      BevBox& b = track_box(f, fr.preds[k].source);
      b.verdict = verdict_of(m.pred[k]);
      if (m.pred[k] != PredOutcome::FalsePositive) continue;
      ++sum.fp;
      scene.events.push_back({SceneEventKind::FalsePositive, f, run.cls, -1, b.id, -1, b.u, b.v,
                              "false positive: track " + std::to_string(b.id) + " (" + b.type + ", score " +
                                  format_score(b.score) + ")"});
    }
  }
  for (const TrajectoryEvent& e : run.log.events[si]) {
    if (e.frame < first || e.frame > last) continue;
    double u = 0, v = 0;
    for (const auto& g : run.seq.frames[e.frame].gt)
      if (g.track_id == e.gt_track_id) {
        const BevBox& b = gt_box(e.frame, g.source);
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

}  // namespace

void add_class_switches(Scene& scene, std::vector<TrackAppearance> rows, int first, int last) {
  std::stable_sort(rows.begin(), rows.end(), [](const TrackAppearance& a, const TrackAppearance& b) { return a.frame < b.frame; });
  std::map<int, std::string> last_type;
  for (const auto& r : rows) {
    auto [it, fresh] = last_type.emplace(r.id, r.type);
    if (fresh) continue;
    const std::string prev = it->second;
    it->second = r.type;
    if (prev == r.type || r.frame < first || r.frame > last) continue;
    scene.events.push_back({SceneEventKind::ClassSwitch, r.frame, r.type, -1, r.id, -1, r.u, r.v,
                            "class switch: track " + std::to_string(r.id) + " " + prev + " -> " + r.type});
  }
}

void sort_scene_events(Scene& scene) {
  std::stable_sort(scene.events.begin(), scene.events.end(), [](const SceneEvent& a, const SceneEvent& b) {
    if (a.frame != b.frame) return a.frame < b.frame;
    return a.kind < b.kind;
  });
}

namespace {

ClearMotOptions clear_mot_options(double iou_threshold, ScoreSummation summation) {
  ClearMotOptions copt;
  copt.iou_threshold = iou_threshold;
  copt.summation = summation;
  return copt;
}

// A LiDAR-frame box seen from above: x forward → v, y left → −u; yaw about +z from +x.
BevBox lidar_bev(int id, const std::string& type, const Box3D& box, double score) {
  BevBox b;
  b.id = id;
  b.type = type;
  b.u = -box.y;
  b.v = box.x;
  b.length = box.l;
  b.width = box.w;
  b.heading = box.yaw + M_PI / 2;
  b.score = score;
  return b;
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

}  // namespace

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

  // The protocol, class by class, exactly as `nova eval` runs it.
  const ClearMotOptions copt = clear_mot_options(opt.iou_threshold, opt.summation);
  std::vector<ClassRun> runs;
  for (const auto& cls : kitti_eval_classes()) {
    runs.push_back(run_class(cls, kitti_class_sequences(data, cls, opt), si, copt));
    scene.sequence_frames = std::max(scene.sequence_frames, static_cast<int>(runs.back().seq.frames.size()));
  }
  const auto [first, last] = select_scene_frames(scene, req);
  auto shown = [&](int f) { return f >= first && f <= last; };

  // Every box of the sequence (DontCare regions are no boxes), remembering where each row went.
  std::vector<int> gt_slot(s.gt.size(), -1), track_slot(s.results.size(), -1);
  for (size_t k = 0; k < s.gt.size(); ++k) {
    const auto& r = s.gt[k];
    if (r.type == "dontcare" || !shown(r.frame)) continue;
    auto& boxes = scene.frames[r.frame - first].gt;
    gt_slot[k] = static_cast<int>(boxes.size());
    boxes.push_back(kitti_bev(r));
  }
  std::vector<TrackAppearance> appearances;
  for (size_t k = 0; k < s.results.size(); ++k) {
    const auto& r = s.results[k];
    appearances.push_back({r.frame, r.track_id, r.type, r.box.x, r.box.z});
    if (!shown(r.frame)) continue;
    auto& boxes = scene.frames[r.frame - first].tracks;
    track_slot[k] = static_cast<int>(boxes.size());
    boxes.push_back(kitti_bev(r));
  }
  for (const ClassRun& run : runs)
    add_class_run(
        scene, run, si, first, last,
        [&](int f, long source) -> BevBox& { return scene.frames[f - first].gt[gt_slot[source]]; },
        [&](int f, long source) -> BevBox& { return scene.frames[f - first].tracks[track_slot[source]]; });
  add_class_switches(scene, std::move(appearances), first, last);
  sort_scene_events(scene);
  return scene;
}

Scene collect_lidar_scene(const std::string& protocol, const std::string& where, const std::vector<Sequence>& gt,
                          const std::vector<SequenceResult>& results, const std::vector<std::string>& classes,
                          const LidarEvalOptions& opt, const SceneRequest& req) {
  if (gt.empty()) throw Error(where + ": lists no sequences");
  size_t si = 0;
  if (!req.sequence.empty()) {
    while (si < gt.size() && gt[si].name != req.sequence) ++si;
    if (si == gt.size()) {
      std::string names;
      for (const auto& g : gt) names += (names.empty() ? "" : ", ") + g.name;
      if (names.size() > 120) names = names.substr(0, 120) + ", …";
      throw Error(where + ": no sequence '" + req.sequence + "' (sequences: " + names + ")");
    }
  }
  const Sequence& g = gt[si];
  const SequenceResult* res = nullptr;
  for (const auto& r : results)
    if (r.name == g.name) res = &r;

  Scene scene;
  scene.protocol = protocol;
  scene.sequence = g.name;
  scene.frame_note = "LiDAR frame seen from above: u = -y (right), v = x (forward), metres; frames by index";
  const ClearMotOptions copt = clear_mot_options(opt.iou_threshold, opt.summation);
  std::vector<ClassRun> runs;
  for (const auto& cls : classes) {
    runs.push_back(run_class(cls, lidar_class_sequences(gt, results, cls), si, copt));
    scene.sequence_frames = std::max(scene.sequence_frames, static_cast<int>(runs.back().seq.frames.size()));
  }
  const auto [first, last] = select_scene_frames(scene, req);

  // Every object of a shown frame, in its frame's order: the evaluator's `source` is that index.
  std::vector<TrackAppearance> appearances;
  for (int f = first; f <= last; ++f) {
    SceneFrame& sf = scene.frames[f - first];
    if (static_cast<size_t>(f) < g.gt.size())
      for (const auto& o : g.gt[f]) sf.gt.push_back(lidar_bev(o.track_id, o.label.empty() ? lower(o.type) : o.label, o.box, 0));
  }
  if (res)
    for (size_t f = 0; f < res->frames.size(); ++f)
      for (const auto& t : res->frames[f]) {
        const BevBox b = lidar_bev(t.track_id, t.det.label, t.det.box, t.det.score);
        appearances.push_back({static_cast<int>(f), t.track_id, t.det.label, b.u, b.v});
        if (static_cast<int>(f) >= first && static_cast<int>(f) <= last) scene.frames[f - first].tracks.push_back(b);
      }
  for (const ClassRun& run : runs)
    add_class_run(
        scene, run, si, first, last, [&](int f, long source) -> BevBox& { return scene.frames[f - first].gt[source]; },
        [&](int f, long source) -> BevBox& { return scene.frames[f - first].tracks[source]; });
  add_class_switches(scene, std::move(appearances), first, last);
  sort_scene_events(scene);
  return scene;
}

}  // namespace nova
