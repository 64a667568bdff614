#pragma once
// numpy's float64 summation (np.sum, np.mean, pandas' Series.sum), on an array and on a sequence
// handed in one value at a time. numpy reduces in buffers of 8192 elements: each buffer is
// pairwise-summed (8 accumulators up to 128 elements, halving above) and the buffers' sums are
// added in order (checked against numpy 1.24: a single pairwise tree differs from np.sum in the
// last bit for n > 8192). The nuScenes devkit's MOTP is such a sum over every match distance of a
// class in all scenes, so a streamed evaluation needs only one buffer to reproduce it to the bit.
#include <cstddef>
#include <vector>

namespace nova {

// np.sum of n float64 values.
double numpy_sum(const double* values, std::size_t n);

// np.sum of every value pushed, in push order, holding one 8192-value buffer.
class NumpySumStream {
 public:
  NumpySumStream();
  void push(double v);
  std::size_t size() const { return count_; }
  double sum() const;

 private:
  std::vector<double> buffer_;
  double total_ = 0;  // sum of the full buffers so far
  std::size_t count_ = 0;
};

}  // namespace nova
