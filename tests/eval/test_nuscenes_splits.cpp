// The embedded nuScenes scene lists against the devkit's facts (utils/splits.py): train / val /
// test hold 700 / 150 / 150 distinct scenes, 1000 together, each in scene-number order, with
// the devkit's first and last names; train_detect and train_track halve train; mini_val lies in
// val; the mini scenes span train and val; splits that are not built in are one-line errors that
// name --scenes.
#include <gtest/gtest.h>

#include <algorithm>
#include <iterator>
#include <set>
#include <string>
#include <vector>

#include "nova/core/error.hpp"
#include "nova/eval/nuscenes_splits.hpp"

using namespace nova;

namespace {

std::set<std::string> as_set(const std::vector<std::string>& v) { return {v.begin(), v.end()}; }

std::string error_of(const std::string& split) {
  try {
    nuscenes_split_scenes(split);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(NuScenesSplits, V1ListsHaveTheDevkitSizesAndAreDisjoint) {
  const auto train = nuscenes_split_scenes("train"), val = nuscenes_split_scenes("val"),
             test = nuscenes_split_scenes("test");
  EXPECT_EQ(train.size(), 700u);
  EXPECT_EQ(val.size(), 150u);
  EXPECT_EQ(test.size(), 150u);
  for (const auto* s : {&train, &val, &test}) {
    EXPECT_TRUE(std::is_sorted(s->begin(), s->end()));
    EXPECT_EQ(as_set(*s).size(), s->size());  // no repeats
  }
  std::set<std::string> all = as_set(train);
  all.insert(val.begin(), val.end());
  all.insert(test.begin(), test.end());
  EXPECT_EQ(all.size(), 1000u);  // the devkit asserts the same
  EXPECT_EQ(train.front(), "scene-0001");
  EXPECT_EQ(train.back(), "scene-1110");
  EXPECT_EQ(val.front(), "scene-0003");
  EXPECT_EQ(val.back(), "scene-1073");
  EXPECT_EQ(test.front(), "scene-0077");
  EXPECT_EQ(test.back(), "scene-1043");
  EXPECT_EQ(all.count("scene-0037"), 0u);  // one of the 110 numbers no v1.0 scene has
}

TEST(NuScenesSplits, MiniScenesComeFromTrainAndVal) {
  const auto train = as_set(nuscenes_split_scenes("train")), val = as_set(nuscenes_split_scenes("val"));
  for (const auto& s : nuscenes_split_scenes("mini_val")) EXPECT_EQ(val.count(s), 1u) << s;
  int in_train = 0, in_val = 0;
  for (const auto& s : nuscenes_split_scenes("mini_train")) {
    in_train += static_cast<int>(train.count(s));
    in_val += static_cast<int>(val.count(s));
  }
  EXPECT_EQ(in_train, 6);  // scene-0553 and scene-0796 of mini_train are val scenes
  EXPECT_EQ(in_val, 2);
  EXPECT_EQ(nuscenes_split_scenes("mini").size(), 10u);
}

TEST(NuScenesSplits, TrainDetectAndTrainTrackHalveTrain) {
  // The devkit: train = sorted(set(train_detect + train_track)), 350 + 350 scenes.
  const auto train = nuscenes_split_scenes("train"), detect = nuscenes_split_scenes("train_detect"),
             track = nuscenes_split_scenes("train_track");
  EXPECT_EQ(detect.size(), 350u);
  EXPECT_EQ(track.size(), 350u);
  EXPECT_TRUE(std::is_sorted(detect.begin(), detect.end()));
  EXPECT_TRUE(std::is_sorted(track.begin(), track.end()));
  std::vector<std::string> both;
  std::set_union(detect.begin(), detect.end(), track.begin(), track.end(), std::back_inserter(both));
  EXPECT_EQ(both, train);  // disjoint (the sizes add up) and together train
  EXPECT_EQ(detect.front(), "scene-0001");
  EXPECT_EQ(detect.back(), "scene-1105");
  EXPECT_EQ(track.front(), "scene-0004");
  EXPECT_EQ(track.back(), "scene-1110");
  EXPECT_EQ(as_set(detect).count("scene-0382"), 1u);  // the devkit's lone detect scene among 0376–0419
  EXPECT_EQ(as_set(track).count("scene-0328"), 1u);
}

TEST(NuScenesSplits, OtherSplitsNeedSceneNames) {
  EXPECT_NE(error_of("train_trak").find("others need --scenes"), std::string::npos);
  EXPECT_NE(error_of("vall").find("unknown nuScenes split 'vall'"), std::string::npos);
  EXPECT_EQ(error_of("val"), "");
  EXPECT_NO_THROW(check_nuscenes_split_version("val", "v1.0-trainval"));
  EXPECT_THROW(check_nuscenes_split_version("test", "v1.0-trainval"), Error);
}
