#include "gemm_peak.hpp"

#include <chrono>
#include <cstdio>

#include <torch/torch.h>  // also what puts this file into libnova_lm.so (apps/nova/CMakeLists.txt)

namespace nova::cli {

namespace {
using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }
}  // namespace

double linear_gflops(const GemmShape& g, torch::ScalarType dtype, int repeats) {
  torch::NoGradGuard ng;
  const auto x = torch::randn({g.rows, g.in}).to(dtype), w = torch::randn({g.out, g.in}).to(dtype);
  torch::nn::functional::linear(x, w);  // warm-up: oneDNN primitive creation, thread pool
  double best = 0;
  for (int i = 0; i < repeats; ++i) {
    const auto t0 = Clock::now();
    int n = 0;
    double s = 0;
    do {
      auto y = torch::nn::functional::linear(x, w);
      ++n;
      s = seconds_since(t0);
    } while (s < 0.05);
    best = std::max(best, 2.0 * static_cast<double>(g.rows) * g.in * g.out * n / s / 1e9);
  }
  return best;
}

double shape_peak_gflops(const std::vector<GemmShape>& shapes, torch::ScalarType dtype, const std::string& title,
                         int repeats) {
  double flops = 0, best_time = 0;
  if (!title.empty()) std::printf("%s\n", title.c_str());
  for (const GemmShape& g : shapes) {
    const double rate = linear_gflops(g, dtype, repeats);
    flops += g.flops();
    best_time += g.flops() / rate;
    if (!title.empty())
      std::printf("  %-22s [%lld x %lld] x [%lld x %lld]  %8.1f GFLOP/s\n", g.what.c_str(),
                  static_cast<long long>(g.rows), static_cast<long long>(g.in), static_cast<long long>(g.in),
                  static_cast<long long>(g.out), rate);
  }
  return best_time > 0 ? flops / best_time : 0;
}

std::string share_of_peak(double gflops, double peak_gflops) {
  char buf[128];
  const double share = peak_gflops > 0 ? 100.0 * gflops / peak_gflops : 0;
  if (share > 100.0)
    std::snprintf(buf, sizeof buf, "above the measured peak (%.0f %%): the peak measurement is wrong", share);
  else
    std::snprintf(buf, sizeof buf, "%.1f %% of the peak at these shapes", share);
  return buf;
}

}  // namespace nova::cli
