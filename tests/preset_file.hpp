#pragma once
// A preset for one test: its sections under a KITTI class split, written to a scratch folder and
// loaded; and the one-line error a parser gives on it, the folder left out ("s.yaml: sim.x: ...").
#include <functional>
#include <string>

#include "error_of.hpp"
#include "scratch_dir.hpp"
#include "nova/data/preset.hpp"

namespace nova::testing {

inline const std::string kKittiSplit =
    "dataset: kitti\nclasses: [car, pedestrian, cyclist]\nbase: [car, cyclist]\nnovel: [pedestrian]\n";

// `f` of the preset `name` holding `sections` (under kKittiSplit).
template <class F>
auto with_preset(const std::string& name, const std::string& sections, F f) {
  ScratchDir d("preset_" + name);
  return f(load_preset(d.write(name, kKittiSplit + sections)));
}

// The message of the nova::Error that `f` throws on that preset ("" when none), starting "name: ".
inline std::string preset_error(const std::string& name, const std::string& sections,
                                const std::function<void(const DatasetPreset&)>& f) {
  ScratchDir d("preset_" + name);
  const std::string path = d.write(name, kKittiSplit + sections);
  const std::string e = error_of([&] { f(load_preset(path)); });
  return e.rfind(path, 0) == 0 ? name + e.substr(path.size()) : e;
}

}  // namespace nova::testing
