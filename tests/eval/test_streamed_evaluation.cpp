// The KITTI / CLEAR-MOT evaluation a sequence at a time (issue 14: memory flat in the size of
// the data) equals the evaluation of the whole set held in memory, to the bit: ClearMotStream
// against ClearMotEvaluator, HotaAccumulator against compute_hota, ClassEvaluationStream against
// evaluate_class_sequences, and KittiEvalStream's report against the whole-set report's JSON.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>

#include <nlohmann/json.hpp>

#include "nova/eval/class_evaluation_stream.hpp"
#include "nova/eval/clear_mot_stream.hpp"
#include "nova/eval/kitti_protocol.hpp"
#include "nova/eval/report.hpp"
#include "kitti_split_fixture.hpp"

namespace nova {
namespace {
namespace fs = std::filesystem;

// Sequences with crowded frames, ignored GT, ignorable predictions, IoUs on both sides of the
// threshold, predictions past the evaluated frames and scores whose sums depend on their order.
std::vector<ClearMotSequence> random_sequences(unsigned seed, int count) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<ClearMotSequence> out;
  for (int s = 0; s < count; ++s) {
    ClearMotSequence seq;
    seq.name = "seq" + std::to_string(s);
    const int frames = std::uniform_int_distribution<int>(1, 30)(rng);
    seq.far_frames = frames + 2;
    for (int f = 0; f < frames; ++f) {
      ClearMotFrame fr;
      const int n_g = std::uniform_int_distribution<int>(0, 6)(rng), n_t = std::uniform_int_distribution<int>(0, 7)(rng);
      for (int i = 0; i < n_g; ++i) fr.gt.push_back({static_cast<int>(rng() % 9), u(rng) < 0.1});
      std::vector<int> ids(12);
      for (int k = 0; k < 12; ++k) ids[k] = k + 1;
      std::shuffle(ids.begin(), ids.end(), rng);
      for (int k = 0; k < n_t; ++k) fr.preds.push_back({ids[k], u(rng) * 3 - 1, u(rng) < 0.15});
      // Unique GT ids per frame too.
      std::vector<int> gids(9);
      for (int i = 0; i < 9; ++i) gids[i] = i;
      std::shuffle(gids.begin(), gids.end(), rng);
      for (int i = 0; i < n_g; ++i) fr.gt[i].track_id = gids[i];
      for (int c = 0; c < n_g * n_t; ++c) fr.iou.push_back(u(rng) < 0.5 ? 0.0 : u(rng));
      seq.frames.push_back(std::move(fr));
    }
    for (int k = static_cast<int>(rng() % 3); k > 0; --k) seq.unevaluated.push_back({static_cast<int>(rng() % 12 + 1), u(rng), false});
    out.push_back(std::move(seq));
  }
  return out;
}

void expect_same_run(const ClearMotRun& a, const ClearMotRun& b) {
  EXPECT_EQ(a.threshold, b.threshold);
  EXPECT_EQ(a.tp, b.tp);
  EXPECT_EQ(a.itp, b.itp);
  EXPECT_EQ(a.fp, b.fp);
  EXPECT_EQ(a.fn, b.fn);
  EXPECT_EQ(a.ifn, b.ifn);
  EXPECT_EQ(a.ids, b.ids);
  EXPECT_EQ(a.frag, b.frag);
  EXPECT_EQ(a.n_gt, b.n_gt);
  EXPECT_EQ(a.n_tr, b.n_tr);
  EXPECT_EQ(a.n_itr, b.n_itr);
  EXPECT_EQ(a.n_mt, b.n_mt);
  EXPECT_EQ(a.n_pt, b.n_pt);
  EXPECT_EQ(a.n_ml, b.n_ml);
  EXPECT_EQ(a.total_iou, b.total_iou);
  EXPECT_EQ(a.motp, b.motp);
  EXPECT_EQ(a.far, b.far);
}

void expect_same_result(const ClearMotResult& a, const ClearMotResult& b) {
  EXPECT_EQ(a.samota, b.samota);
  EXPECT_EQ(a.amota, b.amota);
  EXPECT_EQ(a.amotp, b.amotp);
  EXPECT_EQ(a.num_levels, b.num_levels);
  expect_same_run(a.best, b.best);
  ASSERT_EQ(a.curve.size(), b.curve.size());
  for (size_t k = 0; k < a.curve.size(); ++k) {
    EXPECT_EQ(a.curve[k].threshold, b.curve[k].threshold);
    EXPECT_EQ(a.curve[k].smota, b.curve[k].smota);
    EXPECT_EQ(a.curve[k].motp, b.curve[k].motp);
  }
}

void expect_same_hota(const HotaResult& a, const HotaResult& b) {
  EXPECT_EQ(a.hota, b.hota);
  EXPECT_EQ(a.deta, b.deta);
  EXPECT_EQ(a.assa, b.assa);
  EXPECT_EQ(a.loca, b.loca);
  EXPECT_EQ(a.tp_per_alpha, b.tp_per_alpha);
}

}  // namespace

