// The shared dense Hungarian solver: on random matrices (n <= m <= 6, ties included) it gives a
// one-to-one assignment of every row whose cost equals the brute-force minimum over all
// injections; a hand-worked 3 x 3 case; a wide 1 x m row takes its cheapest column.
#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <numeric>
#include <random>
#include <set>
#include <vector>

#include "nova/core/hungarian.hpp"

using nova::hungarian_rows_le_cols;

namespace {

// Minimum over every injective map rows → columns, by enumerating column permutations.
double brute_force_min(const std::vector<double>& c, int n, int m) {
  std::vector<int> cols(m);
  std::iota(cols.begin(), cols.end(), 0);
  double best = std::numeric_limits<double>::infinity();
  do {
    double s = 0;
    for (int i = 0; i < n; ++i) s += c[static_cast<size_t>(i) * m + cols[i]];
    best = std::min(best, s);
  } while (std::next_permutation(cols.begin(), cols.end()));
  return best;
}

}  // namespace

TEST(Hungarian, HandWorkedThreeByThree) {
  // All three row minima (1, 0.5, 1) are in column 1; the optimum is (0,1) + (1,0) + (2,2) = 5.
  const std::vector<double> c = {4, 1, 3,
                                 2, 0.5, 5,
                                 3, 1, 2};
  EXPECT_EQ(hungarian_rows_le_cols(c, 3, 3), (std::vector<int>{1, 0, 2}));
}

TEST(Hungarian, WideRowTakesItsCheapestColumn) {
  EXPECT_EQ(hungarian_rows_le_cols({5, -2, 7, -1}, 1, 4), std::vector<int>{1});
}

TEST(Hungarian, MatchesBruteForceOnRandomMatrices) {
  std::mt19937 rng(12345);
  int cases = 0;
  for (int n = 1; n <= 6; ++n)
    for (int m = n; m <= 6; ++m)
      for (int trial = 0; trial < 40; ++trial) {
        std::vector<double> c(static_cast<size_t>(n) * m);
        // Small integers make ties common; negative costs are allowed.
        std::uniform_int_distribution<int> v(-3, 6);
        for (double& x : c) x = v(rng);
        const std::vector<int> a = hungarian_rows_le_cols(c, n, m);
        ASSERT_EQ(a.size(), static_cast<size_t>(n));
        std::set<int> used;
        double s = 0;
        for (int i = 0; i < n; ++i) {
          ASSERT_GE(a[i], 0);
          ASSERT_LT(a[i], m);
          EXPECT_TRUE(used.insert(a[i]).second) << "column used twice";
          s += c[static_cast<size_t>(i) * m + a[i]];
        }
        EXPECT_DOUBLE_EQ(s, brute_force_min(c, n, m)) << n << " x " << m << " trial " << trial;
        ++cases;
      }
  EXPECT_EQ(cases, 21 * 40);
}
