// Tests of step 2's fit statistic (calib/step2_fit.hpp) on rows drawn with a known noise.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <Eigen/Geometry>
#include <vector>

#include "camimu/calib/step2_fit.hpp"
#include "support/random.hpp"

namespace camimu {
namespace {

constexpr double kDensity = 2e-3;        // m/s^2/sqrt(Hz)
constexpr double kPositionNoise = 1e-3;  // m per axis

// A chain of n rows (pose k -> k + 1) of lengths cycling through 0.1, 0.2, 0.4 s, seen through
// the inputs' white noise times `level`: the accelerometer's (density kDensity, drawn at 40
// substeps per row and integrated once and twice with the midpoint rule) and each pose's
// (kPositionNoise per axis). The motion is p(t) = motion_m sin(pi t + axis) per axis (the IMU
// integrals hold it exactly), the positions are written in units of 1 / `unit` metres (x1000:
// millimetres) and read as metres, the rows' start rotations are random, and `solved_v_mps`
// scales random velocity errors standing in for a solve's (the statistic must not see them).
struct Rows {
  std::vector<Eigen::Vector3d> rv, rp;
  std::vector<Eigen::Matrix3d> R;
  std::vector<double> dt_s;
  std::vector<size_t> pose_i, pose_j;
  std::vector<Eigen::Vector3d> displacement;
  Step2FitRows view() const { return {rv, rp, R, dt_s, pose_i, pose_j, displacement, 1.0}; }
};

Rows chain(size_t n, double level, uint64_t seed, double solved_v_mps = 0, double motion_m = 0, double unit = 1) {
  std::mt19937_64 rng(seed);
  const double lengths[3] = {0.1, 0.2, 0.4};
  auto p_true = [&](double t) -> Eigen::Vector3d {
    return Eigen::Vector3d(std::sin(M_PI * t), std::sin(M_PI * t + 1), std::sin(M_PI * t + 2)) * motion_m;
  };
  auto v_true = [&](double t) -> Eigen::Vector3d {
    return Eigen::Vector3d(std::cos(M_PI * t), std::cos(M_PI * t + 1), std::cos(M_PI * t + 2)) * motion_m * M_PI;
  };
  std::vector<double> t(n + 1, 0.0);
  for (size_t k = 0; k < n; ++k) t[k + 1] = t[k] + lengths[k % 3];
  std::vector<Eigen::Vector3d> p(n + 1), v(n + 1);
  for (size_t k = 0; k <= n; ++k) {
    p[k] = unit * p_true(t[k]) + test::random_vec(rng, level * unit * kPositionNoise);
    v[k] = v_true(t[k]) + test::random_vec(rng, solved_v_mps);
  }
  Rows r;
  for (size_t k = 0; k < n; ++k) {
    const double T = lengths[k % 3], h = T / 40;
    // World-frame IMU velocity and position increments over the row: the motion's, plus noise.
    Eigen::Vector3d dv = v_true(t[k + 1]) - v_true(t[k]), dp = p_true(t[k + 1]) - p_true(t[k]) - v_true(t[k]) * T;
    for (int m = 0; m < 40; ++m) {
      const Eigen::Vector3d a = test::random_vec(rng, level * kDensity / std::sqrt(h));
      dv += a * h;
      dp += a * h * (T - (m + 0.5) * h);
    }
    const Eigen::Matrix3d R =
        Eigen::Quaterniond(Eigen::Vector4d(test::random_vec(rng, 1.0).homogeneous()).normalized()).toRotationMatrix();
    // R_i r_v = v_j - v_i - dv, R_i r_p = p_j - p_i - v_i T - dp (gravity left out).
    r.rv.push_back(R.transpose() * (v[k + 1] - v[k] - dv));
    r.rp.push_back(R.transpose() * (p[k + 1] - p[k] - v[k] * T - dp));
    r.R.push_back(R);
    r.dt_s.push_back(T);
    r.pose_i.push_back(k);
    r.pose_j.push_back(k + 1);
    r.displacement.push_back(p[k + 1] - p[k]);
  }
  return r;
}

// With the noise the model names, the ratio is 1 within its own sigma (0.562 / sqrt(3000 / tau),
// tau ~ 1-2 as consecutive values share a row); 4 sigma fails with probability < 1e-4. Joining 8
// rows it is 1 as well, its values overlapping (tau ~ 8: within 4 of its own, wider sigma).
TEST(Step2Fit, RatioNearOneAtTheModelledNoise) {
  const Rows r = chain(3000, 1.0, 1);
  const Step2Fit f = step2_fit(r.view(), kDensity, kPositionNoise, 0.0, 9.81);
  ASSERT_TRUE(f.computed);
  EXPECT_EQ(f.rows, 2999u);
  EXPECT_LT(f.correlation_time, 3.0);
  EXPECT_NEAR(f.ratio_sigma, 0.562 / std::sqrt(2999.0 / f.correlation_time), 1e-12);
  EXPECT_NEAR(f.ratio, 1.0, 4 * f.ratio_sigma);
  EXPECT_LE(f.ratio, f.bound);
  const Step2Fit f8 = step2_fit(r.view(), kDensity, kPositionNoise, 0.0, 9.81, 8);
  ASSERT_TRUE(f8.computed);
  EXPECT_EQ(f8.rows, 2985u);  // two composites of 8 rows start at rows 0 .. 3000 - 16
  EXPECT_GT(f8.correlation_time, 3.0);
  EXPECT_NEAR(f8.ratio, 1.0, 4 * f8.ratio_sigma);
}

// The velocities a solve puts into the rows cancel in every value: rows with random velocities of
// 1 m/s (500x the rows' noise) give the same ratio to rounding.
TEST(Step2Fit, SolvedVelocitiesDoNotEnter) {
  const Rows a = chain(600, 1.0, 5), b = chain(600, 1.0, 5, 1.0);
  for (size_t span : {1, 4}) {
    const Step2Fit fa = step2_fit(a.view(), kDensity, kPositionNoise, 0.0, 9.81, span);
    const Step2Fit fb = step2_fit(b.view(), kDensity, kPositionNoise, 0.0, 9.81, span);
    EXPECT_NEAR(fa.ratio, fb.ratio, 1e-9 * fa.ratio) << span;
  }
}

// The ratio follows the residuals' level: 3x the noise reads 3 (same 4-sigma tolerance, x3).
TEST(Step2Fit, RatioScalesWithTheResiduals) {
  const Rows r = chain(3000, 3.0, 2);
  const Step2Fit f = step2_fit(r.view(), kDensity, kPositionNoise, 0.0, 9.81);
  EXPECT_NEAR(f.ratio, 3.0, 3 * 4 * f.ratio_sigma);
}

// The scale the values ask for, with no solve: 1 for positions in metres, 1000 for positions in
// kilometres read as metres (x0.001), each within 4 of its sigma; the motion (1 m at 0.5 Hz) is
// seen by the IMU either way.
TEST(Step2Fit, ScaleAskedFollowsThePositionsUnit) {
  const Rows metres = chain(3000, 1.0, 6, 0.0, 1.0), km = chain(3000, 1.0, 6, 0.0, 1.0, 1e-3);
  const Step2Fit f = step2_fit(metres.view(), kDensity, kPositionNoise, 0.0, 9.81);
  ASSERT_GT(f.scale_fit_sigma, 0.0);
  EXPECT_NEAR(f.scale_fit, 1.0, 4 * f.scale_fit_sigma);
  EXPECT_NEAR(f.ratio, 1.0, 4 * f.ratio_sigma);
  const Step2Fit g = step2_fit(km.view(), kDensity, 1e-3 * kPositionNoise, 0.0, 9.81);
  ASSERT_GT(g.scale_fit_sigma, 0.0);
  EXPECT_NEAR(g.scale_fit, 1000.0, 4 * g.scale_fit_sigma);
  EXPECT_LT(g.scale_fit_sigma, 100.0);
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
