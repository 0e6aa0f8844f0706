// End to end in memory: camimu::sim::simulate -> calibrate_data -> compare with the known truth.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>

#include "camimu/pipeline/calibrate.hpp"
#include "camimu/sim/sim_config.hpp"
#include "camimu/sim/simulate.hpp"
#include "support/paths.hpp"
#include "support/sim_helpers.hpp"
#include "support/stamped_between.hpp"

namespace camimu {
namespace {

using test::rotation_error_axes_deg;
using test::rotation_error_deg;

struct Errors {
  double rot_deg = 0, offset_s = 0, trans_m = 0;
};

Errors report(const std::string& name, const CalibrationResult& r, const sim::Truth& t) {
  Errors e;
  e.rot_deg = rotation_error_deg(t.q_imu_cam, r.q_imu_cam);
  e.offset_s = r.time_offset_s - t.time_offset_s;
  e.trans_m = r.p_imu_cam_m ? (*r.p_imu_cam_m - t.p_imu_cam_m).norm() : NAN;
  std::cout << "[" << name << "] status " << status_name(r.status) << ", rot err " << e.rot_deg << " deg, offset err "
            << e.offset_s * 1e3 << " ms, trans err " << e.trans_m * 1e3 << " mm, scale " << r.scale << " (truth "
            << t.scale << "), clock_offset_s " << r.clock_offset_s << std::endl;
  return e;
}

sim::SimConfig full_preset(double duration_s = 60.0) {
  sim::SimConfig s = sim::preset("full");
  s.duration_s = duration_s;
  return s;
}

// Offsets anywhere in +-0.5 s must be recovered with the correct sign (default window +-1 s).
// 0.5 ms: with EuRoC-like noise the offset sigma is ~0.05 ms on 30 s of full motion, so 0.5 ms is
// > 5 sigma while a sign error (2 x offset) or a one-IMU-sample error (5 ms) fails it clearly.
void check_offset(double offset_s) {
  sim::SimConfig s = full_preset(30.0);
  s.camera.time_offset_s = offset_s;
  const sim::SimDataset d = sim::simulate(s);
  const CalibrationResult r = calibrate_data(d.imu, d.trajectory, test::config_for_sim(s));
  const Errors e = report("offset " + std::to_string(offset_s), r, d.truth);
  EXPECT_EQ(r.status, Status::ok);
  EXPECT_NEAR(r.time_offset_s, offset_s, 0.5e-3);
  EXPECT_EQ(r.clock_offset_s, 0.0);
  EXPECT_LT(e.rot_deg, 0.05);
}

TEST(SimRecovery, TimeOffsetSignPositive) { check_offset(+0.05); }
TEST(SimRecovery, TimeOffsetSignNegativeLarge) { check_offset(-0.3); }
TEST(SimRecovery, TimeOffsetNearWindowEdges) {
  check_offset(+0.45);
  check_offset(-0.45);
}

// A camera clock 1000 s ahead of the IMU clock base: the coarse shift is reported as exactly 1000
// (whole seconds), the fine offset separately.
TEST(SimRecovery, ClockBaseSeparatedFromFineOffset) {
  sim::SimConfig s = full_preset(30.0);
  s.camera.clock_offset_s = 1000.0;
  s.camera.time_offset_s = 0.02;
  const sim::SimDataset d = sim::simulate(s);
  ASSERT_NEAR(d.truth.clock_offset_s, 1000.0, 1e-9);  // truth is whole ns * 1e-9 = 1000.0000000000001
  const CalibrationResult r = calibrate_data(d.imu, d.trajectory, test::config_for_sim(s));
  report("clock base 1000 s", r, d.truth);
  EXPECT_EQ(r.status, Status::ok);
  EXPECT_EQ(r.clock_offset_s, 1000.0);
  EXPECT_NEAR(r.time_offset_s, 0.02, 0.5e-3);  // same reasoning as check_offset
}

// Pose clock 17 s behind / 42 s ahead of the IMU's with the streams overlapping only in part (the
// IMU starts 20 s late / stops 20 s early): found with no option, full estimation ok, offset
// within 1 ms (the bound; the sigma is ~0.05 ms here) and the lever arm as on the whole
// recording (5 mm: the overlap is 40 s or more of full motion).
TEST(SimRecovery, ClockShiftOfSecondsWithPartialOverlap) {
  struct Case {
    double clock_s, fine_s, duration_s, imu_from_s, imu_to_s;
  };
  for (const Case& c : {Case{17.0, 0.012, 60.0, 20.0, 60.0}, Case{-42.0, -0.031, 100.0, 0.0, 80.0}}) {
    sim::SimConfig s = full_preset(c.duration_s);
    s.camera.clock_offset_s = c.clock_s;
    s.camera.time_offset_s = c.fine_s;
    sim::SimDataset d = sim::simulate(s);
    d.imu.samples = test::stamped_between(d.imu.samples, d.imu.samples.front().t_ns, c.imu_from_s, c.imu_to_s);
    const CalibrationResult r = calibrate_data(d.imu, d.trajectory, test::config_for_sim(s));
    const Errors e = report("clock shift " + std::to_string(c.clock_s) + " s, partial overlap", r, d.truth);
    EXPECT_EQ(r.status, Status::ok);
    EXPECT_EQ(r.clock_offset_s, c.clock_s);
    EXPECT_NEAR(r.time_offset_s, c.fine_s, 1e-3);
    EXPECT_LT(e.rot_deg, 0.05);
    EXPECT_LT(e.trans_m, 0.005);
  }
}

// The same 17 s shift with the search restricted to +-1 s around the stamps: refused, and the
// refusal names the offset as the cause and the shift that fits (not "the files may not belong
// together").
TEST(SimRecovery, RestrictedWindowRefusalNamesTheOffset) {
  sim::SimConfig s = full_preset(60.0);
  s.camera.clock_offset_s = 17.0;
  s.camera.time_offset_s = 0.012;
  const sim::SimDataset d = sim::simulate(s);
  CalibrateConfig c = test::config_for_sim(s);
  c.alignment.search_window_s = 1.0;
  const CalibrationResult r = calibrate_data(d.imu, d.trajectory, c);
  EXPECT_EQ(r.status, Status::failed);
  bool named = false;
  for (const auto& w : r.warnings)
    named = named || (w.find("The time offset is the cause") != std::string::npos &&
                      w.find("t_imu = t_cam + 17.01") != std::string::npos);
  EXPECT_TRUE(named);
}

// The IMU covers [0, 15) s and the poses (14, 30] s of the same clock: no instant is in both. The
// quasi-periodic simulated motion still matches somewhere (rotation misfit ~0.3 at a shift of
// -23.5 s, below the alignment's 1/2), but step 1's rotation agreement, judged against the noise,
// refuses it: never ok.
TEST(SimRecovery, SpuriousShiftOfDisjointStreamsIsNotOk) {
  sim::SimConfig s = full_preset(30.0);
  sim::SimDataset d = sim::simulate(s);
  const int64_t t0 = d.imu.samples.front().t_ns;
  d.imu.samples = test::stamped_between(d.imu.samples, t0, 0.0, 15.0);
  d.trajectory.poses = test::stamped_between(d.trajectory.poses, t0, 14.0 + 1e-9, 1e9);
  CalibrationResult r;
  try {
    r = calibrate_data(d.imu, d.trajectory, test::config_for_sim(s));
  } catch (const std::runtime_error&) {  // InputError or CalibrationError: refused outright
    SUCCEED();
    return;
  }
  report("disjoint streams", r, d.truth);
  EXPECT_NE(r.status, Status::ok);
}

// A pose source at 100 Hz (an INS writing its own pose) lagging its gyro by 55 ms, 100 Hz IMU
// (issue 27): found with no option (measured 55.007 ms, sigma 0.046 ms), within 1 ms, ok.
TEST(SimRecovery, HundredHertzPosesLaggingTheGyroBy55Ms) {
  sim::SimConfig s = full_preset(60.0);
  s.imu.rate_hz = 100.0;
  s.camera.rate_hz = 100.0;
  s.camera.time_offset_s = 0.055;
  s.camera.rotation_noise_deg = 0.01;
  s.camera.position_noise_m = 0.002;
  const sim::SimDataset d = sim::simulate(s);
  const CalibrationResult r = calibrate_data(d.imu, d.trajectory, test::config_for_sim(s));
  report("100 Hz poses lagging 55 ms", r, d.truth);
  EXPECT_EQ(r.status, Status::ok);
  EXPECT_NEAR(r.time_offset_s, 0.055, 1e-3);
}

// 300 Hz poses over a 100 Hz IMU, 40 s of smooth three-axis rotation (0.13-0.21 Hz), offset
// +10 ms (issue 27): the offset was called "not determined ... a constant rate" because the
// excitation was judged between consecutive 3.3 ms intervals. Now ok, offset within 1 ms (the
// issue's bound; measured 0.49 ms off with a 0.94 ms sigma), and within 3 sigma.
TEST(SimRecovery, HighRatePosesOverASlowImuDetermineTheOffset) {
  sim::SimConfig s = full_preset(40.0);
  s.imu.rate_hz = 100.0;
  s.camera.rate_hz = 300.0;
  s.camera.time_offset_s = 0.010;
  s.camera.rotation_noise_deg = 0.01;
  s.camera.position_noise_m = 0.001;
  s.motion.rotation_terms_rad = {};
  const double freq[3] = {0.15, 0.21, 0.13}, amp[3] = {0.5, 0.4, 0.6}, phase[3] = {0.3, 1.1, 2.0};
  for (int i = 0; i < 3; ++i) {
    sim::Sinusoid t;
    t.amplitude = amp[i] * Eigen::Vector3d::Unit(i);
    t.frequency_hz = freq[i];
    t.phase_rad = phase[i];
    s.motion.rotation_terms_rad.push_back(t);
  }
  const sim::SimDataset d = sim::simulate(s);
  const CalibrationResult r = calibrate_data(d.imu, d.trajectory, test::config_for_sim(s));
  report("300 Hz poses, 100 Hz IMU, smooth", r, d.truth);
  EXPECT_EQ(r.status, Status::ok);
  EXPECT_NEAR(r.time_offset_s, 0.010, 1e-3);
  ASSERT_TRUE(r.sigma.time_offset_s.has_value());
  EXPECT_LE(std::abs(r.time_offset_s - 0.010), 3 * *r.sigma.time_offset_s);
}

// Full preset, EuRoC-like noise (sim defaults), 60 s. Absolute bounds are the brief's accuracy
// targets; the 3-sigma checks test that the reported uncertainty is consistent with the real error
// (a 3-sigma bound fails with ~0.3 % probability per axis for a correct Gaussian sigma; the run is
// deterministic for the fixed seed, so this is not flaky).
TEST(SimRecovery, FullPresetEurocNoise) {
  const sim::SimConfig s = full_preset(60.0);
  const sim::SimDataset d = sim::simulate(s);
  const CalibrationResult r = calibrate_data(d.imu, d.trajectory, test::config_for_sim(s));
  const Errors e = report("full preset, EuRoC noise", r, d.truth);
  EXPECT_EQ(r.status, Status::ok);

  EXPECT_LE(e.rot_deg, 0.05);
  ASSERT_TRUE(r.sigma.rotation_deg.has_value());
  const Eigen::Vector3d rot_axes = rotation_error_axes_deg(d.truth.q_imu_cam, r.q_imu_cam);
  std::cout << "  rot err axes [deg] " << rot_axes.transpose() << " sigma " << r.sigma.rotation_deg->transpose()
            << std::endl;
  EXPECT_TRUE(test::within_sigma(rot_axes, *r.sigma.rotation_deg, 3.0));

  EXPECT_LE(std::abs(e.offset_s), 0.5e-3);
  ASSERT_TRUE(r.sigma.time_offset_s.has_value());
  std::cout << "  offset sigma " << *r.sigma.time_offset_s * 1e3 << " ms" << std::endl;
  EXPECT_LE(std::abs(e.offset_s), 3.0 * *r.sigma.time_offset_s);

  ASSERT_TRUE(r.p_imu_cam_m.has_value());
  EXPECT_LE(e.trans_m, 3e-3);
  ASSERT_TRUE(r.sigma.translation_m.has_value());
  const Eigen::Vector3d dp = *r.p_imu_cam_m - d.truth.p_imu_cam_m;
  std::cout << "  trans err [mm] " << dp.transpose() * 1e3 << " sigma " << r.sigma.translation_m->transpose() * 1e3
            << std::endl;
  EXPECT_TRUE(test::within_sigma(dp, *r.sigma.translation_m, 3.0));

  ASSERT_TRUE(r.sigma.gyro_bias_radps.has_value());
  const Eigen::Vector3d dbg = r.gyro_bias_radps - d.truth.gyro_bias_radps;
  std::cout << "  gyro bias err " << dbg.transpose() << " sigma " << r.sigma.gyro_bias_radps->transpose() << std::endl;
  EXPECT_TRUE(test::within_sigma(dbg, *r.sigma.gyro_bias_radps, 3.0));

  ASSERT_TRUE(r.accel_bias_mps2.has_value());
  ASSERT_TRUE(r.sigma.accel_bias_mps2.has_value());
  const Eigen::Vector3d dba = *r.accel_bias_mps2 - d.truth.accel_bias_mps2;
  std::cout << "  accel bias err " << dba.transpose() << " sigma " << r.sigma.accel_bias_mps2->transpose() << std::endl;
  EXPECT_TRUE(test::within_sigma(dba, *r.sigma.accel_bias_mps2, 3.0));

  ASSERT_TRUE(r.gravity_world_mps2.has_value());
  EXPECT_NEAR(r.gravity_world_mps2->norm(), s.gravity_mps2, 1e-9);  // norm is fixed by construction
}

// Yaw-only motion as configs/sim_yaw_only.yaml (60 s, seed 1, 10 ms offset): p_imu_cam.z is held
// at 0 (truth 9.8 mm) and the yaw of R_imu_cam about the axis comes from the accelerometer only.
// It came out 0.32 deg off (2.5 of its 0.128 deg sigma) while the hold pinned it to its start
// (docs/observability.md); now measured 0.0001 deg. Bounds: every rotation axis within 3 reported
// sigmas (0.3 % false-alarm rate for a correct sigma; deterministic seed) and below 0.05 deg (the
// full preset's target); the held lever arm propagates nothing into the rotation (the data show
// ~1e-5 deg per mm), so no rotation entry in held_prior_dependence and the offset stays within
// check_offset's 0.5 ms.
TEST(SimRecovery, YawOnlyHeldLeverArmLeavesYawAccurate) {
  sim::SimConfig s = sim::preset("yaw-only");
  s.duration_s = 60.0;
  s.camera.time_offset_s = 0.01;
  const sim::SimDataset d = sim::simulate(s);
  const CalibrationResult r = calibrate_data(d.imu, d.trajectory, test::config_for_sim(s));
  report("yaw-only, lever arm z held", r, d.truth);
  EXPECT_EQ(r.status, Status::degenerate);
  ASSERT_TRUE(r.sigma.rotation_deg.has_value());
  const Eigen::Vector3d rot_axes = rotation_error_axes_deg(d.truth.q_imu_cam, r.q_imu_cam);
  std::cout << "  rot err axes [deg] " << rot_axes.transpose() << " sigma " << r.sigma.rotation_deg->transpose()
            << std::endl;
  EXPECT_TRUE(test::within_sigma(rot_axes, *r.sigma.rotation_deg, 3.0));
  EXPECT_LE(rot_axes.norm(), 0.05);
  for (const auto& dep : r.observability.held_prior_dependence)
    EXPECT_NE(dep.parameter.rfind("rotation", 0), 0u) << dep.parameter;
  EXPECT_NEAR(r.time_offset_s, 0.01, 0.5e-3);
}

// Noise-free data: every error source left is the IMU integration (the simulator's IMU samples vs
// the camimu preintegration's discretisation) and the camera pose interpolation inside the solver.
// At a 2 kHz IMU rate those are far below 1e-6 (see the printed numbers), so the bounds below are
// the brief's "~1e-6" targets: rotation 1e-6 rad (5.7e-5 deg), offset 1e-6 s, translation 1e-6 m,
// gravity 1e-6 relative, gyro bias 1e-6 rad/s, accel bias 1e-5 m/s^2 (accel bias is the weakest
// estimated quantity: ~10x the translation's sensitivity).
TEST(SimRecovery, NoiseFreeFullPresetExact) {
  sim::SimConfig s = full_preset(20.0);
  s.imu.rate_hz = 2000.0;
  s.imu.gyro_noise_density_radps_sqrthz = 0.0;
  s.imu.accel_noise_density_mps2_sqrthz = 0.0;
  s.imu.gyro_random_walk_radps2_sqrthz = 0.0;
  s.imu.accel_random_walk_mps3_sqrthz = 0.0;
  s.camera.rotation_noise_deg = 0.0;
  s.camera.position_noise_m = 0.0;
  s.camera.time_offset_s = 0.013;
  const sim::SimDataset d = sim::simulate(s);
  const CalibrationResult r = calibrate_data(d.imu, d.trajectory, test::config_for_sim(s));
  const Errors e = report("noise-free 2 kHz", r, d.truth);
  EXPECT_EQ(r.status, Status::ok);
  EXPECT_LE(e.rot_deg, 1e-6 * test::kRadToDeg);
  EXPECT_LE(std::abs(e.offset_s), 1e-6);
  ASSERT_TRUE(r.p_imu_cam_m.has_value());
  EXPECT_LE(e.trans_m, 1e-6);
  ASSERT_TRUE(r.gravity_world_mps2.has_value());
  const double g_rel = (*r.gravity_world_mps2 - d.truth.gravity_world_mps2).norm() / d.truth.gravity_world_mps2.norm();
  const double bg = (r.gyro_bias_radps - d.truth.gyro_bias_radps).norm();
  ASSERT_TRUE(r.accel_bias_mps2.has_value());
  const double ba = (*r.accel_bias_mps2 - d.truth.accel_bias_mps2).norm();
  std::cout << "  gravity rel err " << g_rel << ", gyro bias err " << bg << " rad/s, accel bias err " << ba << " m/s^2"
            << std::endl;
  EXPECT_LE(g_rel, 1e-6);
  EXPECT_LE(bg, 1e-6);
  EXPECT_LE(ba, 1e-5);
}

// Monocular-like: trajectory in units of 1/2.7 m in a rotated, shifted world frame; scale free.
// 0.4 % of scale and 3 mm are the brief's targets.
void check_free_scale(double position_noise_m) {
  sim::SimConfig s = full_preset(60.0);
  s.camera.position_noise_m = position_noise_m;
  s.trajectory_world.scale = 2.7;
  s.trajectory_world.rotation_rad = Eigen::Vector3d(0.4, -0.7, 2.0);
  s.trajectory_world.p_traj_world_m = Eigen::Vector3d(3.0, -1.0, 0.5);
  const sim::SimDataset d = sim::simulate(s);
  CalibrateConfig c = test::config_for_sim(s);
  c.solver.free_scale = true;
  const CalibrationResult r = calibrate_data(d.imu, d.trajectory, c);
  const Errors e =
      report("free scale 2.7, rotated world, pose noise " + std::to_string(position_noise_m * 1e3) + " mm", r, d.truth);
  if (r.sigma.scale) std::cout << "  scale sigma " << *r.sigma.scale << std::endl;
  EXPECT_EQ(r.status, Status::ok);
  EXPECT_EQ(r.scale_mode, ScaleMode::free);
  EXPECT_NEAR(r.scale, 2.7, 0.004 * 2.7);
  ASSERT_TRUE(r.p_imu_cam_m.has_value());
  EXPECT_LE(e.trans_m, 3e-3);
  EXPECT_LE(e.rot_deg, 0.05);
  ASSERT_TRUE(r.gravity_world_mps2.has_value());
  // Gravity in the rotated trajectory world: direction within 0.5 deg (loose: it is not the subject).
  const double g_angle_deg =
      std::acos(
          std::clamp(r.gravity_world_mps2->normalized().dot(d.truth.gravity_world_mps2.normalized()), -1.0, 1.0)) *
      test::kRadToDeg;
  std::cout << "  gravity direction err " << g_angle_deg << " deg" << std::endl;
  EXPECT_LT(g_angle_deg, 0.5);
}

// Exact camera positions (rotation noise and IMU noise kept): measured scale 2.69847 (-0.06 %).
TEST(SimRecovery, FreeScaleRotatedWorldExactPositions) { check_free_scale(0.0); }

TEST(SimRecovery, FreeScaleRotatedWorldEurocPoseNoise) {
  // 1 mm camera position noise. Before the free-scale position rows were divided by the scale
  // (translation_cost.hpp, errors-in-variables), this came out 2.6578 (-1.56 %, ~9 sigma); now
  // measured 2.69974 (-0.01 %, sigma 0.0049).
  check_free_scale(0.001);
}

// The free scale's attenuation over the row lengths (calib/step2_interval.cpp) measures the pose
// noise: on white noise it is the simulated sigma (measured 0.1018 units against 0.1 for 3 mm at
// scale 0.03, 30 Hz, 60 s; 0.329 against 0.333 for 10 mm; 0.0662 against 0.0667 for 2 mm), so
// within 10 %. On correlated noise of the same sigma (a Gauss-Markov process of 0.1 s, about
// three frames) the fourth differences see only its white part, below half the sigma, and the
// scale stays within the free-scale target of 0.4 % either way (measured +0.06 % both).
TEST(SimRecovery, FreeScaleAttenuationMeasuresThePoseNoise) {
  for (const double correlation_s : {0.0, 0.1}) {
    sim::SimConfig s = full_preset(60.0);
    s.camera.rate_hz = 30;
    s.camera.rotation_noise_deg = 0.2;
    s.camera.position_noise_m = 0.003;
    s.camera.position_noise_correlation_s = correlation_s;
    s.trajectory_world.scale = 0.03;
    const sim::SimDataset d = sim::simulate(s);
    CalibrateConfig c = test::config_for_sim(s);
    c.solver.free_scale = true;
    const CalibrationResult r = calibrate_data(d.imu, d.trajectory, c);
    const double sigma_units = s.camera.position_noise_m / s.trajectory_world.scale;
    std::cout << "[correlation " << correlation_s << " s] attenuation noise " << r.step2.pose_position_noise_attenuation
              << " units, fourth differences " << r.step2.pose_position_noise << ", simulated " << sigma_units
              << "; scale " << r.scale << std::endl;
    EXPECT_EQ(r.status, Status::ok);
    EXPECT_NEAR(r.scale, 0.03, 0.004 * 0.03);
    if (correlation_s == 0.0) EXPECT_NEAR(r.step2.pose_position_noise_attenuation, sigma_units, 0.1 * sigma_units);
    else EXPECT_LT(r.step2.pose_position_noise, 0.5 * sigma_units);
  }
}

// An accelerometer reading 4 % low on every axis (measured = 0.96 true + bias), free scale, the
// rotated world of check_free_scale and 1 mm pose noise, default options (imu.intrinsics auto):
// the targets, scale within 0.5 % and lever arm within 5 mm, status ok; the estimated
// accel_matrix diagonal within 0.5 % of 0.96 (the scale it trades against through |g| is held to
// 0.5 % too). Without intrinsics (none) the free scale absorbs the error: it comes out ~4 % low,
// which the test also asserts so that it fails if the simulator stops applying the matrix.
TEST(SimRecovery, AccelerometerReadingLowFreeScale) {
  sim::SimConfig s = full_preset(60.0);
  s.camera.position_noise_m = 0.001;
  s.trajectory_world.scale = 2.7;
  s.trajectory_world.rotation_rad = Eigen::Vector3d(0.4, -0.7, 2.0);
  s.trajectory_world.p_traj_world_m = Eigen::Vector3d(3.0, -1.0, 0.5);
  s.imu.accel_matrix = 0.96 * Eigen::Matrix3d::Identity();
  const sim::SimDataset d = sim::simulate(s);
  CalibrateConfig c = test::config_for_sim(s);
  c.solver.free_scale = true;
  ASSERT_EQ(c.imu_intrinsics, "auto");  // the default
  const CalibrationResult r = calibrate_data(d.imu, d.trajectory, c);
  const Errors e = report("accelerometer 4 % low, free scale, auto intrinsics", r, d.truth);
  const Eigen::Vector3d t = r.imu_intrinsics.accel_scale_correction;
  std::cout << "  accel_matrix diagonal " << 1 / t.x() << " " << 1 / t.y() << " " << 1 / t.z() << ", "
            << r.imu_intrinsics.note << std::endl;
  EXPECT_EQ(r.status, Status::ok);
  EXPECT_NEAR(r.scale, 2.7, 0.005 * 2.7);
  EXPECT_LE(e.trans_m, 5e-3);
  EXPECT_EQ(r.imu_intrinsics.model, "scale");
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(1.0 / t(k), 0.96, 0.005 * 0.96) << "axis " << k;

  c.imu_intrinsics = "none";
  const CalibrationResult n = calibrate_data(d.imu, d.trajectory, c);
  report("accelerometer 4 % low, free scale, no intrinsics", n, d.truth);
  EXPECT_EQ(n.imu_intrinsics.model, "none");
  EXPECT_LT(n.scale, 2.7 * 0.98);
}

// A phone-like recording: an accelerometer reading 2.5-4 % low per axis, motion at 0.35 of the
// full preset's amplitudes, SfM-like pose noise (0.15 deg, 8 mm, correlated over 0.5 s), 10 Hz
// poses over a 400 Hz IMU, 120 s; with a free scale (0.42) and metric. The common factor's score
// is weak here, so the earlier rule held t_a at 1 with status ok: free scale 0.4077 (2.9 % low)
// and the lever arm 97 mm off, metric the lever arm 46 mm off, as in 28 of 48 and 8 of 48 of
// tools/any_rig/promise_audit.py's recordings (docs/acceptance.md). Now the common factor is
// judged by its marginal sigma (calib/step2_intrinsics.cpp): measured free scale 0.4240 (+0.95 %,
// 1.9 sigma) with the lever arm 17 mm off, metric 4 mm. Bounds: 3 sigma on the scale and on each
// lever-arm axis (the audit's 96 free-scale recordings: 3.8 sigma at most, 2 beyond 3), and 50 mm
// on the lever arm.
TEST(SimRecovery, AccelerometerReadingLowWeakMotion) {
  for (const bool free_scale : {true, false}) {
    sim::SimConfig s = full_preset(120.0);
    for (sim::Sinusoid& t : s.motion.rotation_terms_rad) t.amplitude *= 0.35;
    for (sim::Sinusoid& t : s.motion.position_terms_m) t.amplitude *= 0.35;
    s.imu.rate_hz = 400;
    s.imu.accel_matrix = Eigen::Vector3d(0.975, 0.96, 0.97).asDiagonal();
    s.camera.rate_hz = 10;
    s.camera.rotation_noise_deg = 0.15;
    s.camera.position_noise_m = 0.008;
    s.camera.position_noise_correlation_s = 0.5;
    s.trajectory_world.scale = free_scale ? 0.42 : 1.0;
    const sim::SimDataset d = sim::simulate(s);
    CalibrateConfig c = test::config_for_sim(s);
    c.solver.free_scale = free_scale;
    const CalibrationResult r = calibrate_data(d.imu, d.trajectory, c);
    const Errors e = report(std::string("phone-like: accelerometer 2.5-4 % low, weak motion, ") +
                                (free_scale ? "free scale" : "metric"),
                            r, d.truth);
    std::cout << "  " << r.imu_intrinsics.note << std::endl;
    ASSERT_EQ(r.status, Status::ok);
    ASSERT_TRUE(r.p_imu_cam_m && r.sigma.translation_m);
    EXPECT_NE(r.imu_intrinsics.model, "none");
    if (free_scale) {
      ASSERT_TRUE(r.sigma.scale);
      EXPECT_LE(std::abs(r.scale - s.trajectory_world.scale), 3.0 * *r.sigma.scale) << "sigma " << *r.sigma.scale;
    }
    for (int k = 0; k < 3; ++k)
      EXPECT_LE(std::abs((*r.p_imu_cam_m - d.truth.p_imu_cam_m)(k)), 3.0 * (*r.sigma.translation_m)(k)) << "axis " << k;
    EXPECT_LE(e.trans_m, 0.05);
  }
}

// An accelerometer 2.9-4.6 % low per axis on weak motion with a free scale
// (tests/data/sim/phone_accel_held_inseparable.yaml, from promise_audit.py): the common factor's
// step (2.2 %) would take the bias beyond 3 x its prior, so auto holds the scale as inseparable,
// the path that keeps the phones D1 / D5 right. Held, the free scale comes out 2.9 % low and the
// lever arm's z 95 mm off; before the held scale's cost joined the sigmas
// (calib/step2_intrinsics.hpp) they said 0.56 % and 21 mm (5.4 and 4.5 sigma off), status ok.
// Now they carry it, with the reading's 5.2 % deficit as the plausible error (measured: 2.9 % and
// 95 mm, 0.6 and 0.7 sigma). Bounds: 3 sigma on the scale
// and on each lever-arm axis.
// tests/data/sim/<name>.yaml simulated (with `glitch_fraction` of glitch poses when given) and
// calibrated, with a free scale or metric.
struct SimRun {
  sim::SimDataset d;
  CalibrationResult r;
};
SimRun calibrate_sim_file(const std::string& name, bool free_scale, double glitch_fraction = -1.0) {
  sim::SimConfig s = sim::load_sim_config(test::source_dir() + "/tests/data/sim/" + name + ".yaml");
  if (glitch_fraction >= 0) s.camera.outlier_fraction = glitch_fraction;
  SimRun run{sim::simulate(s), {}};
  CalibrateConfig c = test::config_for_sim(s);
  c.solver.free_scale = free_scale;
  run.r = calibrate_data(run.d.imu, run.d.trajectory, c);
  return run;
}

// The scale and every lever-arm axis within 3 sigma of the truth.
void expect_scale_and_lever_within_3_sigma(const CalibrationResult& r, const sim::Truth& truth) {
  EXPECT_LE(std::abs(r.scale - truth.scale), 3.0 * *r.sigma.scale) << "sigma " << *r.sigma.scale;
  for (int k = 0; k < 3; ++k)
    EXPECT_LE(std::abs((*r.p_imu_cam_m - truth.p_imu_cam_m)(k)), 3.0 * (*r.sigma.translation_m)(k)) << "axis " << k;
}

TEST(SimRecovery, HeldAccelerometerScaleCarriesItsCost) {
  const SimRun run = calibrate_sim_file("phone_accel_held_inseparable", true, 0.0);
  const sim::SimDataset& d = run.d;
  const CalibrationResult& r = run.r;
  report("accelerometer 2.9-4.6 % low, held as inseparable", r, d.truth);
  std::cout << "  " << r.imu_intrinsics.note << std::endl;
  ASSERT_TRUE(r.sigma.scale && r.p_imu_cam_m && r.sigma.translation_m);
  std::cout << "  scale sigma " << *r.sigma.scale << ", lever arm error [mm] "
            << 1e3 * (*r.p_imu_cam_m - d.truth.p_imu_cam_m).transpose() << ", sigma " << 1e3 * r.sigma.translation_m->transpose()
            << std::endl;
  EXPECT_NE(r.imu_intrinsics.note.find("does not separate"), std::string::npos);  // the held path
  EXPECT_FALSE(r.imu_intrinsics.held_scale_sensitivity.empty());
  expect_scale_and_lever_within_3_sigma(r, d.truth);
}

// The same recording with its 1.5 % glitch poses (5 deg, 0.2 m) and 5 % dropped frames, as
// promise_audit.py --glitches --seed 8 made it: one glitch in ten sits next to a dropped frame.
// Such poses used to go unjudged (sync/pose_noise.hpp): 8 of the 56 glitches stayed in and step 2
// took R_imu_cam 0.85 deg off (12 sigma about y), status ok. Now every glitch is found (the
// bound: all of them, and at most 2 % more poses than there are glitches), and the estimates are
// within 3 sigma of the truth (measured: rotation within 0.07 deg, 0.7 sigma; lever arm 14.6 mm,
// 1.7 sigma; scale 2.0 sigma).
TEST(SimRecovery, GlitchesNextToDroppedFramesAreLeftOut) {
  const SimRun run = calibrate_sim_file("phone_accel_held_inseparable", true, 0.015);
  const sim::SimDataset& d = run.d;
  const CalibrationResult& r = run.r;
  report("accelerometer 2.9-4.6 % low, 1.5 % glitch poses, 5 % dropped frames", r, d.truth);
  ASSERT_EQ(r.status, Status::ok);
  ASSERT_TRUE(r.sigma.scale && r.p_imu_cam_m && r.sigma.translation_m && r.sigma.rotation_deg);
  const size_t glitches = d.truth.outlier_indices.size();
  std::cout << "  rejected " << r.alignment.rejected_poses << " of " << glitches << " glitches" << std::endl;
  EXPECT_GE(r.alignment.rejected_poses, glitches);
  EXPECT_LE(static_cast<double>(r.alignment.rejected_poses), static_cast<double>(glitches) + 0.02 * d.trajectory.poses.size());
  const Eigen::Vector3d rot_axes = rotation_error_axes_deg(d.truth.q_imu_cam, r.q_imu_cam);
  std::cout << "  rot err axes [deg] " << rot_axes.transpose() << " sigma " << r.sigma.rotation_deg->transpose()
            << std::endl;
  EXPECT_TRUE(test::within_sigma(rot_axes, *r.sigma.rotation_deg, 3.0));
  expect_scale_and_lever_within_3_sigma(r, d.truth);
}

// 0.61 deg of orientation noise per pose at 30 Hz on slow motion, metric positions
// (tests/data/sim/slow_motion_noisy_orientations.yaml, from promise_audit.py --hard --metric
// --seed 5): over one pose step the lever arm's regressor (R_j - R_i) is mostly that noise, so a
// fit over such rows attenuates the lever arm to nearly zero. The row-length choice took the
// attenuated fit for the value (bias a x_fit instead of a / (1 - a) x_fit,
// calib/step2_interval.cpp), chose 1-pose rows, and step 2 put the lever arm at 3 mm against
// 69 mm and R_imu_cam 1.27 deg off about y at 11 sigma, status ok. Now the choice gives those rows
// an unbounded bias and takes 0.63 s rows (measured: rotation 0.44 / 0.27 / 0.01 deg off at
// 1.1 / 0.7 / 0.0 sigma, lever arm 3 / 6 / 11 mm at 0.3 / 0.6 / 0.3 sigma). Bounds: 3 sigma on
// every rotation and lever-arm axis, and rows longer than one pose step.
TEST(SimRecovery, SlowMotionNoisyOrientationsChooseLongRows) {
  const SimRun run = calibrate_sim_file("slow_motion_noisy_orientations", false);
  const sim::SimDataset& d = run.d;
  const CalibrationResult& r = run.r;
  report("0.61 deg orientation noise, slow motion, metric", r, d.truth);
  ASSERT_EQ(r.status, Status::ok);
  ASSERT_TRUE(r.sigma.rotation_deg && r.p_imu_cam_m && r.sigma.translation_m);
  std::cout << "  rows over " << r.step2.poses_per_interval << " pose steps" << std::endl;
  EXPECT_GT(r.step2.poses_per_interval, 1u);
  const Eigen::Vector3d rot_axes = rotation_error_axes_deg(d.truth.q_imu_cam, r.q_imu_cam);
  std::cout << "  rot err axes [deg] " << rot_axes.transpose() << " sigma " << r.sigma.rotation_deg->transpose()
            << std::endl;
  EXPECT_TRUE(test::within_sigma(rot_axes, *r.sigma.rotation_deg, 3.0));
  for (int k = 0; k < 3; ++k)
    EXPECT_LE(std::abs((*r.p_imu_cam_m - d.truth.p_imu_cam_m)(k)), 3.0 * (*r.sigma.translation_m)(k)) << "axis " << k;
}

// A simulation whose held accelerometer factor (or axes) carries its cost: status ok, auto took
// the path whose note says `path`, the held cost is in the sigmas, and every lever-arm axis (and
// with a free scale the scale) is within 3 sigma of the truth.
void expect_held_accel_cost_carried(const char* name, const char* what, const char* path, bool free_scale = true) {
  const SimRun run = calibrate_sim_file(name, free_scale);
  const CalibrationResult& r = run.r;
  report(what, r, run.d.truth);
  ASSERT_EQ(r.status, Status::ok);
  ASSERT_TRUE(r.p_imu_cam_m && r.sigma.translation_m && (r.sigma.scale || !free_scale));
  EXPECT_NE(r.imu_intrinsics.note.find(path), std::string::npos) << r.imu_intrinsics.note;
  EXPECT_FALSE(r.imu_intrinsics.held_scale_sensitivity.empty());
  if (free_scale) {
    EXPECT_LE(std::abs(r.scale - run.d.truth.scale), 3.0 * *r.sigma.scale);
  }
  for (int k = 0; k < 3; ++k)
    EXPECT_LE(std::abs((*r.p_imu_cam_m - run.d.truth.p_imu_cam_m)(k)), 3.0 * (*r.sigma.translation_m)(k)) << "axis " << k;
}

// An accelerometer 3.6 % low that auto holds as inseparable from the bias while it reads gravity
// only 1.7 % low, free scale (tests/data/sim/accel_held_inseparable_reading_near_g.yaml, from
// promise_audit.py --seed 34): the held factor's cost used to be carried only beyond a 2 %
// reading, and the scale came out 3.5 % low at 5.7 sigma, status ok. With a free scale a held
// factor now carries it whatever the reading (calib/step2_intrinsics.cpp; measured:
// 0.7 sigma). Bounds: 3 sigma on the scale and each lever-arm axis.
TEST(SimRecovery, HeldInseparableScaleCarriesItsCostWhateverTheReading) {
  expect_held_accel_cost_carried("accel_held_inseparable_reading_near_g",
                                 "accelerometer 3.6 % low, reading gravity 1.7 % low, held as inseparable",
                                 "does not separate");
}

// An accelerometer 3.7 % low on average, 0.963 / 0.953 / 0.974 per axis, strong motion, free scale
// (tests/data/sim/accel_axes_held_to_one_factor.yaml, from promise_audit.py --seed 60): auto
// estimates one factor for all axes (z is weakly scored), which holds the axes' departures from
// it at 0. They passed into the factor (0.954) and the free scale, 0.93 % off at 4.4 sigma, status
// ok. Their cost now joins the sigmas (calib/step2_intrinsics.cpp held_departures_sensitivity;
// measured: the scale 1.4 sigma off). Bounds: 3 sigma on the scale and each lever-arm axis.
TEST(SimRecovery, AccelerometerAxesHeldToOneFactorCarryTheirCost) {
  expect_held_accel_cost_carried("accel_axes_held_to_one_factor", "accelerometer axes 2 % apart, one factor estimated",
                                 "one accelerometer scale factor for all axes");
}

// An accelerometer 2.7 % low that reads gravity only 1.7 % low, a gyro 1-1.6 % off per axis, free
// scale (tests/data/sim/accel_taken_as_calibrated_free_scale.yaml, from promise_audit.py --gyro
// --seed 70): auto takes the accelerometer as calibrated (its common step 0.7 %), and the held
// factor used to carry its cost only beyond a 2 % reading: the lever arm came out 64 mm off along
// z at 4.3 sigma, status ok. With a free scale a held factor now carries it whatever the reason it
// was held (measured: 1.4 sigma). Bounds: 3 sigma on the scale and each lever-arm axis.
TEST(SimRecovery, AccelerometerTakenAsCalibratedWithAFreeScaleCarriesItsCost) {
  expect_held_accel_cost_carried("accel_taken_as_calibrated_free_scale",
                                 "accelerometer 2.7 % low taken as calibrated, free scale", "taken as calibrated");
}

// An accelerometer 4.7 / 4.3 / 2.0 % low that reads gravity 1.5 % low, metric poses
// (tests/data/sim/accel_held_material_step_metric.yaml, from promise_audit.py --metric --seed 4):
// auto steps the common factor to 0.958 at 30 sigma but holds it, since that step would take the
// bias beyond its prior, and with a metric trajectory a held factor carried its cost only beyond a
// 2 % reading: the lever arm came out 42 mm off at 19 sigma, status ok. A held factor whose step is
// material now carries it (measured: 1.1 sigma). Bounds: 3 sigma on each lever-arm axis.
TEST(SimRecovery, AccelerometerHeldWithAMaterialStepCarriesItsCost) {
  expect_held_accel_cost_carried("accel_held_material_step_metric", "accelerometer 2-4.7 % low held, metric",
                                 "does not separate", false);
}

// An accelerometer 4.6 / 2.6 / 2.6 % low that reads gravity 1.7 % low, metric poses, weak motion
// (tests/data/sim/accel_taken_as_calibrated_metric.yaml, from promise_audit.py --hard --metric
// --seed 95): auto takes the factor as calibrated (its step, 1.6 %, is under 3 sigma) and with a
// metric trajectory such a factor carried no cost under a 2 % reading. The lever arm's z, which
// a common factor moves by some 20 mm a percent here, came out 50 mm off at 4.5 sigma, status ok.
// It now carries the reading's deficit (measured: 1.4 sigma). Bounds: 3 sigma on each lever-arm axis.
TEST(SimRecovery, AccelerometerTakenAsCalibratedWithMetricPosesCarriesTheReading) {
  expect_held_accel_cost_carried("accel_taken_as_calibrated_metric", "accelerometer 2.6-4.6 % low taken as calibrated, metric",
                                 "taken as calibrated", false);
}

// Weak motion (about 0.11 m/s^2) against 0.63 deg of orientation noise per pose, free scale
// (tests/data/sim/orientation_noise_weak_motion.yaml, from promise_audit.py --hard --seed 65): with
// the position rows solved as r_p / s, 1 / s multiplies gravity rotated by the noisy orientations,
// an errors-in-variables regressor, and the scale came out 21 % high at 4.4 sigma, status ok. The
// rotation-noise check (calib/step2_solve.hpp check_rotation_noise) re-solves with the orientations
// turned by +d and -d and joins the shift to the sigmas (measured: a 4.6 % shift, the scale 2.9
// sigma off). Bounds: the check sees a shift beyond 1 %; 3 sigma on the scale and each lever-arm axis.
TEST(SimRecovery, OrientationNoiseAgainstWeakMotionCarriesTheScaleBias) {
  const SimRun run = calibrate_sim_file("orientation_noise_weak_motion", true);
  const CalibrationResult& r = run.r;
  report("0.63 deg orientation noise, weak motion, free scale", r, run.d.truth);
  ASSERT_EQ(r.status, Status::ok);
  ASSERT_TRUE(r.p_imu_cam_m && r.sigma.translation_m && r.sigma.scale);
  ASSERT_TRUE(r.step2.rotation_noise.done);
  EXPECT_GT(r.step2.rotation_noise.scale_bias_rel, 0.01);
  expect_scale_and_lever_within_3_sigma(r, run.d.truth);
}

// A gyro 1-2 % off per axis, which auto does not estimate, with an accelerometer 2.6-4 % low and
// a free scale (tests/data/sim/gyro_scale_off_*.yaml, from promise_audit.py --gyro --seed 14,
// recordings 9 and 45). Before the held gyro scale's cost joined the sigmas
// (calib/step2_intrinsics.hpp held_gyro_scale_sensitivity) the weak-motion one had its lever arm
// 57 mm off at 4.8 sigma and the full-motion one its scale 1.7 % off at 4.5 sigma, status ok.
// Measured with it: 2.3 and 1.4 sigma. Bounds: 3 sigma on the scale and each lever-arm axis.
TEST(SimRecovery, HeldGyroScaleCarriesItsCost) {
  for (const char* name : {"gyro_scale_off_weak_motion", "gyro_scale_off_full_motion"}) {
    const SimRun run = calibrate_sim_file(name, true);
    const sim::SimDataset& d = run.d;
    const CalibrationResult& r = run.r;
    report(name, r, d.truth);
    ASSERT_EQ(r.status, Status::ok) << name;
    ASSERT_TRUE(r.sigma.scale && r.p_imu_cam_m && r.sigma.translation_m) << name;
    EXPECT_FALSE(r.imu_intrinsics.gyro_scale_held_sensitivity.empty()) << name;
    expect_scale_and_lever_within_3_sigma(r, d.truth);
  }
}

// Both sensors with scale errors of 1.5-3 % and misalignment of 0.2-0.4 deg (the accelerometer
// lower triangular, camimu's frame convention; the gyro matrix general, so its axes are also
// rotated against the accelerometer's), 60 s of the full preset, fixed scale, --imu-intrinsics
// scale-misalignment: the targets, every matrix entry within 0.003 and R_imu_cam within
// 0.05 deg, status ok (measured: entries within 0.0011, R 0.041 deg with sigmas 0.03-0.08 deg,
// lever arm 0.2 mm). With the default auto the same data are refused (the rotation residuals are
// 2.6x the noise and step 2 misfits) with a diagnosis that names the intrinsics, which the test
// asserts so that it also fails if the simulator stops applying the matrices.
TEST(SimRecovery, ScaleMisalignmentOfBothSensorsIsRecovered) {
  sim::SimConfig s = full_preset(60.0);
  s.imu.accel_matrix << 1.02, 0, 0, 0.004, 0.985, 0, -0.006, 0.005, 1.03;
  s.imu.gyro_matrix << 0.99, 0.004, -0.003, -0.005, 1.015, 0.006, 0.007, -0.004, 1.02;
  const sim::SimDataset d = sim::simulate(s);
  CalibrateConfig c = test::config_for_sim(s);
  c.imu_intrinsics = "scale-misalignment";
  const CalibrationResult r = calibrate_data(d.imu, d.trajectory, c);
  const Errors e = report("scale-misalignment on both sensors", r, d.truth);
  EXPECT_EQ(r.status, Status::ok);
  EXPECT_EQ(r.imu_intrinsics.model, "scale-misalignment");
  const Eigen::Matrix3d Ma = r.imu_intrinsics.accel_matrix(), Mg = r.imu_intrinsics.gyro_matrix();
  std::cout << "  accel_matrix error max " << (Ma - s.imu.accel_matrix).cwiseAbs().maxCoeff()
            << ", gyro_matrix error max " << (Mg - s.imu.gyro_matrix).cwiseAbs().maxCoeff() << std::endl;
  EXPECT_LT((Ma - s.imu.accel_matrix).cwiseAbs().maxCoeff(), 0.003);
  EXPECT_LT((Mg - s.imu.gyro_matrix).cwiseAbs().maxCoeff(), 0.003);
  EXPECT_LT(e.rot_deg, 0.05);
  EXPECT_LT(e.trans_m, 2e-3);
  EXPECT_NEAR(r.time_offset_s, s.camera.time_offset_s, 0.5e-3);
  ASSERT_TRUE(r.sigma.gyro_correction && r.sigma.accel_misalignment);
  EXPECT_GT(r.sigma.gyro_correction->minCoeff(), 0.0);  // every entry estimated, none held

  // The default (auto) refuses the same data and names the cause and the option that fits
  // (pipeline/intrinsics_diagnosis.hpp).
  c.imu_intrinsics = "auto";
  const CalibrationResult n = calibrate_data(d.imu, d.trajectory, c);
  EXPECT_NE(n.status, Status::ok);
  bool named = n.acceptance.diagnosis.find("--imu-intrinsics scale-misalignment") != std::string::npos;
  for (const std::string& w : n.warnings)
    named = named || w.find("--imu-intrinsics scale-misalignment") != std::string::npos;
  EXPECT_TRUE(named) << n.acceptance.diagnosis;
}

// A calibrated IMU (identity matrices) with the default auto intrinsics: step 2's decision
// (calib/step2_intrinsics.hpp) finds the accelerometer scale within 1 % of identity and holds it,
// so every estimate is the one of --imu-intrinsics none (same solve, to rounding), the note says
// so, and no warning is needed beyond it.
TEST(SimRecovery, CalibratedImuAutoHoldsTheScaleAndMatchesNone) {
  const sim::SimConfig s = full_preset(60.0);
  const sim::SimDataset d = sim::simulate(s);
  CalibrateConfig c = test::config_for_sim(s);
  ASSERT_EQ(c.imu_intrinsics, "auto");
  const CalibrationResult a = calibrate_data(d.imu, d.trajectory, c);
  c.imu_intrinsics = "none";
  const CalibrationResult n = calibrate_data(d.imu, d.trajectory, c);
  EXPECT_EQ(a.status, Status::ok);
  EXPECT_EQ(a.imu_intrinsics.model, "none");
  EXPECT_NE(a.imu_intrinsics.note.find("held at 1"), std::string::npos) << a.imu_intrinsics.note;
  EXPECT_EQ(a.imu_intrinsics.accel_scale_correction, Eigen::Vector3d::Ones());
  for (const std::string& w : a.warnings) EXPECT_EQ(w.find("imu_intrinsics"), std::string::npos) << w;
  ASSERT_TRUE(a.p_imu_cam_m && n.p_imu_cam_m && a.accel_bias_mps2 && n.accel_bias_mps2);
  EXPECT_LT((*a.p_imu_cam_m - *n.p_imu_cam_m).norm(), 1e-9);
  EXPECT_LT((*a.accel_bias_mps2 - *n.accel_bias_mps2).norm(), 1e-9);
  EXPECT_LT(a.q_imu_cam.angularDistance(n.q_imu_cam), 1e-9);
}

// Rotation-only: step 1 alone; translation and accelerometer bias are not estimated.
TEST(SimRecovery, RotationOnlyLeavesTranslationAbsent) {
  const sim::SimConfig s = full_preset(30.0);
  const sim::SimDataset d = sim::simulate(s);
  CalibrateConfig c = test::config_for_sim(s);
  c.estimate_full = false;
  const CalibrationResult r = calibrate_data(d.imu, d.trajectory, c);
  const Errors e = report("rotation-only", r, d.truth);
  EXPECT_EQ(r.status, Status::ok);
  EXPECT_EQ(r.estimate, Estimate::rotation_only);
  EXPECT_FALSE(r.p_imu_cam_m.has_value());
  EXPECT_FALSE(r.accel_bias_mps2.has_value());
  EXPECT_FALSE(r.gravity_world_mps2.has_value());
  EXPECT_FALSE(r.sigma.translation_m.has_value());
  EXPECT_LE(e.rot_deg, 0.05);
  EXPECT_LE(std::abs(e.offset_s), 0.5e-3);
}

// An accelerometer bias no IMU has is a wrong solution, not a result: with a true bias of
// 3 m/s^2 (well-excited motion, so the solve itself recovers it: measured error < 0.01 m/s^2) the
// status is failed and the warning names the bias; 1 m/s^2, still below the 2 m/s^2 limit, is ok.
TEST(SimRecovery, ImplausibleAccelBiasIsFailed) {
  for (const double bias : {3.0, 1.0}) {
    sim::SimConfig s = full_preset(30.0);
    s.imu.accel_bias_mps2 = Eigen::Vector3d(0.0, bias, 0.0);
    const sim::SimDataset d = sim::simulate(s);
    const CalibrationResult r = calibrate_data(d.imu, d.trajectory, test::config_for_sim(s));
    ASSERT_TRUE(r.accel_bias_mps2.has_value());
    EXPECT_NEAR(r.accel_bias_mps2->y(), bias, 0.05) << bias;
    bool warned = false;
    for (const auto& w : r.warnings) warned = warned || w.find("no working IMU has") != std::string::npos;
    EXPECT_EQ(r.status, bias > 2.0 ? Status::failed : Status::ok) << bias;
    EXPECT_EQ(warned, bias > 2.0) << bias;
    EXPECT_TRUE(untrustworthy(r, test::config_for_sim(s)) == (bias > 2.0)) << bias;
  }
}

}  // namespace
}  // namespace camimu
