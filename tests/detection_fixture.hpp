#pragma once
// Test detections and frames, made one way in every module's tests. A detection is built by
// naming what differs from a KITTI-like default, so a call says what each number is:
//   det("car").at(10, 0)                             a car at x = 10 m, y = 0 (z = -0.8)
//   det("pedestrian").at(5, 2).score(0.9).frame(3)
//   det("car").at(1, -2, 0.5).size(4, 2, 1.5).yaw(0.25)
// Defaults: a car-like label (car, van, truck, bus) gets a 4.2 × 1.8 × 1.6 m box, any other a
// person-sized 0.8 × 0.6 × 1.7 m one; centre z = -0.8 m (KITTI LiDAR frame), yaw 0, score 5
// (PointRCNN-like), frame 0. A file whose scenes share other defaults keeps them in one constant,
//   const DetectionMaker kBox = det().at(0, 0, 0).size(4, 2, 1.5).score(1.0);
// and writes kBox.at(x, 0).label("pedestrian").
#include <string>
#include <utility>
#include <vector>

#include "nova/data/detection.hpp"

namespace nova::testing {

class DetectionMaker {
 public:
  explicit DetectionMaker(std::string label) {
    const bool car_like = label == "car" || label == "van" || label == "truck" || label == "bus";
    d_.box = car_like ? Box3D{0, 0, -0.8, 4.2, 1.8, 1.6, 0} : Box3D{0, 0, -0.8, 0.8, 0.6, 1.7, 0};
    d_.label = std::move(label);
    d_.score = 5.0;
  }
  // Centre [m]; the two-argument form keeps z.
  DetectionMaker at(double x, double y) const { return with([&](Detection& d) { d.box.x = x, d.box.y = y; }); }
  DetectionMaker at(double x, double y, double z) const {
    return with([&](Detection& d) { d.box.x = x, d.box.y = y, d.box.z = z; });
  }
  DetectionMaker size(double l, double w, double h) const {  // [m]
    return with([&](Detection& d) { d.box.l = l, d.box.w = w, d.box.h = h; });
  }
  DetectionMaker yaw(double radians) const { return with([&](Detection& d) { d.box.yaw = radians; }); }
  DetectionMaker score(double s) const { return with([&](Detection& d) { d.score = s; }); }
  DetectionMaker frame(int f) const { return with([&](Detection& d) { d.frame = f; }); }
  DetectionMaker label(const std::string& l) const { return with([&](Detection& d) { d.label = l; }); }  // box kept

  operator Detection() const { return d_; }  // NOLINT: a maker stands where a Detection goes
  Detection get() const { return d_; }

 private:
  template <class F>
  DetectionMaker with(F change) const {
    DetectionMaker copy = *this;
    change(copy.d_);
    return copy;
  }
  Detection d_;
};

inline DetectionMaker det(std::string label = "car") { return DetectionMaker(std::move(label)); }

inline Frame frame(int index, std::vector<Detection> detections) {
  Frame f;
  f.index = index;
  f.detections = std::move(detections);
  return f;
}

}  // namespace nova::testing
