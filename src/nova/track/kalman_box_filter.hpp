#pragma once
// Constant-velocity Kalman filter on a 3D box, AB3DMOT's motion model (docs/design.md Appendix A):
//   state x = [x, y, z, yaw, l, w, h, vx, vy, vz]   (m, rad, m/frame), dt = 1 frame
//   measurement z = [x, y, z, yaw, l, w, h]
//   F: position += velocity; H: the first 7 state entries.
//   P0 = diag(10·1₇, 10⁴·1₃), Q = diag(1₇, 0.01·1₃), R = I₇, initial velocity 0.
// The update uses the Joseph form P = (I−KH)P(I−KH)ᵀ + KRKᵀ (as filterpy), which keeps P symmetric.
#include <array>

#include "nova/core/box3d.hpp"

namespace nova {

struct KalmanNoise {
  std::array<double, 10> p0 = {10, 10, 10, 10, 10, 10, 10, 1e4, 1e4, 1e4};
  std::array<double, 10> q = {1, 1, 1, 1, 1, 1, 1, 0.01, 0.01, 0.01};
  std::array<double, 7> r = {1, 1, 1, 1, 1, 1, 1};
};

class KalmanBoxFilter {
 public:
  static constexpr int kN = 10, kM = 7;
  using State = std::array<double, kN>;
  using Cov = std::array<double, kN * kN>;  // row-major

  KalmanBoxFilter() = default;
  KalmanBoxFilter(const Box3D& box, const KalmanNoise& noise);

  void predict();  // x ← F x, P ← F P Fᵀ + Q; yaw wrapped to [−π, π)
  // Standard update with measurement `box` (yaw taken as given; see correct_orientation).
  void update(const Box3D& box);

  Box3D box() const;  // the state's box [x..h]
  const State& state() const { return x_; }
  const Cov& covariance() const { return p_; }
  double& yaw() { return x_[3]; }
  double velocity(int axis) const { return x_[7 + axis]; }

 private:
  State x_{};
  Cov p_{};
  KalmanNoise noise_;
};

// AB3DMOT's orientation correction before an update: wrap both angles to [−π, π); when they differ
// by more than 90° and less than 270°, flip the state's yaw by π (the detector confused front and
// back); when they then differ by ≥ 270°, shift the state's yaw by ±2π so the innovation is acute.
void correct_orientation(double& state_yaw, double& observed_yaw);

}  // namespace nova
