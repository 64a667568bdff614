#include "nova/eval/numpy_sum.hpp"

#include <algorithm>

namespace nova {

namespace {

constexpr std::size_t kLeaf = 128;     // numpy's PW_BLOCKSIZE
constexpr std::size_t kBuffer = 8192;  // numpy's default ufunc buffer size (NPY_BUFSIZE)

// numpy's pairwise_sum on one buffer.
double pairwise(const double* a, std::size_t n) {
  if (n < 8) {
    double res = 0.0;
    for (std::size_t i = 0; i < n; ++i) res += a[i];
    return res;
  }
  if (n <= kLeaf) {
    double r[8];
    for (int j = 0; j < 8; ++j) r[j] = a[j];
    std::size_t i = 8;
    for (; i < n - (n % 8); i += 8)
      for (int j = 0; j < 8; ++j) r[j] += a[i + j];
    double res = ((r[0] + r[1]) + (r[2] + r[3])) + ((r[4] + r[5]) + (r[6] + r[7]));
    for (; i < n; ++i) res += a[i];
    return res;
  }
  std::size_t n2 = n / 2;
  n2 -= n2 % 8;
  const double left = pairwise(a, n2);
  const double right = pairwise(a + n2, n - n2);
  return left + right;
}

}  // namespace

double numpy_sum(const double* a, std::size_t n) {
  double total = 0.0;  // np.add.reduce starts from the identity
  for (std::size_t at = 0; at < n; at += kBuffer) total += pairwise(a + at, std::min(kBuffer, n - at));
  return total;
}

NumpySumStream::NumpySumStream() { buffer_.reserve(kBuffer); }

void NumpySumStream::push(double v) {
  ++count_;
  buffer_.push_back(v);
  if (buffer_.size() == kBuffer) {
    total_ += pairwise(buffer_.data(), buffer_.size());
    buffer_.clear();
  }
}

double NumpySumStream::sum() const { return total_ + pairwise(buffer_.data(), buffer_.size()); }

}  // namespace nova
