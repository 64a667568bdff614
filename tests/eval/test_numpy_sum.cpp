// numpy's float64 summation (pairwise within 8192-value buffers, the buffers added in order), on
// an array and streamed one value at a time: both must give numpy's bits.
#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <random>

#include "nova/eval/numpy_sum.hpp"
#include "nova/eval/score_runs.hpp"

namespace nova {
namespace {

// ((i * 7919) mod 1000) / 7 + 0.1: every value exactly what numpy computes for the same formula.
std::vector<double> values(std::size_t n) {
  std::vector<double> v(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = static_cast<double>((i * 7919) % 1000) / 7.0 + 0.1;
  return v;
}

// Golden sums from numpy 1.24: np.sum(((np.arange(n) * 7919) % 1000).astype(float) / 7.0 + 0.1).
// A plain left-to-right sum differs in the last digits for n >= 100 (e.g. 71457.14285714262 at 1000);
// one pairwise tree over all values differs at 8193 (585423.8714285714) and 50000.
const std::vector<std::pair<std::size_t, double>> kNumpySums = {
    {5, 456.21428571428567},     {100, 7017.142857142857},   {1000, 71457.14285714286},
    {8192, 585359.7714285713},   {8193, 585423.8714285713},  {20000, 1429142.857142857},
    {50000, 3572857.142857143}};

TEST(NumpySum, ArrayEqualsNumpy) {
  for (const auto& [n, golden] : kNumpySums) {
    const auto v = values(n);
    EXPECT_EQ(numpy_sum(v.data(), v.size()), golden) << n;
  }
}

TEST(NumpySum, StreamEqualsNumpy) {
  for (const auto& [n, golden] : kNumpySums) {
    NumpySumStream spool;
    for (double x : values(n)) spool.push(x);
    EXPECT_EQ(spool.size(), n);
    EXPECT_EQ(spool.sum(), golden) << n;
  }
  NumpySumStream empty;
  EXPECT_EQ(empty.sum(), 0.0);
}

TEST(NumpySum, StreamEqualsArrayOnRandomLengths) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0, 2);
  for (std::size_t n : {129u, 1023u, 8191u, 8200u, 33333u}) {
    std::vector<double> v(n);
    for (double& x : v) x = u(rng);
    NumpySumStream spool;
    for (double x : v) spool.push(x);
    EXPECT_EQ(spool.sum(), numpy_sum(v.data(), n)) << n;
  }
}

TEST(DescendingScoreRuns, RanksEqualTheSortedList) {
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> u(0, 40);
  std::vector<double> all;
  DescendingScoreRuns runs;
  for (int i = 0; i < 10000; ++i) {  // more than one merge batch
    const double s = u(rng) / 8.0;
    all.push_back(s);
    runs.add(s);
  }
  std::sort(all.begin(), all.end(), std::greater<double>());
  ASSERT_EQ(runs.count(), static_cast<long>(all.size()));
  for (long i = 0; i < runs.count(); i += 37) EXPECT_EQ(runs.at(i), all[static_cast<std::size_t>(i)]) << i;
  EXPECT_EQ(runs.at(runs.count() - 1), all.back());
  EXPECT_LE(runs.runs().size(), 41u);  // one run per distinct score
  runs.add(100.0);  // adding after a lookup
  EXPECT_EQ(runs.at(0), 100.0);
  EXPECT_EQ(runs.count(), 10001);
}

}  // namespace
}  // namespace nova
