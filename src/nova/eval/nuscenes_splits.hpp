#pragma once
// nuScenes split names → scene names (the devkit's utils/splits.py). nova embeds mini_train,
// mini_val, mini, the v1.0 train / val / test lists (700 / 150 / 150 scenes) and train's halves
// train_detect / train_track (350 + 350); any other split takes its scene names from
// `nova eval --scenes`, which nova then checks against the database.
#include <string>
#include <vector>

namespace nova {

// Scene names of a built-in split, in scene-number order; throws nova::Error for any other
// split, saying to pass --scenes.
std::vector<std::string> nuscenes_split_scenes(const std::string& split);

// The devkit's split ↔ version check: mini_* needs a *mini version, train/val a *trainval one,
// test a *test one. Throws nova::Error when they do not fit; custom splits (any other name with
// an explicit scene list) are accepted with any version.
void check_nuscenes_split_version(const std::string& split, const std::string& version);

}  // namespace nova
