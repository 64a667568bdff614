#pragma once
// Shared check of the streamed-dataset tests: a SequenceSource (DatasetFormat::open) hands out
// what the whole-set read() gives — names, frame counts, every detection and GT object.
#include <gtest/gtest.h>

#include <vector>

#include "nova/data/sequence_source.hpp"

namespace nova::testing {

inline void expect_source_matches_read(SequenceSource& source, const std::vector<Sequence>& whole) {
  ASSERT_EQ(source.size(), whole.size());
  for (size_t i = 0; i < whole.size(); ++i) {
    EXPECT_EQ(source.name(i), whole[i].name);
    EXPECT_EQ(source.num_frames(i), whole[i].num_frames);
    const Sequence s = source.read(i);
    ASSERT_EQ(s.frames.size(), whole[i].frames.size()) << s.name;
    ASSERT_EQ(s.gt.size(), whole[i].gt.size()) << s.name;
    for (size_t t = 0; t < s.frames.size(); ++t) {
      ASSERT_EQ(s.frames[t].detections.size(), whole[i].frames[t].detections.size()) << s.name << " frame " << t;
      for (size_t k = 0; k < s.frames[t].detections.size(); ++k) {
        EXPECT_EQ(s.frames[t].detections[k].box, whole[i].frames[t].detections[k].box);
        EXPECT_EQ(s.frames[t].detections[k].score, whole[i].frames[t].detections[k].score);
        EXPECT_EQ(s.frames[t].detections[k].label, whole[i].frames[t].detections[k].label);
      }
    }
    for (size_t t = 0; t < s.gt.size(); ++t) {
      ASSERT_EQ(s.gt[t].size(), whole[i].gt[t].size()) << s.name << " frame " << t;
      for (size_t k = 0; k < s.gt[t].size(); ++k) {
        EXPECT_EQ(s.gt[t][k].track_id, whole[i].gt[t][k].track_id);
        EXPECT_EQ(s.gt[t][k].box, whole[i].gt[t][k].box);
      }
    }
  }
}

}  // namespace nova::testing
