#pragma once
// The KITTI class split the tests share: configs/kitti.yaml's classes, aliases and the NOVA
// paper's Base / Novel split, written out so a test does not depend on reading the preset.
#include "nova/data/class_split.hpp"

namespace nova::testing {

inline ClassSplit kitti_split() {
  return ClassSplit({"car", "pedestrian", "cyclist"},
                    {{"van", "car"}, {"truck", "car"}, {"tram", "car"}, {"person_sitting", "pedestrian"}},
                    {"car", "cyclist"}, {"pedestrian"});
}

}  // namespace nova::testing
