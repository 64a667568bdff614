// write_track_mean_scores (tracker.output_score: track_mean): every box of a track gets the
// track's mean reported score, rounded to the nearest 1/64; tracks are (label, id) pairs as the
// protocol's per-class files make them; re-summing the rounded mean is exact.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "nova/core/error.hpp"
#include "nova/track/track_mean_scores.hpp"
#include "nova/track/tracker_config.hpp"

using namespace nova;

namespace {
TrackedObject obj(int id, double score, const std::string& label = "car") {
  TrackedObject o;
  o.track_id = id;
  o.det.label = label;
  o.det.score = score;
  return o;
}
}  // namespace

TEST(TrackMeanScores, EveryRowGetsItsTracksRoundedMean) {
  SequenceResult r;
  r.name = "0000";
  // Track 1 (car): 2.0, 3.1, 4.0 → mean 3.0333… → 194.13 / 64 → 194 / 64 = 3.03125.
  // Track 2 (car): 0.7 alone → 44.8 / 64 → 45 / 64 = 0.703125.
  // Track 1 as a pedestrian is another track: −1.0, −1.5 → −1.25 = −80 / 64 exactly.
  r.frames = {{obj(1, 2.0), obj(2, 0.7), obj(1, -1.0, "pedestrian")},
              {obj(1, 3.1), obj(1, -1.5, "pedestrian")},
              {},
              {obj(1, 4.0)}};
  write_track_mean_scores(r);
  EXPECT_EQ(r.frames[0][0].det.score, 3.03125);
  EXPECT_EQ(r.frames[1][0].det.score, 3.03125);
  EXPECT_EQ(r.frames[3][0].det.score, 3.03125);
  EXPECT_EQ(r.frames[0][1].det.score, 0.703125);
  EXPECT_EQ(r.frames[0][2].det.score, -1.25);
  EXPECT_EQ(r.frames[1][1].det.score, -1.25);
  // Ids and labels are untouched.
  EXPECT_EQ(r.frames[0][2].track_id, 1);
  EXPECT_EQ(r.frames[0][2].det.label, "pedestrian");
}

TEST(TrackMeanScores, ReSummingTheMeanIsExact) {
  // 0.7 thirty times: its plain running sum is 20.99999999999999 and the mean 0.6999999999999996,
  // which drifts again when re-averaged (the reference's behaviour). The rounded mean does not.
  SequenceResult r;
  for (int i = 0; i < 30; ++i) r.frames.push_back({obj(5, 0.7)});
  write_track_mean_scores(r);
  const double m = r.frames[0][0].det.score;
  EXPECT_EQ(m, 0.703125);
  double sum = 0;
  for (int i = 0; i < 30; ++i) sum += m;
  EXPECT_EQ(sum / 30, m);
}

TEST(TrackMeanScores, BadStepAndTheConfigKey) {
  SequenceResult r;
  EXPECT_THROW(write_track_mean_scores(r, 0.0), Error);
  const TrackerConfig frame = parse_tracker_config(YAML::Node(), "t.yaml");
  EXPECT_EQ(frame.output_score, OutputScore::Frame);  // online per-frame scores by default
  const TrackerConfig mean = parse_tracker_config(YAML::Load("output_score: track_mean"), "t.yaml");
  EXPECT_EQ(mean.output_score, OutputScore::TrackMean);
  EXPECT_NE(format_tracker_config(mean).find("output_score: track_mean"), std::string::npos);
  try {
    parse_tracker_config(YAML::Load("output_score: median"), "t.yaml");
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("t.yaml: tracker.output_score: expected frame or track_mean"),
              std::string::npos)
        << e.what();
  }
}
