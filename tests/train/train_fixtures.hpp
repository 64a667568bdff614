#pragma once
// Shared fixtures of the trainer tests: a synthetic labelled scene and a tiny seeded model folder.
#include <filesystem>
#include <string>

#include <unistd.h>

#include "nova/data/class_split.hpp"
#include "nova/data/detection.hpp"
#include "nova/train/scratch_model.hpp"
#include "nova/train/train_config.hpp"
#include "kitti_split_fixture.hpp"

namespace nova::train::testing {

using nova::testing::kitti_split;

// n cars in lanes 3 m apart moving +x 1 m/frame (lane 1 holds a pedestrian when n > 1), detections
// = GT + 0.1 m, one clutter box per frame.
inline Sequence scene(int n_objects, int n_frames, const std::string& name = "s") {
  Sequence s;
  s.name = name;
  s.num_frames = n_frames;
  s.has_gt = true;
  s.frames.resize(n_frames);
  s.gt.resize(n_frames);
  for (int t = 0; t < n_frames; ++t) {
    s.frames[t].index = t;
    for (int k = 0; k < n_objects; ++k) {
      const bool ped = k == 1;
      GtObject g;
      g.frame = t;
      g.track_id = 10 + k;
      g.type = ped ? "Pedestrian" : "Car";
      g.label = ped ? "pedestrian" : "car";
      g.box = ped ? Box3D{0.5 * t, 3.0 * k, 0.9, 0.8, 0.6, 1.7, 0.0} : Box3D{1.0 * t, 3.0 * k, 0.8, 4.0, 1.8, 1.6, 0.0};
      s.gt[t].push_back(g);
      Detection d;
      d.frame = t;
      d.box = g.box;
      d.box.x += 0.1;
      d.score = 5.0 + k;
      d.label = g.label;
      s.frames[t].detections.push_back(d);
    }
    Detection c;
    c.frame = t;
    c.box = Box3D{40, -20, 0.8, 4.0, 1.8, 1.6, 0.5};
    c.score = 0.5;
    c.label = "car";
    s.frames[t].detections.push_back(c);
  }
  return s;
}

inline ScratchArch tiny_arch() {
  ScratchArch a;
  a.hidden_size = 32;
  a.num_layers = 1;
  a.num_heads = 2;
  a.num_kv_heads = 1;
  a.intermediate_size = 64;
  a.vocab_size = 330;
  a.corpus_max_frame = 40;
  return a;
}

// A fresh temporary folder under the system temp dir, removed by the destructor.
struct TempDir {
  std::filesystem::path path;
  explicit TempDir(const std::string& tag) {
    path = std::filesystem::temp_directory_path() /
           ("nova_train_" + tag + "_" + std::to_string(::getpid()) + "_" + std::to_string(counter()++));
    std::filesystem::remove_all(path);
    std::filesystem::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
  std::string str(const std::string& sub = "") const { return sub.empty() ? path.string() : (path / sub).string(); }
  static int& counter() {
    static int c = 0;
    return c;
  }
};

}  // namespace nova::train::testing
