// Residual norm statistics (lib/camimu/core/residual_stats.hpp) against a full sort: the order
// statistics come from selection, so they must be the sorted values exactly.
#include "camimu/core/residual_stats.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

namespace {

using camimu::norm_statistics;
using Eigen::Vector3d;

TEST(ResidualStats, OrderStatisticsAreTheSortedValues) {
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 1.0);
  for (const size_t n : {size_t{1}, size_t{2}, size_t{7}, size_t{100}, size_t{1001}}) {
    SCOPED_TRACE(n);
    std::vector<Vector3d> r(n);
    for (Vector3d& v : r) v = Vector3d(noise(rng), noise(rng), noise(rng));
    std::vector<double> sorted;
    for (const Vector3d& v : r) sorted.push_back(2.5 * v.norm());
    std::sort(sorted.begin(), sorted.end());
    const camimu::ResidualStats s = norm_statistics(r, 2.5);
    EXPECT_EQ(s.count, n);
    const double median = n % 2 ? sorted[n / 2] : 0.5 * (sorted[n / 2 - 1] + sorted[n / 2]);
    EXPECT_EQ(s.median, median);
    EXPECT_EQ(s.p95, sorted[static_cast<size_t>(std::ceil(0.95 * static_cast<double>(n))) - 1]);
    EXPECT_EQ(s.max, sorted.back());
    double sum = 0, sum_sq = 0;
    for (const Vector3d& v : r) sum += 2.5 * v.norm(), sum_sq += std::pow(2.5 * v.norm(), 2);
    EXPECT_DOUBLE_EQ(s.mean, sum / static_cast<double>(n));
    EXPECT_DOUBLE_EQ(s.rms, std::sqrt(sum_sq / static_cast<double>(n)));
  }
  EXPECT_EQ(norm_statistics({}).count, 0u);
}

}  // namespace