TEST(StreamedEvaluation, ClearMotStreamEqualsTheEvaluatorOverTheWholeSet) {
  for (unsigned seed = 1; seed <= 6; ++seed)
    for (ScoreSummation mode : {ScoreSummation::Sequential, ScoreSummation::Compensated}) {
      const auto seqs = random_sequences(seed, 40);
      ClearMotOptions opt;
      opt.summation = mode;
      opt.iou_threshold = seed % 2 ? 0.25 : 0.5;
      ClearMotStream stream(opt);
      for (const auto& s : seqs) stream.add(s);
      expect_same_result(stream.finish(), ClearMotEvaluator(seqs, opt).evaluate());
    }
}

TEST(StreamedEvaluation, ThresholdsFromScoreRunsEqualThoseFromEveryScore) {
  std::mt19937 rng(3);
  for (int round = 0; round < 20; ++round) {
    std::vector<double> scores;
    for (int i = std::uniform_int_distribution<int>(0, 500)(rng); i > 0; --i) scores.push_back((rng() % 37) / 64.0);
    std::vector<double> sorted = scores;
    std::sort(sorted.begin(), sorted.end(), std::greater<double>());
    std::vector<std::pair<double, long>> runs;
    for (double s : sorted) {
      if (!runs.empty() && runs.back().first == s) ++runs.back().second;
      else runs.emplace_back(s, 1);
    }
    const long num_gt = static_cast<long>(scores.size()) + static_cast<long>(rng() % 100);
    EXPECT_EQ(sweep_thresholds_of_runs(runs, std::max(1L, num_gt)), sweep_thresholds(scores, std::max(1L, num_gt)));
  }
}

TEST(StreamedEvaluation, HotaAccumulatorEqualsComputeHota) {
  const auto seqs = random_sequences(11, 25);
  const auto frames = clear_mot_hota_frames(seqs, 0.25);
  HotaAccumulator acc;
  for (const auto& f : frames) acc.add(f);
  expect_same_hota(acc.result(), compute_hota(frames));
}

TEST(StreamedEvaluation, ClassEvaluationStreamEqualsEvaluateClassSequences) {
  const auto seqs = random_sequences(21, 30);
  ClearMotOptions opt;
  const ClassEvaluation whole = evaluate_class_sequences("car", seqs, opt, true, true);
  ClassEvaluationStream stream("car", opt, true, true);
  for (const auto& s : seqs) stream.add(s);
  const ClassEvaluation streamed = stream.finish();
  EXPECT_EQ(streamed.num_predictions, whole.num_predictions);
  expect_same_result(streamed.result, whole.result);
  expect_same_hota(streamed.hota, whole.hota);
  ASSERT_EQ(streamed.per_sequence.size(), whole.per_sequence.size());
  for (size_t s = 0; s < whole.per_sequence.size(); ++s) {
    EXPECT_EQ(streamed.per_sequence[s].samota, whole.per_sequence[s].samota);
    expect_same_run(streamed.per_sequence[s].best, whole.per_sequence[s].best);
    EXPECT_TRUE(streamed.per_sequence[s].curve.empty()) << "per-sequence curves are not kept";
    EXPECT_EQ(streamed.per_sequence_hota[s].hota, whole.per_sequence_hota[s].hota);
    EXPECT_EQ(streamed.per_sequence_hota[s].loca, whole.per_sequence_hota[s].loca);
  }
}

