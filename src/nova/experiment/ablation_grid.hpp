#pragma once
// An ablation grid (`nova ablate --grid configs/ablations/<table>.yaml`): one of the paper's
// ablation tables as a list of variants, each a set of preset keys laid over one base preset.
// `nova ablate` runs every variant with the out-of-fold protocol of `nova crossval` and prints
// the table in the paper's layout (rows = variants). Grid file:
//
//   table: VI                        # the paper's table it mirrors
//   title: Sampling strategy
//   preset: ../kitti.yaml            # base preset, relative to the grid file
//   scorer: lm                       # scorer every row runs (default lm)
//   expect: "hard negatives > random negatives; jitter on > off"   # the paper's direction
//   variants:
//     - name: hard negatives (release)
//       set: {}                      # preset keys over the base (merged as `extends:` merges)
//       paper: {All: 71.2}           # the paper's numbers for the row, where it has them
//     - name: random negatives
//       set: {train: {ratios: {hard: 0, random: 0.5}}}
//
// Pure data and text: the runner is apps/nova/cmd_ablate.cpp.
#include <map>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

namespace nova {

struct AblationVariant {
  std::string name;                      // the table's row label
  std::string slug;                      // its folder name under --out (from the name)
  YAML::Node set;                        // preset keys laid over the base
  std::map<std::string, double> paper;   // column (All / Base / Novel / MOTA / IDS) → the paper's value
};

struct AblationGrid {
  std::string path;          // the grid file
  std::string table, title, expect;
  std::string preset;        // the base preset, resolved against the grid file's folder
  std::string scorer = "lm";
  std::vector<AblationVariant> variants;
};

// Reads and checks a grid file: unknown keys, duplicate or unsafe names, an empty grid, a `set`
// that is not a mapping — one-line errors naming the file and key.
AblationGrid load_ablation_grid(const std::string& path);

// The preset a variant runs: `extends:` the base (absolute path) plus the variant's keys.
std::string variant_preset_text(const AblationGrid& grid, const AblationVariant& v);

// A folder name from a row label: lower-case letters, digits and '_' (other runs of characters
// become one '_'), never empty, never "." or "..".
std::string slug_of(const std::string& name);

// One finished row: the pooled out-of-fold numbers of crossval's summary.json for the scorer,
// as {row (class / Base / Novel / All) → {metric → value}}, plus frames per second.
struct AblationRowResult {
  std::map<std::string, std::map<std::string, double>> rows;
  double frames_per_second = 0;
};
AblationRowResult read_crossval_summary(const std::string& summary_json_path, const std::string& scorer);

// The table in the paper's layout as Markdown: per variant its All / Base / Novel `metric`
// (sAMOTA or AMOTA, in %), MOTA (All, %), IDS (All), FPS, and the paper's value next to ours
// where the grid has one. `results[i]` belongs to grid.variants[i]; a missing one prints "–".
std::string render_ablation_table(const AblationGrid& grid, const std::string& metric,
                                  const std::vector<const AblationRowResult*>& results);

}  // namespace nova
