#include "nova/eval/nuscenes_splits.hpp"

#include <algorithm>
#include <cstdio>
#include <utility>

#include "nova/core/error.hpp"

namespace nova {

namespace {

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// The v1.0 train / val / test scene lists (nuscenes-devkit utils/splits.py: 700 / 150 / 150
// scenes, 1000 together) as inclusive ranges of scene numbers: {a, b} = scene-a ... scene-b.
using SceneRange = std::pair<int, int>;
const SceneRange kTrain[] = {
    {1, 2}, {4, 11}, {19, 34}, {41, 76}, {120, 135}, {138, 139}, {149, 152}, {154, 155}, {157, 168},
    {170, 185}, {187, 188}, {190, 196}, {199, 200}, {202, 204}, {206, 214}, {218, 220}, {222, 222},
    {224, 264}, {283, 306}, {315, 318}, {321, 321}, {323, 324}, {328, 328}, {347, 386}, {388, 403},
    {405, 408}, {410, 459}, {461, 465}, {467, 469}, {471, 472}, {474, 480}, {499, 502}, {504, 515},
    {517, 518}, {525, 539}, {541, 546}, {566, 566}, {568, 568}, {570, 578}, {580, 580}, {582, 600},
    {639, 679}, {681, 681}, {683, 689}, {695, 698}, {700, 701}, {703, 719}, {726, 728}, {730, 731},
    {733, 741}, {744, 744}, {746, 747}, {749, 752}, {757, 765}, {767, 769}, {786, 787}, {789, 792},
    {803, 806}, {808, 813}, {815, 817}, {819, 822}, {847, 856}, {858, 858}, {860, 866}, {868, 873},
    {875, 878}, {880, 880}, {882, 903}, {945, 945}, {947, 947}, {949, 949}, {952, 953}, {955, 961},
    {975, 984}, {988, 992}, {994, 1025}, {1044, 1058}, {1074, 1102}, {1104, 1110}};
const SceneRange kVal[] = {
    {3, 3}, {12, 18}, {35, 36}, {38, 39}, {92, 110}, {221, 221}, {268, 278}, {329, 332}, {344, 346},
    {519, 524}, {552, 565}, {625, 627}, {629, 630}, {632, 638}, {770, 771}, {775, 775}, {777, 778},
    {780, 784}, {794, 800}, {802, 802}, {904, 917}, {919, 931}, {962, 963}, {966, 969}, {971, 972},
    {1059, 1073}};
const SceneRange kTest[] = {
    {77, 91}, {111, 119}, {140, 140}, {142, 148}, {265, 266}, {279, 282}, {307, 314}, {333, 343},
    {481, 498}, {547, 551}, {601, 604}, {606, 624}, {827, 831}, {833, 842}, {844, 846}, {932, 933},
    {935, 943}, {1026, 1043}};

// train_detect (350 scenes, the same file); train_track is the rest of train (350 more):
// the devkit builds train as the sorted union of the two.
const SceneRange kTrainDetect[] = {
    {1, 2}, {41, 76}, {161, 168}, {170, 176}, {190, 196}, {199, 200}, {202, 204}, {206, 214},
    {254, 264}, {283, 306}, {315, 318}, {321, 321}, {323, 324}, {347, 375}, {382, 382}, {420, 439},
    {457, 459}, {461, 465}, {467, 469}, {471, 472}, {474, 480}, {566, 566}, {568, 568}, {570, 578},
    {580, 580}, {582, 583}, {665, 679}, {681, 681}, {683, 689}, {739, 741}, {744, 744}, {746, 747},
    {749, 752}, {757, 765}, {767, 769}, {868, 873}, {875, 878}, {880, 880}, {882, 903}, {945, 945},
    {947, 947}, {949, 949}, {952, 953}, {955, 961}, {975, 984}, {988, 991}, {1011, 1025},
    {1074, 1102}, {1104, 1105}};

template <std::size_t N>
std::vector<std::string> expand(const SceneRange (&ranges)[N]) {
  std::vector<std::string> out;
  char name[16];
  for (const auto& [first, last] : ranges)
    for (int k = first; k <= last; ++k) {
      std::snprintf(name, sizeof name, "scene-%04d", k);
      out.emplace_back(name);
    }
  return out;
}

}  // namespace

std::vector<std::string> nuscenes_split_scenes(const std::string& split) {
  if (split == "mini_train")
    return {"scene-0061", "scene-0553", "scene-0655", "scene-0757",
            "scene-0796", "scene-1077", "scene-1094", "scene-1100"};
  if (split == "mini_val") return {"scene-0103", "scene-0916"};
  if (split == "mini") {
    return {"scene-0061", "scene-0103", "scene-0553", "scene-0655", "scene-0757",
            "scene-0796", "scene-0916", "scene-1077", "scene-1094", "scene-1100"};
  }
  if (split == "train") return expand(kTrain);
  if (split == "val") return expand(kVal);
  if (split == "test") return expand(kTest);
  if (split == "train_detect") return expand(kTrainDetect);
  if (split == "train_track") {
    const std::vector<std::string> detect = expand(kTrainDetect);
    std::vector<std::string> out;
    for (auto& name : expand(kTrain))  // both lists are sorted
      if (!std::binary_search(detect.begin(), detect.end(), name)) out.push_back(std::move(name));
    return out;
  }
  throw Error("unknown nuScenes split '" + split +
              "' (built in: mini_train, mini_val, mini, train, val, test, train_detect, train_track; others need "
              "--scenes)");
}

void check_nuscenes_split_version(const std::string& split, const std::string& version) {
  auto fail = [&] {
    throw Error("nuScenes split '" + split + "' is not compatible with version '" + version + "'");
  };
  if (split == "train" || split == "val" || split == "train_detect" || split == "train_track") {
    if (!ends_with(version, "trainval")) fail();
  } else if (split == "mini_train" || split == "mini_val" || split == "mini") {
    if (!ends_with(version, "mini")) fail();
  } else if (split == "test") {
    if (!ends_with(version, "test")) fail();
  }
}

}  // namespace nova
