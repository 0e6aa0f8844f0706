// The single-axis symmetry check (analysis/single_axis.hpp) on simulated motion, at the truth:
// it must fire exactly when all rotation is about one axis and the IMU does not accelerate
// across it, whatever the rate does.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "camimu/analysis/single_axis.hpp"
#include "camimu/calib/step2.hpp"
#include "camimu/lie/so3.hpp"
#include "camimu/sim/sim_config.hpp"
#include "camimu/sim/simulate.hpp"

namespace camimu {
namespace {

struct Prepared {
  sim::SimDataset d;
  std::vector<StampedPose> poses;  // on the IMU clock base
  RateSeries rates;
  Step1State truth;
};

// Poses shifted by the clock base; per camera interval the mean gyro minus the true bias, as
// the pipeline's rate series has it.
Prepared prepare(const sim::SimConfig& s) {
  Prepared p;
  p.d = sim::simulate(s);
  const sim::Truth& t = p.d.truth;
  p.truth.q_imu_cam = t.q_imu_cam;
  p.truth.gyro_bias_radps = t.gyro_bias_radps;
  p.truth.time_offset_s = t.time_offset_s;
  const int64_t clock_ns = static_cast<int64_t>(std::llround(t.clock_offset_s * 1e9));
  const int64_t offset_ns = static_cast<int64_t>(std::llround(t.time_offset_s * 1e9));
  p.poses = p.d.trajectory.poses;
  for (auto& pose : p.poses) pose.t_ns += clock_ns;
  const auto& imu = p.d.imu.samples;
  size_t i = 0;
  for (size_t k = 0; k + 1 < p.poses.size(); ++k) {
    const int64_t a = p.poses[k].t_ns + offset_ns, b = p.poses[k + 1].t_ns + offset_ns;
    while (i < imu.size() && imu[i].t_ns < a) ++i;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    int n = 0;
    for (size_t j = i; j < imu.size() && imu[j].t_ns < b; ++j, ++n) sum += imu[j].gyro_radps;
    if (n == 0) continue;
    p.rates.t_s.push_back(1e-9 * static_cast<double>((a + b) / 2 - imu.front().t_ns));
    p.rates.gyro_radps.push_back(sum / n - t.gyro_bias_radps);
  }
  return p;
}

SingleAxisCheck run(const sim::SimConfig& s) {
  const Prepared p = prepare(s);
  return check_single_axis(p.rates, p.d.imu.samples, p.poses, p.truth, s.imu.gyro_noise_density_radps_sqrthz,
                           s.imu.accel_noise_density_mps2_sqrthz, s.camera.rotation_noise_deg * M_PI / 180.0, 3.0);
}

sim::SimConfig preset(const std::string& name) {
  sim::SimConfig s = sim::preset(name);
  s.duration_s = 30.0;
  return s;
}

// Both statistics are noise-normalised rms values, so a motion that only noise excites gives ~1
// (measured 0.93-1.0 on the presets); real excitation gives >= 100 here. The thresholds of 3
// (firing) and 10 (clearly excited) sit well between.
TEST(SingleAxis, ConstantRateIsTheSymmetry) {
  const SingleAxisCheck c = run(preset("constant-rate"));
  ASSERT_TRUE(c.analysed);
  EXPECT_LT(c.off_axis_rate_snr, 2.0);
  ASSERT_TRUE(c.cross_axis_accel_snr.has_value());
  EXPECT_LT(*c.cross_axis_accel_snr, 2.0);
  EXPECT_TRUE(c.symmetric);
  // The axis is the rate's direction (0.3, -0.4, 0.8)/|.| in the IMU frame (sign free).
  const Eigen::Vector3d expected = Eigen::Vector3d(0.3, -0.4, 0.8).normalized();
  EXPECT_GT(std::abs(c.axis_imu.dot(expected)), std::cos(0.01));
}

TEST(SingleAxis, HandHeldTranslationBreaksIt) {
  for (const char* name : {"yaw-only", "planar", "single-axis"}) {
    const SingleAxisCheck c = run(preset(name));
    ASSERT_TRUE(c.analysed) << name;
    EXPECT_LT(c.off_axis_rate_snr, 2.0) << name;  // one axis ...
    ASSERT_TRUE(c.cross_axis_accel_snr.has_value()) << name;
    EXPECT_GT(*c.cross_axis_accel_snr, 10.0) << name;  // ... but the IMU accelerates across it
    EXPECT_FALSE(c.symmetric) << name;
  }
}

TEST(SingleAxis, FullMotionIsNotSingleAxis) {
  const SingleAxisCheck c = run(preset("full"));
  ASSERT_TRUE(c.analysed);
  EXPECT_GT(c.off_axis_rate_snr, 10.0);
  EXPECT_FALSE(c.cross_axis_accel_snr.has_value());  // not needed with a second axis, not computed
  EXPECT_FALSE(c.symmetric);
}

// A turntable: varying rate about one axis, the IMU standing still. The rate change reveals the
// time offset, not the rotation about the axis: still the symmetry.
TEST(SingleAxis, StandingStillWithVaryingRateIsTheSymmetryToo) {
  sim::SimConfig s = preset("single-axis");
  s.motion.position_terms_m.clear();
  const SingleAxisCheck c = run(s);
  ASSERT_TRUE(c.analysed);
  EXPECT_TRUE(c.symmetric) << c.off_axis_rate_snr << " " << c.cross_axis_accel_snr.value_or(-1);
}

// The check is only as good as the noise it compares with: camera rotation noise 10x the stated
// one (0.1 deg, stated 0.01 deg) on a quiet accelerometer makes the symmetric motion look excited
// (measured ~9x); the true noise brings it back to ~1. The pipeline therefore passes the noise the
// rotation residuals show (Observability.ConstantRateWithUnderstatedCameraNoise).
TEST(SingleAxis, UnderstatedCameraNoiseHidesTheSymmetry) {
  sim::SimConfig s = preset("constant-rate");
  s.imu.accel_noise_density_mps2_sqrthz = 2e-4;
  s.camera.rotation_noise_deg = 0.1;
  const Prepared p = prepare(s);
  auto check = [&](double rotation_noise_deg) {
    return check_single_axis(p.rates, p.d.imu.samples, p.poses, p.truth, s.imu.gyro_noise_density_radps_sqrthz,
                             s.imu.accel_noise_density_mps2_sqrthz, rotation_noise_deg * M_PI / 180.0, 3.0);
  };
  const SingleAxisCheck understated = check(0.01), true_noise = check(0.1);
  ASSERT_TRUE(understated.cross_axis_accel_snr && true_noise.cross_axis_accel_snr);
  std::cout << "  cross-axis snr: stated noise " << *understated.cross_axis_accel_snr << ", true noise "
            << *true_noise.cross_axis_accel_snr << std::endl;
  EXPECT_GT(*understated.cross_axis_accel_snr, 3.0);
  EXPECT_FALSE(understated.symmetric);
  EXPECT_LT(*true_noise.cross_axis_accel_snr, 2.0);
  EXPECT_TRUE(true_noise.symmetric);
}

TEST(SingleAxis, TooFewIntervalsIsNotAnalysed) {
  RateSeries rates;
  const SingleAxisCheck c = check_single_axis(rates, {}, {}, Step1State{}, 1.7e-4, 2e-3, 1e-3);
  EXPECT_FALSE(c.analysed);
  EXPECT_FALSE(c.symmetric);
}

// sum_k R_k dv_k = (v_end - v_start) - g T: with the velocity back where it started, gravity comes
// out exactly, whatever the velocity did in between and however the body rotated.
TEST(MeanSpecificForceGravity, ExactWhenTheVelocityReturns) {
  const Eigen::Vector3d g(0.3, -1.2, -9.7);
  const Eigen::Quaterniond q_imu_cam(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()));
  const Eigen::Matrix3d R_imu_cam = q_imu_cam.toRotationMatrix();
  std::vector<TranslationInterval> iv;
  const int n = 50;
  std::vector<Eigen::Vector3d> v(n + 1);
  for (int k = 0; k <= n; ++k)
    v[k] = Eigen::Vector3d(std::sin(0.3 * k), std::cos(0.2 * k) - 1.0, 0.1 * std::sin(0.7 * k));
  v[n] = v[0];
  for (int k = 0; k < n; ++k) {
    TranslationInterval m;
    m.dt_s = 0.05 + 0.001 * (k % 7);
    const Eigen::Matrix3d R_wi = lie::exp(Eigen::Vector3d(0.1 * k, -0.05 * k, 0.02 * k));
    m.R_world_cam_i = R_wi * R_imu_cam;  // R_world_imu R_imu_cam
    m.dv = R_wi.transpose() * (v[k + 1] - v[k] - g * m.dt_s);
    iv.push_back(m);
  }
  EXPECT_LT((mean_specific_force_gravity(iv, q_imu_cam) - g).norm(), 1e-12);
}

}  // namespace
}  // namespace camimu
