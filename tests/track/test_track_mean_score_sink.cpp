// data/track_mean_score_sink.hpp, the streamed `output_score: track_mean` of nova track (issue 14),
// gives what write_track_mean_scores gives on the sequence held whole, to the bit, and passes
// frames on as soon as their tracks have ended.
#include <gtest/gtest.h>

#include <map>
#include <random>

#include "error_of.hpp"
#include "nova/data/track_mean_score_sink.hpp"
#include "nova/track/track_mean_scores.hpp"

using namespace nova;

namespace {

// Keeps what it is given; counts the frames that arrived before end_sequence.
class CollectingSink : public ResultSink {
 public:
  std::vector<SequenceResult> results;
  long frames_before_end = 0;
  void begin_sequence(const std::string& name) override { results.push_back({name, {}}); }
  void add_frame(const std::vector<TrackedObject>& objects) override { results.back().frames.push_back(objects); }
  void end_sequence() override {}
  void commit() override {}
};

// Tracks with random lifetimes, gaps, labels that change mid-track and scores with long tails of
// decimals (so that the sums' order matters).
SequenceResult random_sequence(unsigned seed, int frames) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> score(-3, 3);
  SequenceResult r;
  r.name = "s" + std::to_string(seed);
  r.frames.resize(frames);
  int next_id = 1;
  for (int start = 0; start < frames; ++start)
    for (int n = std::uniform_int_distribution<int>(0, 2)(rng); n > 0; --n) {
      const int id = next_id++;
      const int length = std::uniform_int_distribution<int>(1, 40)(rng);
      std::string label = rng() % 2 ? "car" : "pedestrian";
      for (int t = start; t < std::min(frames, start + length); ++t) {
        if (rng() % 7 == 0) continue;             // not reported this frame (lost)
        if (rng() % 31 == 0) label = "cyclist";   // a class switch: another (label, id) track
        TrackedObject o;
        o.track_id = id;
        o.det.frame = t;
        o.det.label = label;
        o.det.raw_label = "raw";
        o.det.score = score(rng);
        o.det.box = {1.0 * t, 0.5 * id, 0, 4, 2, 1.5, 0.1};
        if (rng() % 2) o.det.box2d = Box2D{1, 2, 3, 4};
        o.det.alpha = 0.25;
        o.det.gt_id = id % 5 - 1;
        r.frames[t].push_back(o);
      }
    }
  return r;
}

void expect_same(const SequenceResult& a, const SequenceResult& b) {
  ASSERT_EQ(a.name, b.name);
  ASSERT_EQ(a.frames.size(), b.frames.size());
  for (size_t t = 0; t < a.frames.size(); ++t) {
    ASSERT_EQ(a.frames[t].size(), b.frames[t].size()) << "frame " << t;
    for (size_t k = 0; k < a.frames[t].size(); ++k) {
      const TrackedObject &x = a.frames[t][k], &y = b.frames[t][k];
      EXPECT_EQ(x.track_id, y.track_id);
      EXPECT_EQ(x.det.score, y.det.score) << "frame " << t << " track " << x.track_id;
      EXPECT_EQ(x.det.box, y.det.box);
      EXPECT_EQ(x.det.label, y.det.label);
      EXPECT_EQ(x.det.raw_label, y.det.raw_label);
      EXPECT_EQ(x.det.box2d, y.det.box2d);
      EXPECT_EQ(x.det.frame, y.det.frame);
      EXPECT_EQ(x.det.gt_id, y.det.gt_id);
    }
  }
}

// The ids reported after frame t: what the tracker still holds alive then.
std::vector<int> alive_after(const SequenceResult& r, size_t t) {
  std::vector<int> ids;
  for (size_t u = t + 1; u < r.frames.size(); ++u)
    for (const auto& o : r.frames[u]) ids.push_back(o.track_id);
  return ids;
}

}  // namespace

TEST(TrackMeanScoreSink, EqualsWriteTrackMeanScoresOnTheWholeSequence) {
  for (unsigned seed = 1; seed <= 5; ++seed) {
    CollectingSink inner;
    TrackMeanScoreSink sink(inner, kTrackMeanScoreStep);
    std::vector<SequenceResult> expected;
    for (unsigned s = 0; s < 3; ++s) {  // several sequences through one sink
      const SequenceResult r = random_sequence(seed * 10 + s, 200);
      sink.write(r);
      expected.push_back(r);
      write_track_mean_scores(expected.back());
    }
    ASSERT_EQ(inner.results.size(), expected.size());
    for (size_t s = 0; s < expected.size(); ++s) expect_same(inner.results[s], expected[s]);
  }
}

TEST(TrackMeanScoreSink, PassesFramesOnOnceTheirTracksHaveEnded) {
  const SequenceResult r = random_sequence(42, 3000);
  CollectingSink inner;
  TrackMeanScoreSink sink(inner, kTrackMeanScoreStep);
  sink.begin_sequence(r.name);
  size_t most_waiting = 0;
  for (size_t t = 0; t < r.frames.size(); ++t) {
    sink.add_frame(r.frames[t]);
    sink.end_tracks_except(alive_after(r, t));
    most_waiting = std::max(most_waiting, t + 1 - inner.results.back().frames.size());
  }
  sink.end_sequence();
  SequenceResult expected = r;
  write_track_mean_scores(expected);
  expect_same(inner.results.back(), expected);
  // Tracks live at most 40 frames here: frames wait for their tracks, not for the sequence's end.
  EXPECT_LE(most_waiting, 41u);
}

TEST(TrackMeanScoreSink, ATrackReportedAfterItEndedIsAnError) {
  CollectingSink inner;
  TrackMeanScoreSink sink(inner, kTrackMeanScoreStep);
  sink.begin_sequence("s");
  TrackedObject o, alive;
  o.track_id = 3;
  o.det.label = "car";
  alive.track_id = 4;
  alive.det.label = "car";
  sink.add_frame({o, alive});
  sink.end_tracks_except({4});  // the frame waits for track 4, so track 3's boxes are still spooled
  EXPECT_EQ(nova::testing::error_of([&] { sink.add_frame({o}); }), "track-mean scores: track 3 reported after it ended");
}