// Results made from the shared KITTI ground truth, degraded at random (rows dropped, boxes moved,
// ids swapped, false positives, scores with long decimals): the streamed evaluation's report is
// the whole-set report, JSON byte for byte, summation notes included.
TEST(StreamedEvaluation, KittiEvalStreamReportEqualsTheWholeSetReport) {
  const fs::path kitti = fs::path(NOVA_SHARED_DATA_DIR) / "kitti-tracking-train";
  if (!fs::exists(kitti / "seqmap.txt")) GTEST_SKIP() << "shared KITTI data not found at " << kitti;
  const fs::path res = fs::temp_directory_path() / ("nova_kitti_streamed_" + std::to_string(::getpid()));
  fs::create_directories(res);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0, 1);
  bool skipped_one = false;
  for (const auto& e : fs::directory_iterator(kitti / "label_02")) {
    if (!skipped_one) {  // one sequence without a result file: a note, and an empty sequence
      skipped_one = true;
      continue;
    }
    std::ifstream in(e.path());
    std::ofstream out(res / e.path().filename());
    std::map<int, double> track_score;
    for (std::string line; std::getline(in, line);) {
      if (line.empty() || line.find("DontCare") != std::string::npos || u(rng) < 0.1) continue;
      std::istringstream f(line);
      std::vector<std::string> v((std::istream_iterator<std::string>(f)), std::istream_iterator<std::string>());
      int id = std::stoi(v[1]);
      if (u(rng) < 0.03) id += 1000;  // an identity switch
      if (!track_score.count(id)) track_score[id] = u(rng) * 10 - 3;
      v[13] = std::to_string(std::stod(v[13]) + (u(rng) - 0.5) * 0.6);
      char score[64];
      std::snprintf(score, sizeof score, "%.17g", track_score[id] + u(rng) * 1e-9);
      std::string row = v[0] + " " + std::to_string(id);
      for (size_t k = 2; k < 17; ++k) row += " " + v[k];
      out << row << " " << score << "\n";
      if (u(rng) < 0.05) {  // a false positive nearby
        v[13] = std::to_string(std::stod(v[13]) + 6);
        row = v[0] + " " + std::to_string(5000 + id);
        for (size_t k = 2; k < 17; ++k) row += " " + v[k];
        out << row << " " << u(rng) << "\n";
      }
    }
  }
  KittiEvalOptions opt;
  const KittiEvalData data = load_kitti_eval_data(kitti.string(), res.string());
  const auto evs = evaluate_kitti(data, opt);
  EvalReport whole = kitti_report(data, evs, testing::kitti_split(), opt);
  for (auto& n : kitti_summation_notes(data, evs, opt)) whole.notes.push_back(n);

  KittiEvalStream stream(kitti.string(), res.string(), opt);
  stream.read_all();
  KittiStreamedEvaluation streamed = stream.finish();
  EvalReport rep = kitti_report(stream.report_inputs(), streamed.classes, testing::kitti_split(), opt);
  for (auto& n : streamed.summation_notes) rep.notes.push_back(n);
  fs::remove_all(res);
  EXPECT_FALSE(whole.sequences.empty());
  EXPECT_EQ(report_to_json(rep), report_to_json(whole));
  EXPECT_EQ(report_to_markdown(rep), report_to_markdown(whole));
}

// report_to_json renders the per-sequence rows an element at a time (a document tree of all of
// them took ~40 KB per sequence); the text is what one nlohmann::ordered_json dump(2) gives.
TEST(StreamedEvaluation, ReportJsonIsTheWholeDocumentsDump) {
  using ojson = nlohmann::ordered_json;
  EvalReport rep;
  rep.protocol = "kitti";
  rep.settings = {{"gt", "dir with \"quotes\"\nand a newline"}, {"sequences", "3"}};
  auto row = [](const std::string& name, double v) {
    return MetricRow{name, {{"sAMOTA", v, MetricKind::Ratio},
                            {"IDS", 3, MetricKind::Count},
                            {"MOTP", std::numeric_limits<double>::quiet_NaN(), MetricKind::Value}}};
  };
  rep.classes = {row("Car", 0.5)};
  rep.aggregates = {row("All", 0.25)};
  for (int i = 0; i < 3; ++i) rep.sequences.push_back({"seq\t" + std::to_string(i), {row("Car", 0.1 * i), row("Pedestrian", 1.0 / 3)}});
  rep.sequences.push_back({"no rows", {}});
  rep.curves = {{"Car", "recall", {0.1, 0.2}, {{"sMOTA", {0.3, std::numeric_limits<double>::infinity()}}}}};
  rep.notes = {"a note"};

  auto num = [](double v) { return std::isfinite(v) ? ojson(v) : ojson(nullptr); };
  auto row_json = [&](const MetricRow& r) {
    ojson metrics = ojson::array();
    for (const auto& m : r.metrics) metrics.push_back({{"name", m.name}, {"value", num(m.value)}, {"kind", metric_kind_name(m.kind)}});
    return ojson{{"name", r.name}, {"metrics", metrics}};
  };
  ojson j;
  j["protocol"] = rep.protocol;
  ojson settings = ojson::object();
  for (const auto& [k, v] : rep.settings) settings[k] = v;
  j["settings"] = settings;
  j["classes"] = ojson::array();
  for (const auto& r : rep.classes) j["classes"].push_back(row_json(r));
  j["aggregates"] = ojson::array();
  for (const auto& r : rep.aggregates) j["aggregates"].push_back(row_json(r));
  j["sequences"] = ojson::array();
  for (const auto& sr : rep.sequences) {
    ojson rows = ojson::array();
    for (const auto& r : sr.rows) rows.push_back(row_json(r));
    j["sequences"].push_back({{"sequence", sr.sequence}, {"rows", rows}});
  }
  j["curves"] = ojson::array();
  for (const auto& c : rep.curves) {
    ojson xs = ojson::array();
    for (double x : c.x) xs.push_back(num(x));
    ojson series = ojson::array();
    for (const auto& [name, ys] : c.series) {
      ojson v = ojson::array();
      for (double y : ys) v.push_back(num(y));
      series.push_back({{"name", name}, {"values", v}});
    }
    j["curves"].push_back({{"row", c.row}, {"x_name", c.x_name}, {"x", xs}, {"series", series}});
  }
  j["notes"] = rep.notes;
  EXPECT_EQ(report_to_json(rep), j.dump(2) + "\n");
  rep.sequences.clear();
  j["sequences"] = ojson::array();
  EXPECT_EQ(report_to_json(rep), j.dump(2) + "\n");
}

}  // namespace nova
