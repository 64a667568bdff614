// `nova simulate`: synthetic open-vocabulary scenes with a simulated OV detector, written in a
// dataset layout (KITTI, V2X-Seq-SPD, nova JSON, nuScenes) with the ground truth alongside.
// Scenes are generated and written one at a time, so memory does not grow with --scenes
// (except for nuScenes, whose tables are single files).
#include <chrono>
#include <filesystem>
#include <cstdio>

#include <yaml-cpp/yaml.h>

#include "cli.hpp"
#include "nova/core/error.hpp"
#include "nova/data/preset.hpp"
#include "nova/sim/scene_generator.hpp"
#include "nova/sim/scene_sink.hpp"

namespace {

int run_simulate(int argc, char** argv) {
  nova::cli::Args args("simulate", "Generate synthetic open-vocabulary scenes, detections and ground truth.");
  args.option("preset", "YAML", "simulator preset, e.g. configs/sim/default.yaml", std::nullopt, true)
      .option("out", "DIR", "output folder", std::nullopt, true)
      .option("seed", "N", "random seed (default: the preset's sim.seed)")
      .option("scenes", "N", "number of scenes (default: the preset's sim.scenes)")
      .option("format", "NAME", "output layout: kitti, v2x, json, nuscenes", "json")
      .flag("overwrite", "delete what --out holds first (by default a non-empty --out is an error)")
      .flag("quiet", "no progress output");
  if (!args.parse(argc, argv)) return 0;
  // Over an existing dataset the new seqmap would list the new scenes while the old sequence
  // files stayed beside them, orphaned, without a word.
  const std::filesystem::path out_dir = args.get("out");
  std::error_code ec;
  if (std::filesystem::exists(out_dir, ec) && !std::filesystem::is_empty(out_dir, ec)) {
    if (!args.get_flag("overwrite"))
      throw nova::Error(out_dir.string() + ": already holds files (a previous dataset?); choose an empty or new --out, "
                        "or --overwrite to delete them first");
  }

  const nova::DatasetPreset preset = nova::load_preset(args.get("preset"));
  nova::sim::SimConfig config = nova::sim::load_sim_config(preset);
  if (args.has("seed")) {
    const std::string s = args.get("seed");
    if (s.empty() || s.find_first_not_of("0123456789") != std::string::npos)
      throw nova::Error("--seed: expected a non-negative integer, got '" + s + "'");
    config.scene.seed = std::stoull(s);
  }
  if (args.has("scenes")) {
    config.scene.scenes = args.get_int("scenes");
    // The preset's own bound (sim_config.cpp): beyond it a typo writes gigabytes.
    if (config.scene.scenes < 1 || config.scene.scenes > 1000000)
      throw nova::Error("--scenes: must be between 1 and 1000000, got " + std::to_string(config.scene.scenes));
  }
  const std::string format = args.get("format");
  const bool quiet = args.get_flag("quiet");
  // The sink checks that the preset can be written in this format before anything is printed
  // or written, so a bad combination is one error line.
  const auto t0 = std::chrono::steady_clock::now();
  if (args.get_flag("overwrite")) std::filesystem::remove_all(out_dir);
  auto sink = nova::sim::make_scene_sink(format, args.get("out"), config, preset);
  if (!quiet) {
    YAML::Emitter e;
    e << YAML::BeginMap << YAML::Key << "sim" << YAML::Value << preset.section("sim") << YAML::Key << "detector"
      << YAML::Value << (preset.section("detector") ? preset.section("detector") : YAML::Node(YAML::NodeType::Map))
      << YAML::EndMap;
    std::fprintf(stderr, "# nova simulate: preset %s, format %s, seed %llu, scenes %d\n# preset sections:\n%s\n",
                 preset.path.c_str(), format.c_str(), static_cast<unsigned long long>(config.scene.seed),
                 config.scene.scenes, e.c_str());
  }

  long frames = 0, gt_boxes = 0, detections = 0;
  for (int i = 0; i < config.scene.scenes; ++i) {
    const nova::sim::SimScene scene = nova::sim::simulate_scene(config, preset.split, i);
    for (size_t t = 0; t < scene.sequence.frames.size(); ++t) {
      gt_boxes += static_cast<long>(scene.sequence.gt[t].size());
      detections += static_cast<long>(scene.sequence.frames[t].detections.size());
    }
    frames += static_cast<long>(scene.sequence.frames.size());
    sink->add(scene);
    if (!quiet && (i + 1) % 100 == 0) std::fprintf(stderr, "  %d scenes\n", i + 1);
  }
  sink->finish();
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("simulated %d scenes, %ld frames, %ld ground-truth boxes, %ld detections in %.2f s -> %s (%s)\n",
              config.scene.scenes, frames, gt_boxes, detections, s, args.get("out").c_str(), format.c_str());
  return 0;
}

}  // namespace

NOVA_COMMAND("simulate", "generate synthetic open-vocabulary scenes (KITTI, V2X, JSON, nuScenes layouts)",
             run_simulate);
