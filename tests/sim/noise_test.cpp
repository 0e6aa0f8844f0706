// Determinism for a seed, white-noise and random-walk statistics, saturation and gaps.
#include <gtest/gtest.h>

#include <cmath>

#include "camimu/sim/body_state.hpp"
#include "camimu/sim/simulate.hpp"
#include "sim_test_util.hpp"

namespace camimu::sim {
namespace {

TEST(SimNoise, DeterministicForASeed) {
  SimConfig c = preset("full");
  c.duration_s = 5.0;
  c.camera.outlier_fraction = 0.1;
  c.camera.drop_fraction = 0.1;
  const SimDataset a = simulate(c), b = simulate(c);
  ASSERT_EQ(a.imu.samples.size(), b.imu.samples.size());
  for (size_t i = 0; i < a.imu.samples.size(); ++i) {
    EXPECT_EQ(a.imu.samples[i].gyro_radps, b.imu.samples[i].gyro_radps);
    EXPECT_EQ(a.imu.samples[i].accel_mps2, b.imu.samples[i].accel_mps2);
  }
  ASSERT_EQ(a.trajectory.poses.size(), b.trajectory.poses.size());
  for (size_t i = 0; i < a.trajectory.poses.size(); ++i)
    EXPECT_EQ(a.trajectory.poses[i].p_world_cam, b.trajectory.poses[i].p_world_cam);
  c.seed = 2;
  const SimDataset other = simulate(c);
  EXPECT_NE(other.imu.samples[10].gyro_radps, a.imu.samples[10].gyro_radps);
}

// Discrete white-noise sigma = density * sqrt(rate). 60 s at 200 Hz gives 12001 samples per
// axis, so the sample std has a relative spread of 1/sqrt(2N) ~ 0.65 %; 5 % is > 7 sigma.
TEST(SimNoise, WhiteNoiseStatistics) {
  SimConfig c = test::noise_free("full", 60.0);
  c.imu.gyro_noise_density_radps_sqrthz = 1e-3;
  c.imu.accel_noise_density_mps2_sqrthz = 2e-2;
  c.imu.gyro_bias_radps = Eigen::Vector3d(0.01, -0.02, 0.03);
  const SimDataset d = simulate(c);
  const double sigma_g = 1e-3 * std::sqrt(200.0), sigma_a = 2e-2 * std::sqrt(200.0);
  Eigen::Array3d sum_g = Eigen::Array3d::Zero(), sum_sq_g = sum_g, sum_sq_a = sum_g;
  for (const auto& m : d.imu.samples) {
    const BodyState s = body_state(c, static_cast<double>(m.t_ns - c.imu.start_ns) * 1e-9);
    const Eigen::Array3d eg = (m.gyro_radps - s.omega_imu_radps - c.imu.gyro_bias_radps).array();
    const Eigen::Array3d ea = (m.accel_mps2 - s.specific_force_imu_mps2).array();
    sum_g += eg;
    sum_sq_g += eg * eg;
    sum_sq_a += ea * ea;
  }
  const double n = static_cast<double>(d.imu.samples.size());
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(std::sqrt(sum_sq_g[i] / n) / sigma_g, 1.0, 0.05) << i;
    EXPECT_NEAR(std::sqrt(sum_sq_a[i] / n) / sigma_a, 1.0, 0.05) << i;
    EXPECT_LT(std::abs(sum_g[i] / n), 5.0 * sigma_g / std::sqrt(n)) << i;
  }
  EXPECT_EQ(d.truth.gyro_bias_radps, c.imu.gyro_bias_radps);  // constant bias reported exactly
}

// Without white noise, gyro - omega is the bias; its per-step increments have std
// walk density * sqrt(dt). The truth bias is the mean of the walked bias.
TEST(SimNoise, RandomWalkStatistics) {
  SimConfig c = test::noise_free("still", 60.0);
  c.imu.gyro_random_walk_radps2_sqrthz = 1e-3;
  c.imu.accel_random_walk_mps3_sqrthz = 1e-2;
  const SimDataset d = simulate(c);
  const double dt = 1.0 / 200.0;
  double sum_sq = 0.0;
  Eigen::Vector3d mean_bias = Eigen::Vector3d::Zero();
  const auto& m = d.imu.samples;
  for (size_t i = 0; i < m.size(); ++i) {
    mean_bias += m[i].gyro_radps;  // omega = 0 for still
    if (i > 0) sum_sq += (m[i].gyro_radps - m[i - 1].gyro_radps).squaredNorm();
  }
  mean_bias /= static_cast<double>(m.size());
  EXPECT_NEAR(std::sqrt(sum_sq / (3.0 * static_cast<double>(m.size() - 1))) / (1e-3 * std::sqrt(dt)), 1.0, 0.05);
  EXPECT_LT((mean_bias - d.truth.gyro_bias_radps).norm(), 1e-12);
  EXPECT_GT(d.truth.accel_bias_mps2.norm(), 0.0);
}

TEST(SimNoise, SaturationClips) {
  SimConfig c = test::noise_free("full", 20.0);
  c.imu.gyro_saturation_radps = 1.0;
  c.imu.accel_saturation_mps2 = 9.0;
  const SimDataset d = simulate(c);
  bool clipped = false;
  for (const auto& m : d.imu.samples) {
    EXPECT_LE(m.gyro_radps.cwiseAbs().maxCoeff(), 1.0);
    EXPECT_LE(m.accel_mps2.cwiseAbs().maxCoeff(), 9.0);
    clipped = clipped || m.gyro_radps.cwiseAbs().maxCoeff() == 1.0;
  }
  EXPECT_TRUE(clipped);
}

TEST(SimNoise, GapsDropSamplesAndAreReported) {
  SimConfig c = test::noise_free("full", 20.0);
  c.imu.gaps = {{5.0, 0.5}, {12.0, 1.0}};
  const SimDataset d = simulate(c);
  EXPECT_EQ(d.truth.dropped_imu_samples, 100u + 200u);
  EXPECT_EQ(d.imu.samples.size(), 4001u - 300u);
  ASSERT_EQ(d.imu.gaps.size(), 2u);
  EXPECT_EQ(d.imu.gaps[0].start_ns, c.imu.start_ns + 4'995'000'000);
  EXPECT_EQ(d.imu.gaps[0].end_ns, c.imu.start_ns + 5'500'000'000);
  EXPECT_EQ(d.imu.gaps[1].end_ns - d.imu.gaps[1].start_ns, 1'005'000'000);
  for (const auto& m : d.imu.samples) {
    const double t = static_cast<double>(m.t_ns - c.imu.start_ns) * 1e-9;
    EXPECT_FALSE(t >= 5.0 && t < 5.5);
  }
}

}  // namespace
}  // namespace camimu::sim
