// Observability verdicts on the simulator presets (issue "Trust"): each preset's motion leaves
// exactly the directions math-note §5 predicts undetermined, those are held and not reported as
// estimated, and the observable parameters stay accurate.
#include <gtest/gtest.h>

#include <iostream>
#include <map>
#include <set>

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
  EXPECT_TRUE(r.observability.held_prior_dependence.empty());  // nothing held, nothing propagated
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
  // Rotation about the IMU x/y axes comes from the gyro (step 1). About the yaw axis only the
  // accelerometer determines it (reported sigma ~0.16 deg). Until the held directions dropped
  // their negligible components (analysis/observability.cpp), a 1e-4 rotation component of the
  // held lever-arm direction pinned yaw near its closed-form start: it came out 0.74 deg off here
  // (4.7 sigma). Now the error must be inside 3 reported sigmas (a correct Gaussian sigma fails
  // that with 0.3 % probability; the run is deterministic) and below the 0.1 deg of x/y.
  const Eigen::Vector3d err = test::rotation_error_axes_deg(d.truth.q_imu_cam, r.q_imu_cam);
  ASSERT_TRUE(r.sigma.rotation_deg.has_value());
  std::cout << "  yaw-only rotation err [deg] " << err.transpose() << " sigma " << r.sigma.rotation_deg->transpose()
            << std::endl;
  EXPECT_TRUE(test::within_sigma(err, *r.sigma.rotation_deg, 3.0)) << err.transpose();
  EXPECT_LT(err.cwiseAbs().maxCoeff(), 0.1) << err.transpose();
  EXPECT_NEAR(r.time_offset_s, d.truth.time_offset_s, 1e-3);
  EXPECT_FALSE(r.observability.advice.empty());
  // The held rerun's stage times carry their own names: calibration.yaml's stage_times_s map
  // must not repeat a key.
  std::set<std::string> stages;
  for (const auto& stage : r.solver.stage_times_s) EXPECT_TRUE(stages.insert(stage.first).second) << stage.first;
  EXPECT_TRUE(stages.count("step2") && stages.count("held_step2"));
}

const HeldDependence* find_dependence(const CalibrationResult& r, const std::string& parameter, const std::string& held) {
  for (const auto& d : r.observability.held_prior_dependence)
    if (d.parameter == parameter && d.held == held) return &d;
  return nullptr;
}

const ParameterObservability* find_parameter(const CalibrationResult& r, const std::string& name) {
  for (const auto& p : r.observability.parameters)
    if (p.name == name) return &p;
  return nullptr;
}

// The held yaw-only solve must not depend on where it starts nor (the data say: sensitivity
// ~1e-5 deg/mm) on the lever-arm prior along the axis. Start 2 deg off in yaw about the IMU z
// axis, with the prior p_z at the truth (9.8 mm) instead of 0: yaw must agree with the default
// run to 0.01 deg (a sixth of the 1e-3 rad resolution; before the fix the held yaw followed its
// start at 6 %, i.e. 0.12 deg here, and moved with the rotation hold value).
TEST(Observability, YawOnlyHeldYawIndependentOfStartAndLeverArmPrior) {
  sim::SimConfig s = sim::preset("yaw-only");
  s.duration_s = 40.0;
  const sim::SimDataset d = sim::simulate(s);
  const CalibrateConfig c = test::config_for_sim(s);
  const CalibrationResult a = calibrate_data(d.imu, d.trajectory, c);
  CalibrateConfig moved = c;
  moved.solver.initial_q_imu_cam =
      Eigen::Quaterniond(Eigen::AngleAxisd(2.0 / test::kRadToDeg, Eigen::Vector3d::UnitZ())) * d.truth.q_imu_cam;
  moved.solver.initial_p_imu_cam_m = d.truth.p_imu_cam_m;
  const CalibrationResult b = calibrate_data(d.imu, d.trajectory, moved);
  ASSERT_EQ(a.status, "degenerate");
  ASSERT_EQ(b.status, "degenerate");
  ASSERT_TRUE(b.p_imu_cam_m.has_value());
  EXPECT_NEAR(b.p_imu_cam_m->z(), d.truth.p_imu_cam_m.z(), 1e-4);  // held at the new prior
  const Eigen::Vector3d diff = test::rotation_error_axes_deg(a.q_imu_cam, b.q_imu_cam);
  std::cout << "  yaw-only rotation change (2 deg start, true p_z prior) [deg] " << diff.transpose() << std::endl;
  EXPECT_LT(diff.cwiseAbs().maxCoeff(), 0.01) << diff.transpose();
  // Consistent with the propagation: no rotation entry depends on the held translation_m.z by a
  // tenth of its resolution per 5 cm prior sigma; nothing is noted, no warning.
  for (const auto& dep : a.observability.held_prior_dependence) EXPECT_NE(dep.parameter.rfind("rotation", 0), 0u) << dep.parameter;
  for (const auto& p : a.observability.parameters) EXPECT_EQ(p.note.find("determined only given"), std::string::npos) << p.name;
}

// Constant rate: the time offset is held at 0 (truth 10 ms) and, at the held solution, R_imu_cam
// depends on it (the rotation residual's offset term is the camera rate rotated into the IMU
// frame). End to end: the rotation carries the note and the warning, and its sigma includes the
// 0.02 s prior's part (|d rotation.z / d offset| * 0.02 s). Not asserted here: accuracy. On this
// preset the held solve's R_imu_cam is ~140 deg off the truth (before and after the held-prior
// work; the rotation about the single constant axis lands in another minimum), which no local
// sigma can describe: an open problem (docs/observability.md). The propagation algebra itself is
// checked in held_prior_test.cpp.
TEST(Observability, ConstantRateRotationDependsOnTheHeldTimeOffset) {
  sim::SimConfig s = sim::preset("constant-rate");
  s.duration_s = 40.0;
  const sim::SimDataset d = sim::simulate(s);
  const CalibrationResult r = calibrate_data(d.imu, d.trajectory, test::config_for_sim(s));
  ASSERT_EQ(r.status, "degenerate");
  const HeldDependence* dep = find_dependence(r, "rotation.z", "time_offset_s");
  ASSERT_NE(dep, nullptr);
  EXPECT_EQ(dep->held_unit, "s");
  EXPECT_EQ(dep->parameter_unit, "deg");
  EXPECT_NEAR(dep->held_prior_sigma, 0.02, 1e-12);
  EXPECT_NEAR(dep->shift_per_prior_sigma, 0.02 * std::abs(dep->per_held_unit), 1e-12);
  const ParameterObservability* p = find_parameter(r, "rotation.z");
  ASSERT_NE(p, nullptr);
  EXPECT_NE(p->note.find("determined only given the held time_offset_s prior"), std::string::npos) << p->note;
  bool warned = false;
  for (const auto& w : r.warnings) warned = warned || w.find("determined only given the held time_offset_s prior") != std::string::npos;
  EXPECT_TRUE(warned);
  ASSERT_TRUE(r.sigma.rotation_deg.has_value());
  std::cout << "  constant-rate rotation.z: " << dep->per_held_unit * 1e-3 << " deg per ms of the held offset, sigma "
            << r.sigma.rotation_deg->z() << " deg" << std::endl;
  EXPECT_GE(r.sigma.rotation_deg->z(), dep->shift_per_prior_sigma * 0.999);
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
