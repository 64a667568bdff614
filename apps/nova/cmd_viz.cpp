// `nova viz`: a self-contained HTML viewer (OUT/index.html) that steps through one sequence in
// bird's-eye view — GT and tracked boxes, tails, the ego vehicle, and callouts where the
// evaluator's own best-MOTA pass saw an ID switch, fragmentation, false positive or miss — plus
// one SVG per shown frame (OUT/frames/<seq>_<frame>.svg) for papers.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>

#include "cli.hpp"
#include "eval_options.hpp"
#include "nuscenes_eval_inputs.hpp"
#include "v2x_eval_inputs.hpp"
#include "nova/core/error.hpp"
#include "nova/core/output_folder.hpp"
#include "nova/viz/nuscenes_scene.hpp"
#include "nova/viz/scene_events.hpp"
#include "nova/viz/scene_viewer.hpp"

namespace {
namespace fs = std::filesystem;

// "A:B", first and last frame (inclusive), non-negative integers.
nova::SceneRequest parse_frames(const std::string& text, nova::SceneRequest req) {
  const size_t colon = text.find(':');
  auto number = [&](const std::string& s) {
    if (s.empty() || s.size() > 7 || s.find_first_not_of("0123456789") != std::string::npos)
      throw nova::Error("--frames: expected FIRST:LAST (frame numbers, inclusive), got '" + text.substr(0, 60) + "'");
    return std::stoi(s);
  };
  if (colon == std::string::npos) number("");
  req.first_frame = number(text.substr(0, colon));
  req.last_frame = number(text.substr(colon + 1));
  if (req.first_frame > req.last_frame)
    throw nova::Error("--frames: first frame " + std::to_string(req.first_frame) + " after last frame " +
                      std::to_string(req.last_frame));
  return req;
}

std::string config_path(const nova::cli::Args& args, const std::string& protocol) {
  return args.has("config") ? args.get("config") : "configs/" + protocol + ".yaml";
}

nova::Scene kitti_scene(const nova::cli::Args& args, const nova::SceneRequest& req, std::string& note) {
  const nova::DatasetPreset preset = nova::cli::preset_or_default(config_path(args, "kitti"), "configs/kitti.yaml",
                                                                  nova::cli::builtin_kitti_split(), "viz");
  nova::KittiEvalOptions opt;
  nova::cli::read_kitti_eval_section(preset, opt);
  if (args.has("iou")) opt.iou_threshold = args.get_double("iou");
  if (!(opt.iou_threshold > 0 && opt.iou_threshold <= 1)) throw nova::Error("--iou must lie in (0, 1]");
  opt.summation = nova::cli::summation_of(args.get("score-sum"));
  opt.per_sequence = false;
  opt.hota = false;
  nova::KittiEvalData data = nova::load_kitti_eval_data(args.get("gt"), args.get("results"));
  note = nova::keep_sequences_with_results(data, req.sequence);
  return nova::collect_kitti_scene(data, opt, req);
}

// V2X-Seq-SPD as `nova eval --protocol v2x` reads it; like KITTI, only the sequences that have a
// result folder are evaluated.
nova::Scene v2x_scene(const nova::cli::Args& args, const nova::SceneRequest& req, std::string& note) {
  const nova::DatasetPreset preset = nova::cli::preset_or_default(config_path(args, "v2x"), "configs/v2x.yaml",
                                                                  nova::cli::builtin_v2x_split(), "viz");
  nova::LidarEvalOptions opt;
  if (args.has("iou")) opt.iou_threshold = args.get_double("iou");
  if (!(opt.iou_threshold > 0 && opt.iou_threshold <= 1)) throw nova::Error("--iou must lie in (0, 1]");
  opt.summation = nova::cli::summation_of(args.get("score-sum"));
  opt.per_sequence = false;
  opt.hota = false;
  const auto all = nova::cli::read_v2x_ground_truth(args.get("gt"), preset.split);
  const std::string where = nova::v2x_vehicle_side_dir(args.get("gt")) + "/data_info.json";
  const fs::path res_dir = args.get("results");
  if (!fs::is_directory(res_dir)) throw nova::Error(res_dir.string() + ": results folder not found");
  std::vector<nova::V2xSequence> tracked;
  std::string dropped, names;
  for (const auto& g : all) names += (names.empty() ? "" : ", ") + g.sequence.name;
  if (!req.sequence.empty() &&
      std::none_of(all.begin(), all.end(), [&](const nova::V2xSequence& g) { return g.sequence.name == req.sequence; }))
    throw nova::Error(where + ": no sequence '" + req.sequence + "' (sequences: " + names.substr(0, 120) + ")");
  for (const auto& g : all) {
    if (fs::is_directory(res_dir / g.sequence.name)) tracked.push_back(g);
    else if (g.sequence.name == req.sequence)
      throw nova::Error((res_dir / g.sequence.name).string() + ": no result folder for sequence " + req.sequence);
    else dropped += (dropped.empty() ? "" : ", ") + g.sequence.name;
  }
  if (tracked.empty()) throw nova::Error(res_dir.string() + ": no result folder for any sequence of " + where);
  if (!dropped.empty()) note = "evaluated the sequences that have result folders; none for " + dropped;
  std::vector<std::string> unused_notes;  // about missing folders, which are not evaluated here
  const auto results = nova::cli::read_v2x_results(res_dir.string(), tracked, preset.split, unused_notes);
  std::vector<nova::Sequence> gt;
  for (const auto& g : tracked) gt.push_back(g.sequence);
  return nova::collect_lidar_scene("v2x", where, gt, results, preset.split.classes(), opt, req);
}

// nuScenes as `nova eval --protocol nuscenes` reads it: the split's scenes, filtered, scores
// averaged per track and interpolated by the evaluator's own loader.
nova::Scene nuscenes_scene(const nova::cli::Args& args, const nova::SceneRequest& req) {
  if (args.has("iou")) throw nova::Error("--iou: the nuscenes protocol matches by BEV centre distance (2 m), not IoU");
  if (args.has("config")) throw nova::Error("--config: the nuscenes protocol evaluates its 7 tracking classes; no preset is read");
  nova::NuScenesEvalOptions o = nova::cli::nuscenes_eval_options(args);
  o.per_scene = false;
  const nova::NuScenesTrackingConfig& cfg = nova::tracking_nips_2019_config();
  const auto scenes = nova::load_nuscenes_tracking_scenes(o, cfg);
  const std::string where = (fs::path(o.dataroot) / o.version / "scene.json").string() + " (split " + o.eval_set + ")";
  return nova::collect_nuscenes_scene(scenes, where, req, cfg);
}

// A count of the summary; "-" where the protocol leaves it undefined (nuScenes without a reached
// recall level).
std::string count_text(long n) { return n < 0 ? "-" : std::to_string(n); }

int run_viz(int argc, char** argv) {
  nova::cli::Args args("viz",
                       "Write a self-contained HTML viewer of one tracked sequence in bird's-eye view (OUT/index.html:\n"
                       "GT and tracked boxes, one colour per track id, tails, the ego vehicle, and callouts and a\n"
                       "clickable timeline of the ID switches, fragmentations, false positives, misses and class\n"
                       "switches that the evaluator's own matching saw at each class's best-MOTA threshold), and\n"
                       "one SVG per frame (OUT/frames/<seq>_<frame>.svg). Open index.html#frame=N for frame N.\n"
                       "Keys: Left/Right frame (Shift: 10), PageUp/PageDown or p/n event, Home/End, space play.");
  args.option("gt", "DIR", "ground truth: kitti DIR/seqmap.txt + DIR/label_02/; v2x the dataset root (data_info.json); "
              "nuscenes the data root holding the --version folder", std::nullopt, true)
      .option("results", "PATH", "tracker output: kitti DIR/<seq>.txt (KITTI tracking format); v2x DIR/<seq>/<frame>.json; "
              "nuscenes the tracking submission JSON", std::nullopt, true)
      .option("out", "DIR", "output folder (index.html, frames/)", std::nullopt, true)
      .option("seq", "NAME", "sequence (nuscenes: scene name) to show (default: the first tracked sequence of the seqmap, "
              "the first scene of the split)")
      .option("frames", "FIRST:LAST", "frames (nuscenes: sample indices in the scene) to show and write SVGs for, "
              "inclusive (default: all)")
      .option("protocol", "NAME", "evaluation protocol whose matching is shown: kitti, v2x or nuscenes", "kitti")
      .option("version", "NAME", "nuscenes: database version folder, as nova eval", "v1.0-mini")
      .option("eval-set", "SPLIT", "nuscenes: the split nova eval evaluates (mini_val, val, …, all = every scene)", "mini_val")
      .option("scenes", "LIST", "nuscenes: the split's scene names, comma-separated or @FILE (splits not built in)")
      .option("config", "FILE", "dataset preset: classes, kitti's optional eval: section (default configs/<protocol>.yaml)")
      .option("iou", "THR", "3D IoU a match needs, kitti and v2x (default: the preset's eval.iou_threshold, else 0.25)")
      .option("score-sum", "MODE", "track-mean summation, as nova eval: sequential or compensated", "sequential")
      .option("tail", "N", "frames of trajectory tail behind each track", "10")
      .flag("overwrite", "delete what --out holds first (by default a non-empty --out is an error)");
  if (!args.parse(argc, argv)) return 0;

  // Everything is checked and rendered in memory before anything is written.
  const std::string protocol = args.get("protocol");
  if (protocol != "kitti" && protocol != "v2x" && protocol != "nuscenes")
    throw nova::Error("--protocol: '" + protocol.substr(0, 40) +
                      "' is not supported by nova viz (supported: kitti, v2x, nuscenes)");
  const fs::path out_dir = args.get("out");
  std::error_code ec;
  if (fs::exists(out_dir, ec)) {
    if (!fs::is_directory(out_dir, ec)) throw nova::Error(out_dir.string() + ": exists and is not a folder");
    if (!fs::is_empty(out_dir, ec) && !args.get_flag("overwrite"))
      throw nova::Error(out_dir.string() + ": already holds files; choose an empty or new --out, or --overwrite to "
                        "delete them first");
  }
  nova::SceneRequest req;
  if (args.has("seq")) req.sequence = args.get("seq");
  if (args.has("frames")) req = parse_frames(args.get("frames"), req);
  nova::ViewerOptions vopt;
  vopt.tail_frames = args.get_int("tail");
  if (vopt.tail_frames < 0 || vopt.tail_frames > 1000)
    throw nova::Error("--tail: must be between 0 and 1000, got " + std::to_string(vopt.tail_frames));

  std::string note;
  const nova::Scene scene = protocol == "kitti" ? kitti_scene(args, req, note)
                            : protocol == "v2x" ? v2x_scene(args, req, note)
                                                : nuscenes_scene(args, req);
  const auto files = nova::scene_viewer_files(scene, vopt);

  if (args.get_flag("overwrite")) fs::remove_all(out_dir);
  nova::write_folder_atomic(out_dir.string(), files);

  if (!note.empty()) std::fprintf(stderr, "nova viz: note: %s\n", note.c_str());
  const int first = scene.frames.front().frame, last = scene.frames.back().frame;
  std::printf("nova viz: %s sequence %s frames %d:%d: %zu events\n", scene.protocol.c_str(), scene.sequence.c_str(),
              first, last, scene.events.size());
  for (const auto& c : scene.classes)
    std::printf("  %-10s best-MOTA threshold %-10.4g shown: IDS %ld FRAG %ld FP %ld FN %ld   all evaluated sequences: "
                "IDS %s FRAG %s FP %s FN %s\n",
                c.cls.c_str(), c.threshold, c.ids, c.frag, c.fp, c.fn, count_text(c.best.ids).c_str(),
                count_text(c.best.frag).c_str(), count_text(c.best.fp).c_str(), count_text(c.best.fn).c_str());
  std::printf("wrote %s and %zu frame SVGs in %s\n", (out_dir / "index.html").string().c_str(), files.size() - 1,
              (out_dir / "frames").string().c_str());
  return 0;
}

}  // namespace

NOVA_COMMAND("viz", "HTML viewer of a tracked sequence with the evaluator's events (and SVGs per frame)", run_viz);
