// Any rig (issue 17): pose glitches, poses faster than the IMU, sparse keyframes and the
// self-consistency check, end to end on simulated data with known truth.
//
// Tolerances. The targets: offset within 1 ms and rotation within 0.1 deg for 30 Hz poses
// with 0.1 deg noise and glitches (the offset sigma is ~0.3-0.4 ms there, measured), and within
// 3 sigma; 0.5 ms for 300 Hz poses over a 100 Hz IMU (sigma ~0.03 ms).
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "camimu/pipeline/calibrate.hpp"
#include "camimu/sim/simulate.hpp"
#include "support/sim_helpers.hpp"

namespace camimu {
namespace {

// The full preset with the camera's rate and pose noise of the case.
sim::SimConfig full_preset(double duration_s, double camera_rate_hz, double rotation_noise_deg,
                           double position_noise_m) {
  sim::SimConfig s = sim::preset("full");
  s.duration_s = duration_s;
  s.camera.rate_hz = camera_rate_hz;
  s.camera.rotation_noise_deg = rotation_noise_deg;
  s.camera.position_noise_m = position_noise_m;
  return s;
}

sim::SimConfig glitch_config(double outlier_fraction) {
  sim::SimConfig s = full_preset(60, 30, 0.1, sim::preset("full").camera.position_noise_m);
  s.camera.outlier_fraction = outlier_fraction;
  s.camera.outlier_rotation_deg = 10;
  s.camera.outlier_position_m = 0.3;
  s.camera.time_offset_s = 0.020;
  return s;
}

void expect_offset_and_rotation(const std::string& name, const CalibrationResult& r, const sim::Truth& t,
                                double max_offset_err_s, double max_rot_deg) {
  const double rot = test::rotation_error_deg(t.q_imu_cam, r.q_imu_cam);
  const double off = r.time_offset_s - t.time_offset_s;
  std::cout << "[" << name << "] status " << status_name(r.status) << ", rot err " << rot << " deg, offset err "
            << off * 1e3 << " ms (sigma " << (r.sigma.time_offset_s ? *r.sigma.time_offset_s * 1e3 : NAN)
            << "), rejected poses " << r.alignment.rejected_poses << std::endl;
  EXPECT_EQ(r.status, Status::ok);
  EXPECT_LE(std::abs(off), max_offset_err_s);
  EXPECT_LE(rot, max_rot_deg);
  ASSERT_TRUE(r.sigma.time_offset_s.has_value());
  EXPECT_LE(std::abs(off), 3 * *r.sigma.time_offset_s);
}

TEST(AnyRig, GlitchPosesCannotCaptureTheOffset) {
  for (double fraction : {25.0 / 1800, 50.0 / 1800}) {
    const sim::SimConfig s = glitch_config(fraction);
    const sim::SimDataset d = sim::simulate(s);
    const CalibrationResult r = calibrate_data(d.imu, d.trajectory, test::config_for_sim(s));
    expect_offset_and_rotation("glitches " + std::to_string(fraction), r, d.truth, 1e-3, 0.1);
    // Nearly every injected glitch is found (each moves a pose by 10 deg and 0.3 m; two adjacent
    // glitches can look like a plateau, measured: 26 of 29 and 52 of 56), and not more than were injected.
    EXPECT_GE(static_cast<double>(r.alignment.rejected_poses),
              0.85 * static_cast<double>(d.truth.outlier_indices.size()));
    EXPECT_LE(r.alignment.rejected_poses, d.truth.outlier_indices.size() + 3);
  }
}

TEST(AnyRig, GlitchesAndOneSecondOfDroppedPoses) {
  const sim::SimConfig s = glitch_config(25.0 / 1800);
  sim::SimDataset d = sim::simulate(s);
  const int64_t t0 = d.trajectory.poses.front().t_ns;
  std::vector<StampedPose> kept;
  for (const auto& p : d.trajectory.poses)
    if (p.t_ns - t0 < 30'000'000'000LL || p.t_ns - t0 >= 31'000'000'000LL) kept.push_back(p);
  ASSERT_LT(kept.size() + 25, d.trajectory.poses.size());
  d.trajectory.poses = kept;
  const CalibrationResult r = calibrate_data(d.imu, d.trajectory, test::config_for_sim(s));
  expect_offset_and_rotation("glitches + 1 s dropped", r, d.truth, 1e-3, 0.1);
}

TEST(AnyRig, PosesFasterThanTheImu) {
  sim::SimConfig s = full_preset(40, 300, 0.02, 0.0005);
  s.imu.rate_hz = 100;
  s.camera.time_offset_s = 0.010;
  const sim::SimDataset d = sim::simulate(s);
  const CalibrationResult r = calibrate_data(d.imu, d.trajectory, test::config_for_sim(s));
  expect_offset_and_rotation("300 Hz poses, 100 Hz IMU", r, d.truth, 0.5e-3, 0.1);
  ASSERT_TRUE(r.p_imu_cam_m && r.sigma.translation_m);
  EXPECT_TRUE(test::within_sigma(*r.p_imu_cam_m - d.truth.p_imu_cam_m, *r.sigma.translation_m, 3.0))
      << (*r.p_imu_cam_m - d.truth.p_imu_cam_m).transpose() << " sigma " << r.sigma.translation_m->transpose();
}

// Issue 18's simulated targets: 120 Hz motion capture with 0.5 mm / 0.05 deg noise, lever arm
// within 3 sigma and 3 mm (measured 0.10 mm; 2.64 mm with consecutive rows); 30 Hz SfM with
// 5 mm / 0.2 deg noise and free scale 0.03, scale within 2 % (measured 0.04 %).
TEST(AnyRig, MocapAt120HzLeverArm) {
  const sim::SimConfig s = full_preset(60, 120, 0.05, 0.0005);
  const sim::SimDataset d = sim::simulate(s);
  const CalibrationResult r = calibrate_data(d.imu, d.trajectory, test::config_for_sim(s));
  ASSERT_TRUE(r.p_imu_cam_m && r.sigma.translation_m);
  const Eigen::Vector3d err = *r.p_imu_cam_m - d.truth.p_imu_cam_m;
  std::cout << "[120 Hz mocap] lever arm error " << err.norm() * 1e3 << " mm, sigma "
            << r.sigma.translation_m->transpose() * 1e3 << " mm, rows over " << r.step2.interval_s << " s" << std::endl;
  EXPECT_EQ(r.status, Status::ok);
  EXPECT_LE(err.norm(), 0.003);
  EXPECT_TRUE(test::within_sigma(err, *r.sigma.translation_m, 3.0));
  EXPECT_GT(r.step2.poses_per_interval, 1u);
}

TEST(AnyRig, NoisySfmFreeScale) {
  sim::SimConfig s = full_preset(60, 30, 0.2, 0.005);
  s.trajectory_world.scale = 0.03;
  const sim::SimDataset d = sim::simulate(s);
  CalibrateConfig c = test::config_for_sim(s);
  c.solver.free_scale = true;
  const CalibrationResult r = calibrate_data(d.imu, d.trajectory, c);
  const double rel = r.scale / d.truth.scale - 1;
  std::cout << "[30 Hz SfM, free scale] scale error " << 100 * rel << " %, rows over " << r.step2.interval_s << " s"
            << std::endl;
  EXPECT_EQ(r.status, Status::ok);
  EXPECT_LE(std::abs(rel), 0.02);
  ASSERT_TRUE(r.sigma.scale.has_value());
  EXPECT_LE(std::abs(r.scale - d.truth.scale), 3 * *r.sigma.scale);
}

// The gyro-only estimates are written, and a clean run agrees with them.
TEST(AnyRig, GyroOnlyEstimatesAgreeOnCleanData) {
  sim::SimConfig s = sim::preset("full");
  s.duration_s = 30;
  const sim::SimDataset d = sim::simulate(s);
  const CalibrationResult r = calibrate_data(d.imu, d.trajectory, test::config_for_sim(s));
  ASSERT_TRUE(r.gyro_only.q_imu_cam.has_value());
  EXPECT_TRUE(r.gyro_only.consistent);
  EXPECT_LT(r.gyro_only.rotation_chi2, 14.16);
  EXPECT_LT(std::abs(r.gyro_only.time_offset_z), 3.0);
  EXPECT_TRUE(r.acceptance.agree);
  EXPECT_LT(r.acceptance.excess_ratio, 0.05);  // noise <= 5 % at the chosen window
  EXPECT_EQ(r.status, Status::ok);
}

}  // namespace
}  // namespace camimu
