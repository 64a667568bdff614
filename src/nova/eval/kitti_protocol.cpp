#include "nova/eval/kitti_protocol.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <optional>
#include <set>

#include "nova/core/error.hpp"
#include "nova/core/parse.hpp"
#include "nova/eval/clear_mot_hota.hpp"
#include "nova/eval/clear_mot_report.hpp"

namespace nova {
namespace fs = std::filesystem;
namespace {

// The reference loads a row for a class when one of these strings occurs in its lower-case type.
std::vector<std::string> loaded_type_substrings(const std::string& cls) {
  std::vector<std::string> s;
  if (cls.find("car") != std::string::npos) s = {"car", "van"};
  else if (cls.find("pedestrian") != std::string::npos) s = {"pedestrian", "person_sitting"};
  else s = {cls};
  s.push_back("dontcare");
  return s;
}

bool loaded_for(const std::string& type, const std::vector<std::string>& substrings) {
  for (const auto& s : substrings)
    if (type.find(s) != std::string::npos) return true;
  return false;
}

// Neighbouring classes: counted as neither hit nor miss for the class under evaluation.
bool neighbouring_class(const std::string& cls, const std::string& type) {
  return (cls == "car" && type == "van") || (cls == "pedestrian" && type == "person_sitting");
}

// Intersection over the prediction's own 2D area (the reference's boxoverlap(..., "a")).
double overlap_of_prediction(const Box2D& a, const Box2D& dc) {
  const double x1 = std::max(a.x1, dc.x1), y1 = std::max(a.y1, dc.y1);
  const double x2 = std::min(a.x2, dc.x2), y2 = std::min(a.y2, dc.y2);
  const double w = x2 - x1, h = y2 - y1;
  if (w <= 0.0 || h <= 0.0) return 0.0;
  return (w * h) / ((a.x2 - a.x1) * (a.y2 - a.y1));
}

// The reference's frame list: seqmap length, grown by max(500, frame − length) for later rows.
int reference_length(int initial, const std::vector<const KittiTrackingRow*>& rows) {
  int len = initial;
  for (const auto* r : rows) {
    if (r->frame >= len) len += std::max(500, r->frame - len);
    if (r->frame >= len) len = r->frame + 1;  // where the reference would crash instead
  }
  return len;
}

long seqmap_line(const std::string& seqmap_path, const std::string& name) {
  const auto lines = read_lines(seqmap_path);
  for (size_t i = 0; i < lines.size(); ++i) {
    const auto f = split_fields(lines[i], " \t", true);
    if (!f.empty() && f[0] == name) return static_cast<long>(i + 1);
  }
  return 0;
}

ClearMotOptions clear_mot_options(const KittiEvalOptions& opt, ScoreSummation summation) {
  ClearMotOptions copt;
  copt.iou_threshold = opt.iou_threshold;
  copt.summation = summation;
  return copt;
}

ScoreSummation other_summation(ScoreSummation m) {
  return m == ScoreSummation::Sequential ? ScoreSummation::Compensated : ScoreSummation::Sequential;
}

// The note for one class when the other summation would move a headline number by > 1e-6.
std::optional<std::string> summation_note(const std::string& cls, const ClearMotResult& cur, const ClearMotResult& alt,
                                          const KittiEvalOptions& opt) {
  auto mode = [](ScoreSummation m) {
    return m == ScoreSummation::Sequential ? "sequential sum, Python <= 3.11" : "compensated sum, Python >= 3.12";
  };
  const double d = std::max({std::abs(alt.samota - cur.samota), std::abs(alt.amota - cur.amota),
                             std::abs(alt.amotp - cur.amotp), std::abs(alt.best.mota - cur.best.mota)});
  if (d <= 1e-6) return std::nullopt;
  char buf[400];
  std::snprintf(buf, sizeof buf,
                "%s: sAMOTA %.2f / AMOTA %.2f / MOTA %.2f (%s) vs %.2f / %.2f / %.2f (%s): AB3DMOT's own result "
                "depends on the Python running it (--score-sum); exact track means (nova track's "
                "tracker.output_score: track_mean) make both agree",
                kitti_class_display_name(cls).c_str(), 100 * cur.samota, 100 * cur.amota, 100 * cur.best.mota,
                mode(opt.summation), 100 * alt.samota, 100 * alt.amota, 100 * alt.best.mota,
                mode(other_summation(opt.summation)));
  return std::string(buf);
}

}  // namespace

const std::vector<std::string>& kitti_eval_classes() {
  static const std::vector<std::string> c = {"car", "pedestrian", "cyclist"};
  return c;
}

std::string kitti_class_display_name(const std::string& cls) { return kitti_type_name(cls); }

void check_kitti_eval_folders(const std::string& gt_dir, const std::string& results_dir) {
  if (!fs::is_directory(gt_dir)) throw Error(gt_dir + ": ground-truth folder not found");
  if (!fs::is_directory(results_dir)) throw Error(results_dir + ": results folder not found");
  const std::string seqmap_path = (fs::path(gt_dir) / "seqmap.txt").string();
  if (!fs::exists(seqmap_path)) throw Error(seqmap_path + ": missing file (the seqmap lists the sequences)");
}

KittiSequenceFiles read_kitti_eval_sequence(const std::string& gt_dir, const std::string& results_dir,
                                            const SeqmapEntry& e, std::vector<std::string>& notes) {
  const std::string seqmap_path = (fs::path(gt_dir) / "seqmap.txt").string();
  KittiSequenceFiles s;
  s.seqmap = e;
  if (e.num_frames < e.start_frame)
    throw error_at(seqmap_path, seqmap_line(seqmap_path, e.name), "end frame before start frame");
  s.gt_path = (fs::path(gt_dir) / "label_02" / (e.name + ".txt")).string();
  s.results_path = (fs::path(results_dir) / (e.name + ".txt")).string();
  if (!fs::exists(s.gt_path))
    throw error_at(seqmap_path, seqmap_line(seqmap_path, e.name), "sequence " + e.name + ": missing file " + s.gt_path);
  s.gt = read_kitti_tracking_file(s.gt_path, KittiFileKind::GroundTruth);
  if (fs::exists(s.results_path)) {
    s.results = read_kitti_tracking_file(s.results_path, KittiFileKind::Results);
  } else {
    s.results_missing = true;
    notes.push_back("sequence " + e.name + ": no result file " + s.results_path +
                    " (evaluated as a sequence without predictions; AB3DMOT's evaluator would refuse the class)");
  }
  return s;
}

KittiEvalData load_kitti_eval_data(const std::string& gt_dir, const std::string& results_dir) {
  KittiEvalData data;
  data.gt_dir = gt_dir;
  data.results_dir = results_dir;
  check_kitti_eval_folders(gt_dir, results_dir);
  for (const auto& e : read_seqmap((fs::path(gt_dir) / "seqmap.txt").string()))
    data.sequences.push_back(read_kitti_eval_sequence(gt_dir, results_dir, e, data.notes));
  return data;
}

ClearMotSequence kitti_class_sequence(const KittiSequenceFiles& s, const std::string& cls, const KittiEvalOptions& opt) {
  const auto substrings = loaded_type_substrings(cls);
  std::vector<const KittiTrackingRow*> gt_rows, pred_rows;
  for (const auto& r : s.gt)
    if (loaded_for(r.type, substrings)) gt_rows.push_back(&r);
  for (const auto& r : s.results)
    if (loaded_for(r.type, substrings)) pred_rows.push_back(&r);

  // A track id may occur once per frame (the reference refuses the file otherwise).
  std::map<std::pair<int, int>, long> seen;
  for (const auto* r : pred_rows) {
    auto [it, fresh] = seen.emplace(std::make_pair(r->frame, r->track_id), r->line);
    if (!fresh)
      throw error_at(s.results_path, r->line,
                     "track id " + std::to_string(r->track_id) + " occurs twice in frame " +
                         std::to_string(r->frame) + " (also line " + std::to_string(it->second) + ")");
  }

  const int n_frames = reference_length(s.reference_frames(), gt_rows);
  std::vector<std::vector<const KittiTrackingRow*>> gt_by_frame(n_frames), dc_by_frame(n_frames),
      pred_by_frame(n_frames);
  for (const auto* r : gt_rows) (r->type == "dontcare" ? dc_by_frame : gt_by_frame)[r->frame].push_back(r);
  std::vector<const KittiTrackingRow*> beyond;
  for (const auto* r : pred_rows) {
    if (r->frame < n_frames) pred_by_frame[r->frame].push_back(r);
    else beyond.push_back(r);
  }
  std::stable_sort(beyond.begin(), beyond.end(),
                   [](const KittiTrackingRow* a, const KittiTrackingRow* b) { return a->frame < b->frame; });

  ClearMotSequence seq;
  seq.name = s.seqmap.name;
  seq.far_frames = s.reference_frames();
  seq.frames.resize(n_frames);
  for (int f = 0; f < n_frames; ++f) {
    ClearMotFrame& fr = seq.frames[f];
    const auto& g = gt_by_frame[f];
    const auto& t = pred_by_frame[f];
    for (const auto* r : g) {
      const bool ignored = r->occlusion > opt.max_occlusion || r->truncation > opt.max_truncation ||
                           neighbouring_class(cls, r->type);
      fr.gt.push_back({r->track_id, ignored, static_cast<long>(r - s.gt.data())});
    }
    for (const auto* r : t) {
      bool ignorable = neighbouring_class(cls, r->type) || std::abs(r->box2d.y1 - r->box2d.y2) <= opt.min_height;
      for (const auto* d : dc_by_frame[f]) {
        if (ignorable) break;
        ignorable = overlap_of_prediction(r->box2d, d->box2d) > 0.5;
      }
      fr.preds.push_back({r->track_id, r->score, ignorable, static_cast<long>(r - s.results.data())});
    }
    fr.iou.resize(g.size() * t.size());
    for (size_t i = 0; i < g.size(); ++i)
      for (size_t k = 0; k < t.size(); ++k) fr.iou[i * t.size() + k] = kitti_camera_iou_3d(g[i]->box, t[k]->box);
  }
  for (const auto* r : beyond) seq.unevaluated.push_back({r->track_id, r->score, false});
  return seq;
}

std::vector<ClearMotSequence> kitti_class_sequences(const KittiEvalData& data, const std::string& cls,
                                                    const KittiEvalOptions& opt, int only_sequence) {
  std::vector<ClearMotSequence> out;
  for (size_t si = 0; si < data.sequences.size(); ++si) {
    if (only_sequence >= 0 && static_cast<size_t>(only_sequence) != si) continue;
    out.push_back(kitti_class_sequence(data.sequences[si], cls, opt));
  }
  return out;
}

std::vector<KittiClassEvaluation> evaluate_kitti(const KittiEvalData& data, const KittiEvalOptions& opt) {
  std::vector<KittiClassEvaluation> out;
  const ClearMotOptions copt = clear_mot_options(opt, opt.summation);
  for (const auto& cls : kitti_eval_classes())
    out.push_back(evaluate_class_sequences(cls, kitti_class_sequences(data, cls, opt), copt, opt.hota, opt.per_sequence));
  return out;
}

std::vector<std::string> kitti_summation_notes(const KittiEvalData& data, const std::vector<KittiClassEvaluation>& evs,
                                               const KittiEvalOptions& opt) {
  const ClearMotOptions copt = clear_mot_options(opt, other_summation(opt.summation));
  std::vector<std::string> notes;
  for (const auto& ev : evs) {
    const ClearMotResult alt = ClearMotEvaluator(kitti_class_sequences(data, ev.cls, opt), copt).evaluate();
    if (auto n = summation_note(ev.cls, ev.result, alt, opt)) notes.push_back(std::move(*n));
  }
  return notes;
}

KittiEvalStream::KittiEvalStream(const std::string& gt_dir, const std::string& results_dir, const KittiEvalOptions& opt)
    : opt_(opt) {
  report_.gt_dir = gt_dir;
  report_.results_dir = results_dir;
  check_kitti_eval_folders(gt_dir, results_dir);
  for (const auto& cls : kitti_eval_classes()) {
    classes_.push_back(std::make_unique<ClassEvaluationStream>(cls, clear_mot_options(opt, opt.summation), opt.hota,
                                                               opt.per_sequence));
    other_summation_.push_back(std::make_unique<ClearMotStream>(clear_mot_options(opt, other_summation(opt.summation))));
  }
}

KittiEvalStream::~KittiEvalStream() = default;

void KittiEvalStream::read_all() {
  for (const auto& e : read_seqmap((fs::path(report_.gt_dir) / "seqmap.txt").string())) {
    const KittiSequenceFiles files = read_kitti_eval_sequence(report_.gt_dir, report_.results_dir, e, report_.notes);
    for (size_t c = 0; c < kitti_eval_classes().size(); ++c) {
      ClearMotSequence seq = kitti_class_sequence(files, kitti_eval_classes()[c], opt_);
      other_summation_[c]->add(seq);
      classes_[c]->add(std::move(seq));
    }
    // The rows are done with: the report needs a count, and names for per-sequence rows.
    ++report_.sequences;
    if (opt_.per_sequence) report_.sequence_names.push_back(e.name);
  }
}

KittiStreamedEvaluation KittiEvalStream::finish() {
  KittiStreamedEvaluation out;
  for (size_t c = 0; c < classes_.size(); ++c) {
    out.classes.push_back(classes_[c]->finish());
    const ClearMotResult alt = other_summation_[c]->finish();
    if (auto n = summation_note(out.classes.back().cls, out.classes.back().result, alt, opt_))
      out.summation_notes.push_back(std::move(*n));
  }
  return out;
}

KittiReportInputs kitti_report_inputs(const KittiEvalData& data) {
  KittiReportInputs in{data.gt_dir, data.results_dir, data.sequences.size(), {}, data.notes};
  for (const auto& s : data.sequences) in.sequence_names.push_back(s.seqmap.name);
  return in;
}

EvalReport kitti_report(const KittiEvalData& data, const std::vector<KittiClassEvaluation>& evs,
                        const ClassSplit& split, const KittiEvalOptions& opt) {
  return kitti_report(kitti_report_inputs(data), evs, split, opt);
}

EvalReport kitti_report(const KittiReportInputs& data, const std::vector<KittiClassEvaluation>& evs,
                        const ClassSplit& split, const KittiEvalOptions& opt) {
  EvalReport rep;
  rep.protocol = "kitti";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%g", opt.iou_threshold);
  rep.settings = {{"iou_threshold", buf},
                  {"matching", "3D IoU (camera frame), Hungarian per frame"},
                  {"min_height_px", std::to_string(static_cast<int>(opt.min_height))},
                  {"max_truncation", std::to_string(opt.max_truncation)},
                  {"max_occlusion", std::to_string(opt.max_occlusion)},
                  {"recall_levels", "40"},
                  {"score_sum", opt.summation == ScoreSummation::Sequential ? "sequential (Python <= 3.11 sum)"
                                                                           : "compensated (Python >= 3.12 sum)"},
                  {"gt", data.gt_dir},
                  {"results", data.results_dir},
                  {"sequences", std::to_string(data.sequences)}};
  for (const auto& ev : evs) {
    const std::string name = kitti_class_display_name(ev.cls);
    rep.classes.push_back(clear_mot_row(name, ev.result, opt.hota ? &ev.hota : nullptr));
    rep.curves.push_back(clear_mot_curve(name, ev.result));
    if (ev.num_predictions == 0)
      rep.notes.push_back(name + ": no predictions (AB3DMOT's evaluator would skip this class)");
  }
  rep.aggregates = split_aggregates(rep.classes, split);
  for (size_t si = 0; si < data.sequence_names.size(); ++si) {
    SequenceRows sr;
    sr.sequence = data.sequence_names[si];
    for (const auto& ev : evs)
      if (si < ev.per_sequence.size())
        sr.rows.push_back(clear_mot_row(kitti_class_display_name(ev.cls), ev.per_sequence[si],
                                        si < ev.per_sequence_hota.size() ? &ev.per_sequence_hota[si] : nullptr));
    if (!sr.rows.empty()) rep.sequences.push_back(std::move(sr));
  }
  rep.notes.insert(rep.notes.end(), data.notes.begin(), data.notes.end());
  return rep;
}

}  // namespace nova
