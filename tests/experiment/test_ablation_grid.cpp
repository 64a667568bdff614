// Ablation grids (src/nova/experiment/ablation_grid.hpp): reading and checking a grid file, the
// preset a row runs (it must load and carry the row's keys over the base), and the table.
#include <gtest/gtest.h>

#include "../error_of.hpp"
#include "../preset_file.hpp"
#include "../scratch_dir.hpp"
#include "nova/experiment/ablation_grid.hpp"

using namespace nova;
using nova::testing::error_of;
using nova::testing::ScratchDir;

namespace {

const std::string kBase = nova::testing::kKittiSplit + "tracker:\n  history: 3\n";

std::string grid_text(const std::string& variants) {
  return "table: VII\ntitle: History length\npreset: base.yaml\nexpect: longer helps\nvariants:\n" + variants;
}

}  // namespace

TEST(AblationGrid, ReadsRowsAndTheirPresetsLoadWithTheRowsKeysOverTheBase) {
  ScratchDir d("ablation_grid");
  d.write("base.yaml", kBase);
  const std::string path = d.write("g.yaml", grid_text("  - name: L = 1\n    set: {tracker: {history: 1}}\n"
                                                       "    paper: {All: 70.5, IDS: 12}\n"
                                                       "  - name: L = 3 (the paper)\n"));
  const AblationGrid g = load_ablation_grid(path);
  EXPECT_EQ(g.table, "VII");
  EXPECT_EQ(g.scorer, "lm");
  ASSERT_EQ(g.variants.size(), 2u);
  EXPECT_EQ(g.variants[0].slug, "l_1");
  EXPECT_EQ(g.variants[1].slug, "l_3_the_paper");
  EXPECT_DOUBLE_EQ(g.variants[0].paper.at("All"), 70.5);
  // Each row's preset, written elsewhere, extends the base by absolute path.
  ScratchDir o("ablation_rows");
  const DatasetPreset p1 = load_preset(o.write("r1.yaml", variant_preset_text(g, g.variants[0])));
  const DatasetPreset p3 = load_preset(o.write("r3.yaml", variant_preset_text(g, g.variants[1])));
  EXPECT_EQ(p1.section("tracker")["history"].as<int>(), 1);
  EXPECT_EQ(p3.section("tracker")["history"].as<int>(), 3);
  EXPECT_EQ(p1.split.classes(), p3.split.classes());
}

TEST(AblationGrid, BadGridsAreOneLineErrorsNamingTheKey) {
  ScratchDir d("ablation_bad");
  d.write("base.yaml", kBase);
  auto err = [&](const std::string& text) {
    const std::string path = d.write("g.yaml", text);
    const std::string e = error_of([&] { load_ablation_grid(path); });
    return e.rfind(path, 0) == 0 ? "g.yaml" + e.substr(path.size()) : e;
  };
  EXPECT_EQ(err(grid_text("  - name: a\n  - name: a\n")), "g.yaml: variants[1].name: 'a' appears twice");
  EXPECT_EQ(err(grid_text("  - name: A b\n  - name: a-b\n")),
            "g.yaml: variants[1].name: 'a-b' has the same folder name (a_b) as an earlier row");
  EXPECT_EQ(err(grid_text("  - name: a\n    sett: {}\n")), "g.yaml: variants[0].sett: unknown key (allowed: name, set, paper)");
  EXPECT_EQ(err(grid_text("  - name: a\n    set: [1]\n")), "g.yaml: variants[0].set: expected a mapping of preset keys");
  EXPECT_EQ(err(grid_text("  - name: a\n    paper: {All: x}\n")), "g.yaml: variants[0].paper.All: expected a number");
  EXPECT_EQ(err(grid_text("  - name: a\n    set: {extends: other.yaml}\n")),
            "g.yaml: variants[0].set.extends: a variant extends the grid's preset only");
  EXPECT_EQ(err("table: I\ntitle: t\npreset: base.yaml\nvariants: []\n"), "g.yaml: variants: expected a non-empty list");
  EXPECT_EQ(err("table: I\ntitle: t\npreset: base.yaml\nrows: []\n"),
            "g.yaml: rows: unknown key (allowed: table, title, preset, scorer, expect, variants)");
  EXPECT_NE(err("table: I\ntitle: t\npreset: none.yaml\nvariants:\n  - name: a\n").find("none.yaml is not a file"),
            std::string::npos);
}

TEST(AblationGrid, SlugsAreOnePathComponent) {
  EXPECT_EQ(slug_of("../../etc"), "etc");
  EXPECT_EQ(slug_of("///"), "variant");
  EXPECT_EQ(slug_of("Hard negatives, no jitter"), "hard_negatives_no_jitter");
}

TEST(AblationGrid, TheTableShowsOursNextToThePapersAndDashesForMissingRows) {
  ScratchDir d("ablation_table");
  d.write("base.yaml", kBase);
  const AblationGrid g = load_ablation_grid(
      d.write("g.yaml", grid_text("  - name: L = 1\n    paper: {Novel: 12.5}\n  - name: L = 3\n")));
  AblationRowResult r;
  r.rows["All"] = {{"sAMOTA", 0.801}, {"MOTA", 0.7}, {"IDS", 4}};
  r.rows["Base"] = {{"sAMOTA", 0.9}};
  r.rows["Novel"] = {{"sAMOTA", 0.7125}};
  r.frames_per_second = 123.4;
  const std::string t = render_ablation_table(g, "sAMOTA", {&r, nullptr});
  EXPECT_NE(t.find("| L = 1 | 80.10 | 90.00 | 71.25 (paper 12.50) | 70.00 | 4 | 123.4 |"), std::string::npos) << t;
  EXPECT_NE(t.find("| L = 3 | – | – | – | – | – | – |"), std::string::npos) << t;
  EXPECT_NE(t.find("The paper's direction: longer helps"), std::string::npos);
  EXPECT_NE(t.find("Base preset: base.yaml\n"), std::string::npos) << t;
}

TEST(AblationGrid, ReadsCrossvalsSummary) {
  ScratchDir d("ablation_summary");
  const std::string p = d.write(
      "summary.json",
      R"({"scorers": {"lm": {"frames_per_second": 50.5, "rows": {"Car": {"sAMOTA": {"pooled": 0.9, "fold_min": 0.8}},
         "All": {"IDS": {"pooled": 3}, "HOTA": {"pooled": null}}}}}})");
  const AblationRowResult r = read_crossval_summary(p, "lm");
  EXPECT_DOUBLE_EQ(r.frames_per_second, 50.5);
  EXPECT_DOUBLE_EQ(r.rows.at("Car").at("sAMOTA"), 0.9);
  EXPECT_DOUBLE_EQ(r.rows.at("All").at("IDS"), 3);
  EXPECT_EQ(r.rows.at("All").count("HOTA"), 0u);
  EXPECT_NE(error_of([&] { read_crossval_summary(p, "kinematic"); }).find("scorers.kinematic: missing"), std::string::npos);
}
