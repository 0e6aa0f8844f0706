// Tests of step 2's fit statistic (calib/step2_fit.hpp) on rows drawn with a known noise.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "camimu/calib/step2_fit.hpp"
#include "support/random.hpp"

namespace camimu {
namespace {

constexpr double kDensity = 2e-3;        // m/s^2/sqrt(Hz)
constexpr double kPositionNoise = 1e-3;  // m per axis

struct Rows {
  std::vector<Eigen::Vector3d> rv, rp;
  std::vector<double> dt_s;
  std::vector<size_t> pose_i;
};

// n independent rows of lengths cycling through 0.1, 0.2, 0.4 s (all 0.2 s unless `mixed`), each
// [r_v, r_p] per axis drawn from Sigma_T (the header's model) times `level`.
Rows white_rows(size_t n, double level, uint64_t seed, bool mixed = true) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  Rows r;
  const double lengths[3] = {0.1, 0.2, 0.4};
  for (size_t k = 0; k < n; ++k) {
    const double T = mixed ? lengths[k % 3] : 0.2, sa2 = kDensity * kDensity;
    const double a = sa2 * T, b = sa2 * T * T / 2, c = sa2 * T * T * T / 3 + 2 * kPositionNoise * kPositionNoise;
    const double l11 = std::sqrt(a), l21 = b / l11, l22 = std::sqrt(c - l21 * l21);
    Eigen::Vector3d v, p;
    for (int ax = 0; ax < 3; ++ax) {
      const double z1 = n01(rng), z2 = n01(rng);
      v(ax) = level * l11 * z1;
      p(ax) = level * (l21 * z1 + l22 * z2);
    }
    r.rv.push_back(v);
    r.rp.push_back(p);
    r.dt_s.push_back(T);
    r.pose_i.push_back(k);
  }
  return r;
}

// With the noise the model names, the ratio is 1 within its own sigma: 0.379 / sqrt(3000) =
// 0.0069 for 3000 independent rows; 4 sigma (0.028) fails with probability < 1e-4.
TEST(Step2Fit, RatioNearOneAtTheModelledNoise) {
  const Rows r = white_rows(3000, 1.0, 1);
  const Step2Fit f = step2_fit(r.rv, r.rp, r.dt_s, r.pose_i, kDensity, kPositionNoise, 0.0, 9.81);
  ASSERT_TRUE(f.computed);
  EXPECT_NEAR(f.ratio_sigma, 0.379 / std::sqrt(3000.0), 0.2 * 0.379 / std::sqrt(3000.0));  // tau ~ 1
  EXPECT_NEAR(f.ratio, 1.0, 4 * f.ratio_sigma);
  EXPECT_LE(f.ratio, f.bound);
  EXPECT_EQ(f.rows, 3000u);
  // The expected levels are those of the median row length (0.2 s).
  EXPECT_NEAR(f.expected_velocity_mps, kDensity * std::sqrt(0.2), 1e-12);
}

// The ratio follows the residuals' level: 3x the noise reads 3 (same 4-sigma tolerance, x3).
TEST(Step2Fit, RatioScalesWithTheResiduals) {
  const Rows r = white_rows(3000, 3.0, 2);
  const Step2Fit f = step2_fit(r.rv, r.rp, r.dt_s, r.pose_i, kDensity, kPositionNoise, 0.0, 9.81);
  EXPECT_NEAR(f.ratio, 3.0, 3 * 4 * f.ratio_sigma);
}

// Rows that share their noise (a moving sum over 8 rows, as overlapping rows do) count as fewer:
// tau ~ 8 (within 40 %, Sokal's window on 4000 values), so the sigma is ~ sqrt(8) times larger,
// and the ratio stays 1 (the moving sum of 8 unit normals divided by sqrt(8) is unit normal).
TEST(Step2Fit, CorrelatedRowsWidenTheRatioSigma) {
  const Rows w = white_rows(4007, 1.0, 3, false);
  Rows r;
  for (size_t k = 0; k + 8 <= w.rv.size(); ++k) {
    Eigen::Vector3d v = Eigen::Vector3d::Zero(), p = Eigen::Vector3d::Zero();
    for (size_t j = k; j < k + 8; ++j) {
      v += w.rv[j];
      p += w.rp[j];
    }
    r.rv.push_back(v / std::sqrt(8.0));
    r.rp.push_back(p / std::sqrt(8.0));
    r.dt_s.push_back(0.2);
    r.pose_i.push_back(k);
  }
  const Step2Fit f = step2_fit(r.rv, r.rp, r.dt_s, r.pose_i, kDensity, kPositionNoise, 0.0, 9.81);
  EXPECT_GT(f.correlation_time, 8 * 0.6);
  EXPECT_LT(f.correlation_time, 8 * 1.4);
  EXPECT_GT(f.ratio_sigma, 2.0 * 0.379 / std::sqrt(static_cast<double>(r.rv.size())));
  // 4 of its own (wider) sigma.
  EXPECT_NEAR(f.ratio, 1.0, 4 * f.ratio_sigma);
}

// The density from the accelerometer's block means: white noise of 2e-3 m/s^2/sqrt(Hz) at 200 Hz
// on a smooth motion (1 m/s^2 at 0.5 Hz, whose third difference over 40 ms is 1e-4 m/s^2 against
// the noise's 0.045): within 5 % (the smallest of four estimates, each from the MAD of 2500-20000
// values, relative sd <= 1.6 %: the minimum sits at most ~2.5 sd low).
TEST(Step2Fit, AccelNoiseDensityFromSamples) {
  std::mt19937_64 rng(4);
  std::vector<ImuSample> imu;
  const double rate = 200, sigma = kDensity * std::sqrt(rate);
  for (int k = 0; k < 20000; ++k) {
    ImuSample s;
    s.t_ns = static_cast<int64_t>(k * 5e6);
    const double t = k / rate;
    s.accel_mps2 = Eigen::Vector3d(std::sin(M_PI * t), std::cos(M_PI * t), 9.81) + test::random_vec(rng, sigma);
    imu.push_back(s);
  }
  EXPECT_NEAR(accel_noise_density_from_samples(imu), kDensity, 0.05 * kDensity);
  EXPECT_EQ(accel_noise_density_from_samples({}), 0.0);
}

}  // namespace
}  // namespace camimu
