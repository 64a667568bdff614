// `nova viz`: a self-contained HTML viewer (OUT/index.html) that steps through one sequence in
// bird's-eye view — GT and tracked boxes, tails, the ego vehicle, and callouts where the
// evaluator's own best-MOTA pass saw an ID switch, fragmentation, false positive or miss — plus
// one SVG per shown frame (OUT/frames/<seq>_<frame>.svg) for papers.
#include <cstdio>
#include <filesystem>
#include <string>

#include "cli.hpp"
#include "eval_options.hpp"
#include "nova/core/error.hpp"
#include "nova/core/output_folder.hpp"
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

int run_viz(int argc, char** argv) {
  nova::cli::Args args("viz",
                       "Write a self-contained HTML viewer of one tracked sequence in bird's-eye view (OUT/index.html:\n"
                       "GT and tracked boxes, one colour per track id, tails, the ego vehicle, and callouts and a\n"
                       "clickable timeline of the ID switches, fragmentations, false positives, misses and class\n"
                       "switches that the evaluator's own matching saw at each class's best-MOTA threshold), and\n"
                       "one SVG per frame (OUT/frames/<seq>_<frame>.svg). Open index.html#frame=N for frame N.\n"
                       "Keys: Left/Right frame (Shift: 10), PageUp/PageDown or p/n event, Home/End, space play.");
  args.option("gt", "DIR", "ground truth: DIR/seqmap.txt and DIR/label_02/<seq>.txt", std::nullopt, true)
      .option("results", "DIR", "tracker output: DIR/<seq>.txt in KITTI tracking result format", std::nullopt, true)
      .option("out", "DIR", "output folder (index.html, frames/)", std::nullopt, true)
      .option("seq", "NAME", "sequence to show (default: the first tracked sequence of the seqmap)")
      .option("frames", "FIRST:LAST", "frames to show and write SVGs for, inclusive (default: all)")
      .option("protocol", "NAME", "evaluation protocol whose matching is shown: kitti", "kitti")
      .option("config", "FILE", "dataset preset (its optional eval: section, as nova eval reads it)", "configs/kitti.yaml")
      .option("iou", "THR", "3D IoU a match needs (default: the preset's eval.iou_threshold, else 0.25)")
      .option("score-sum", "MODE", "track-mean summation, as nova eval: sequential or compensated", "sequential")
      .option("tail", "N", "frames of trajectory tail behind each track", "10")
      .flag("overwrite", "delete what --out holds first (by default a non-empty --out is an error)");
  if (!args.parse(argc, argv)) return 0;

  // Everything is checked and rendered in memory before anything is written.
  const std::string protocol = args.get("protocol");
  if (protocol != "kitti")
    throw nova::Error("--protocol: '" + protocol.substr(0, 40) + "' is not supported by nova viz (supported: kitti)");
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

  const nova::DatasetPreset preset =
      nova::cli::preset_or_default(args, "configs/kitti.yaml", nova::cli::builtin_kitti_split(), "viz");
  nova::KittiEvalOptions opt;
  nova::cli::read_kitti_eval_section(preset, opt);
  if (args.has("iou")) opt.iou_threshold = args.get_double("iou");
  if (!(opt.iou_threshold > 0 && opt.iou_threshold <= 1)) throw nova::Error("--iou must lie in (0, 1]");
  opt.summation = nova::cli::summation_of(args.get("score-sum"));
  opt.per_sequence = false;
  opt.hota = false;

  nova::KittiEvalData data = nova::load_kitti_eval_data(args.get("gt"), args.get("results"));
  const std::string note = nova::keep_sequences_with_results(data, req.sequence);  // printed once all went well
  const nova::Scene scene = nova::collect_kitti_scene(data, opt, req);
  const auto files = nova::scene_viewer_files(scene, vopt);

  if (args.get_flag("overwrite")) fs::remove_all(out_dir);
  nova::write_folder_atomic(out_dir.string(), files);

  if (!note.empty()) std::fprintf(stderr, "nova viz: note: %s\n", note.c_str());
  const int first = scene.frames.front().frame, last = scene.frames.back().frame;
  std::printf("nova viz: %s sequence %s frames %d:%d, iou %g: %zu events\n", scene.protocol.c_str(),
              scene.sequence.c_str(), first, last, opt.iou_threshold, scene.events.size());
  for (const auto& c : scene.classes)
    std::printf("  %-10s best-MOTA threshold %-10.4g shown: IDS %ld FRAG %ld FP %ld FN %ld   all evaluated sequences: "
                "IDS %ld FRAG %ld FP %ld FN %ld\n",
                c.cls.c_str(), c.threshold, c.ids, c.frag, c.fp, c.fn, c.best.ids, c.best.frag, c.best.fp, c.best.fn);
  std::printf("wrote %s and %zu frame SVGs in %s\n", (out_dir / "index.html").string().c_str(), files.size() - 1,
              (out_dir / "frames").string().c_str());
  return 0;
}

}  // namespace

NOVA_COMMAND("viz", "HTML viewer of a tracked sequence with the evaluator's events (and SVGs per frame)", run_viz);
