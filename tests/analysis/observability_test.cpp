// Observability verdicts on the simulator presets (issue "Trust"): each preset's motion leaves
// exactly the directions math-note §5 predicts undetermined, those are held and not reported as
// estimated, and the observable parameters stay accurate.
#include <gtest/gtest.h>

#include <map>

#include "camimu/analysis/observability.hpp"
#include "camimu/core/errors.hpp"
#include "camimu/pipeline/calibrate.hpp"
#include "camimu/sim/simulate.hpp"
#include "support/sim_helpers.hpp"

namespace camimu {
namespace {

std::map<std::string, std::string> verdicts(const CalibrationResult& r) {
  std::map<std::string, std::string> v;
  for (const auto& p : r.observability.parameters) v[p.name] = p.verdict;
  return v;
}

CalibrationResult run_preset(const std::string& name, sim::SimDataset* out = nullptr) {
  sim::SimConfig s = sim::preset(name);
  s.duration_s = 40.0;
  const sim::SimDataset d = sim::simulate(s);
  if (out) *out = d;
  return calibrate_data(d.imu, d.trajectory, test::config_for_sim(s));
}

TEST(Observability, FullPresetEverythingObservable) {
  sim::SimDataset d;
  const CalibrationResult r = run_preset("full", &d);
  EXPECT_EQ(r.status, "ok");
  for (const auto& p : r.observability.parameters)
    if (p.verdict != "fixed") {
      EXPECT_EQ(p.verdict, "observable") << p.name << ": " << p.note;
    }
  EXPECT_GT(r.observability.time_offset_excitation_snr, 10.0);
}

TEST(Observability, YawOnlyLeavesTranslationAlongTheAxisFree) {
  sim::SimDataset d;
  const CalibrationResult r = run_preset("yaw-only", &d);
  const auto v = verdicts(r);
  EXPECT_EQ(r.status, "degenerate");
  EXPECT_EQ(v.at("translation_m.z"), "unobservable");  // IMU z is parallel to the yaw axis here
  EXPECT_EQ(v.at("translation_m.x"), "observable");
  EXPECT_EQ(v.at("translation_m.y"), "observable");
  EXPECT_EQ(v.at("time_offset_s"), "observable");
  // Not reported as estimated: no translation sigma, and z held at the prior 0.
  EXPECT_FALSE(r.sigma.translation_m.has_value());
  ASSERT_TRUE(r.p_imu_cam_m.has_value());
  EXPECT_NEAR(r.p_imu_cam_m->z(), 0.0, 1e-4);
  // The determined components stay accurate (sim noise gives ~1 mm; 3 mm is the step-2 target).
  EXPECT_NEAR(r.p_imu_cam_m->x(), d.truth.p_imu_cam_m.x(), 3e-3);
  EXPECT_NEAR(r.p_imu_cam_m->y(), d.truth.p_imu_cam_m.y(), 3e-3);
  // Rotation about the IMU x/y axes comes from the gyro (step 1) and is accurate. About the yaw
  // axis only the accelerometer determines it (reported sigma 0.16 deg here), and only given
  // p_imu_cam.z: the held solve pins p_z at the prior 0 (truth 9.8 mm), and yaw settles 0.74 deg
  // off on this realisation (4.7 sigma; 0.32 deg on configs/sim_yaw_only.yaml; with the true p_z
  // as prior it lands on the true yaw). Known limitation (docs/observability.md, issue notes);
  // asserted loosely so a regression shows.
  const Eigen::Vector3d err = test::rotation_error_axes_deg(d.truth.q_imu_cam, r.q_imu_cam);
  EXPECT_LT(std::abs(err.x()), 0.1) << err.transpose();
  EXPECT_LT(std::abs(err.y()), 0.1) << err.transpose();
  EXPECT_LT(std::abs(err.z()), 1.0) << err.transpose();
  EXPECT_NEAR(r.time_offset_s, d.truth.time_offset_s, 1e-3);
  EXPECT_FALSE(r.observability.advice.empty());
}

TEST(Observability, PlanarAsYawOnly) {
  // math-note §5: rotation about the vertical only -> p_imu_cam along that axis is a null direction.
  const CalibrationResult r = run_preset("planar");
  const auto v = verdicts(r);
  EXPECT_EQ(r.status, "degenerate");
  EXPECT_EQ(v.at("translation_m.z"), "unobservable");
  EXPECT_EQ(v.at("translation_m.x"), "observable");
  EXPECT_EQ(v.at("accel_bias_mps2.z"), "observable");  // |g| fixed: b_a along g is determined
}

TEST(Observability, SingleAxisLeavesTranslationAlongTheAxisFree) {
  sim::SimDataset d;
  const CalibrationResult r = run_preset("single-axis", &d);
  const auto v = verdicts(r);
  EXPECT_EQ(r.status, "degenerate");
  // Default axis (1, 0, 1)/sqrt(2): the x and z components share the null direction, y is free.
  EXPECT_EQ(v.at("translation_m.x"), "unobservable");
  EXPECT_EQ(v.at("translation_m.z"), "unobservable");
  EXPECT_EQ(v.at("translation_m.y"), "observable");
  // The part perpendicular to the axis is still estimated: (x - z)/sqrt(2) matches the truth.
  ASSERT_TRUE(r.p_imu_cam_m.has_value());
  const double perp_est = (r.p_imu_cam_m->x() - r.p_imu_cam_m->z()) / std::sqrt(2.0);
  const double perp_true = (d.truth.p_imu_cam_m.x() - d.truth.p_imu_cam_m.z()) / std::sqrt(2.0);
  EXPECT_NEAR(perp_est, perp_true, 3e-3);
  EXPECT_NEAR(r.p_imu_cam_m->x() + r.p_imu_cam_m->z(), 0.0, 1e-4);  // held at the prior 0
}

TEST(Observability, ConstantRateLeavesTimeOffsetFree) {
  const CalibrationResult r = run_preset("constant-rate");
  const auto v = verdicts(r);
  EXPECT_EQ(r.status, "degenerate");
  EXPECT_EQ(v.at("time_offset_s"), "unobservable");
  EXPECT_LT(r.observability.time_offset_excitation_snr, 3.0);
  EXPECT_FALSE(r.sigma.time_offset_s.has_value());
  EXPECT_NEAR(r.time_offset_s, 0.0, 1e-6);  // held at the prior 0 s
}

TEST(Observability, StillRefusesStepOne) {
  sim::SimConfig s = sim::preset("still");
  s.duration_s = 20.0;
  const sim::SimDataset d = sim::simulate(s);
  EXPECT_THROW(calibrate_data(d.imu, d.trajectory, test::config_for_sim(s)), CalibrationError);
}

TEST(Observability, UntrustworthyUnlessAllowed) {
  CalibrateConfig c;
  CalibrationResult r;
  r.status = "degenerate";
  EXPECT_TRUE(untrustworthy(r, c));
  c.allow_degenerate = true;
  EXPECT_FALSE(untrustworthy(r, c));
  r.status = "failed";
  EXPECT_TRUE(untrustworthy(r, c));
}

TEST(Observability, TimeOffsetSnrSeparatesConstantFromVaryingRate) {
  RateSeries constant, varying;
  for (int k = 0; k < 200; ++k) {
    const double t = 0.05 * k;
    constant.t_s.push_back(t);
    varying.t_s.push_back(t);
    constant.gyro_radps.push_back(Eigen::Vector3d(0.3, 0.4, 0.8));
    varying.gyro_radps.push_back(Eigen::Vector3d(std::sin(2 * t), std::cos(3 * t), 0.5 * std::sin(5 * t)));
  }
  EXPECT_LT(time_offset_excitation_snr(constant, 1.7e-4), 1e-6);
  EXPECT_GT(time_offset_excitation_snr(varying, 1.7e-4), 10.0);
}

}  // namespace
}  // namespace camimu
