#pragma once
// The matmul peak a benchmark compares itself with, measured in the same run at the GEMM shapes
// the measured code runs (not at one large square product, which flatters the machine: small-row
// products reach a fraction of it). Used by `nova bench lm` and `nova bench train`.
#include <string>
#include <vector>

#include <torch/torch.h>

namespace nova::cli {

// y[rows, out] = x[rows, in] · W[out, in]ᵀ — F::linear's layout, the one every model layer uses.
struct GemmShape {
  std::string what;
  int64_t rows = 0, in = 0, out = 0;
  double count = 1;  // how many such products per unit of work (per pair, per token, ...)
  double flops() const { return count * 2.0 * static_cast<double>(rows) * in * out; }
};

// Best GFLOP/s of F::linear at `g` in `dtype`: warmed up, best of `repeats` measurements of at
// least 50 ms each (small shapes take microseconds), at the current torch thread count.
double linear_gflops(const GemmShape& g, torch::ScalarType dtype, int repeats = 5);

// The peak at a mix of shapes: Σ flops_i / Σ (flops_i / peak_i) — the rate of a program that runs
// exactly these products, each at its own best measured speed. Prints one line per shape
// ("  what  [rows x in] x [in x out]  GFLOP/s") under `title` when `title` is not empty.
double shape_peak_gflops(const std::vector<GemmShape>& shapes, torch::ScalarType dtype, const std::string& title,
                         int repeats = 5);

// "42.0 % of the peak at these shapes", or, above 100 %, a plain statement that the peak
// measurement was wrong (a share over 100 % is never a result).
std::string share_of_peak(double gflops, double peak_gflops);

}  // namespace nova::cli
