// calib/residual_correlation.hpp: integrated autocorrelation times of score series.
#include <gtest/gtest.h>

#include <random>

#include "camimu/calib/residual_correlation.hpp"

namespace camimu {
namespace {

std::vector<double> ar1(double phi, size_t n, uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<double> x(n);
  double v = 0;
  for (auto& e : x) e = v = phi * v + g(rng);
  return x;
}

// The same estimator with every lag sum done directly (the reference for the FFT path).
double direct_tau(const std::vector<double>& in) {
  const size_t n = in.size();
  double mean = 0;
  for (double x : in) mean += x;
  mean /= static_cast<double>(n);
  std::vector<double> s(n);
  double c0 = 0;
  for (size_t k = 0; k < n; ++k) c0 += (s[k] = in[k] - mean) * s[k];
  double tau = 1.0;
  for (size_t l = 1; l <= n / 4; ++l) {
    double c = 0;
    for (size_t k = 0; k + l < n; ++k) c += s[k] * s[k + l];
    tau += 2.0 * c / c0;
    if (static_cast<double>(l) >= 5.0 * tau) break;
  }
  return std::max(1.0, tau);
}

// An AR(1) series has tau = (1 + phi) / (1 - phi); the Sokal estimate's relative standard
// deviation is about sqrt(2 (2M + 1) / N) with M ~ 5 tau: 6 % for phi = 0.9 over 10^5 values,
// so 20 % is more than 3 of them. White noise: tau 1 (never below).
TEST(ResidualCorrelation, Ar1MatchesTheory) {
  EXPECT_NEAR(integrated_autocorrelation_time(ar1(0.0, 100000, 1)), 1.0, 0.05);
  EXPECT_NEAR(integrated_autocorrelation_time(ar1(0.9, 100000, 2)), 19.0, 0.2 * 19.0);
}

// Beyond the direct lags the sums come from the FFT: the same value as all-direct sums (phi
// 0.98, tau ~ 99, runs to ~500 lags).
TEST(ResidualCorrelation, FftLagsEqualDirectSums) {
  const std::vector<double> x = ar1(0.98, 20000, 3);
  const double tau = integrated_autocorrelation_time(x);
  EXPECT_GT(5 * tau, 256.0);  // the FFT path was taken
  EXPECT_NEAR(tau, direct_tau(x), 1e-9 * tau);
}

// The direct lags summed four at a time keep each lag's own order of additions: the same bits as
// one lag at a time, for lengths whose last block of lags is short (n / 4 = 10, 11, 12, 13 lags)
// and for a series of MH_01's length whose window runs to ~200 lags (phi 0.95, tau ~ 39).
TEST(ResidualCorrelation, DirectLagsInFoursEqualOneAtATime) {
  for (const size_t n : {40u, 45u, 50u, 53u, 3637u})
    for (const double phi : {0.0, 0.5, 0.9}) {
      const std::vector<double> x = ar1(phi, n, static_cast<uint32_t>(n));
      EXPECT_EQ(integrated_autocorrelation_time(x), direct_tau(x)) << "n " << n << ", phi " << phi;
    }
  const std::vector<double> x = ar1(0.95, 3637, 7);
  EXPECT_EQ(integrated_autocorrelation_time(x), direct_tau(x));
}

TEST(ResidualCorrelation, ScoreSeriesClipsAndNamesColumns) {
  ScoreSeries s;
  s.names = {"a", "b"};
  Eigen::MatrixXd J = Eigen::MatrixXd::Identity(2, 2);
  for (int k = 0; k < 100; ++k) s.add(J, Eigen::Vector2d(k % 2 ? 10.0 : -10.0, 0.5), 3.0);
  EXPECT_NEAR(s.scores.front().norm(), 3.0, 1e-12);  // clipped to the loss scale
  const auto tau = s.correlation_times();
  ASSERT_EQ(tau.size(), 2u);
  EXPECT_DOUBLE_EQ(tau.at("a"), 1.0);  // alternating sign: negative correlation, never below 1
}

}  // namespace
}  // namespace camimu
