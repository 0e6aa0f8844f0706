// Observability verdicts on the simulator presets (issue "Trust"): each preset's motion leaves
// exactly the directions docs/math.md §5 predicts undetermined, those are held and not reported as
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
  for (const auto& p : r.observability.parameters) v[p.name] = verdict_name(p.verdict);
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
  EXPECT_EQ(r.status, Status::ok);
  for (const auto& p : r.observability.parameters)
    if (p.verdict != Verdict::fixed) {
      EXPECT_EQ(p.verdict, Verdict::observable) << p.name << ": " << p.note;
    }
  EXPECT_GT(r.observability.time_offset_excitation_snr, 10.0);
  EXPECT_TRUE(r.observability.held_prior_dependence.empty());  // nothing held, nothing propagated
}

TEST(Observability, YawOnlyLeavesTranslationAlongTheAxisFree) {
  sim::SimDataset d;
  const CalibrationResult r = run_preset("yaw-only", &d);
  const auto v = verdicts(r);
  EXPECT_EQ(r.status, Status::degenerate);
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
  ASSERT_EQ(a.status, Status::degenerate);
  ASSERT_EQ(b.status, Status::degenerate);
  ASSERT_TRUE(b.p_imu_cam_m.has_value());
  EXPECT_NEAR(b.p_imu_cam_m->z(), d.truth.p_imu_cam_m.z(), 1e-4);  // held at the new prior
  const Eigen::Vector3d diff = test::rotation_error_axes_deg(a.q_imu_cam, b.q_imu_cam);
  std::cout << "  yaw-only rotation change (2 deg start, true p_z prior) [deg] " << diff.transpose() << std::endl;
  EXPECT_LT(diff.cwiseAbs().maxCoeff(), 0.01) << diff.transpose();
  // Consistent with the propagation: no rotation entry depends on the held translation_m.z by a
  // tenth of its resolution per 5 cm prior sigma; nothing is noted, no warning.
  for (const auto& dep : a.observability.held_prior_dependence)
    EXPECT_NE(dep.parameter.rfind("rotation", 0), 0u) << dep.parameter;
  for (const auto& p : a.observability.parameters)
    EXPECT_EQ(p.note.find("determined only given"), std::string::npos) << p.name;
}

// Constant rate about one axis with the IMU standing still: R_imu_cam about the axis and gravity
// about it are an exact symmetry of the cost (analysis/single_axis.hpp). Before the single-axis
// check, this realisation's R_imu_cam came out ~140 deg off the truth with a reported sigma of
// ~1 deg. Now the rotation must not be reported as estimated, while what the motion does
// determine stays accurate: the axis itself (R_imu_cam maps the camera-frame axis onto the IMU
// axis; measured 0.003-0.016 deg over 5 seeds at 40 s, bound 0.1 deg) and the gyro bias (errors
// up to 1.3e-4 rad/s measured, reported sigma ~1e-3 because it includes the held offset's
// prior: within 3 sigma and below 5e-4).
TEST(Observability, ConstantRateRotationAboutTheAxisIsNotReported) {
  sim::SimConfig s = sim::preset("constant-rate");
  s.duration_s = 40.0;
  const sim::SimDataset d = sim::simulate(s);
  const CalibrationResult r = calibrate_data(d.imu, d.trajectory, test::config_for_sim(s));
  ASSERT_EQ(r.status, Status::degenerate);
  const ObservabilityReport& o = r.observability;
  ASSERT_TRUE(o.single_axis_analysed);
  EXPECT_LT(o.off_axis_rate_snr, 3.0);
  ASSERT_TRUE(o.cross_axis_accel_snr.has_value());
  EXPECT_LT(*o.cross_axis_accel_snr, 3.0);
  const Eigen::Vector3d axis_imu = Eigen::Vector3d(0.3, -0.4, 0.8).normalized();  // the preset's rate
  EXPECT_GT(std::abs(o.rotation_axis_imu.dot(axis_imu)), std::cos(0.01));
  // The camera-frame axis has components on all three rotation tangents: all unobservable, with
  // the symmetry named, and no rotation or gravity sigma.
  for (const char* name : {"rotation.x", "rotation.y", "rotation.z", "gravity.tangent_a", "gravity.tangent_b"}) {
    const ParameterObservability* p = find_parameter(r, name);
    ASSERT_NE(p, nullptr) << name;
    EXPECT_EQ(p->verdict, Verdict::unobservable) << name;
    EXPECT_NE(p->note.find("exact symmetry"), std::string::npos) << name << ": " << p->note;
  }
  EXPECT_FALSE(r.sigma.rotation_deg.has_value());
  EXPECT_FALSE(r.sigma.gravity_direction_deg.has_value());
  EXPECT_EQ(find_parameter(r, "time_offset_s")->verdict, Verdict::unobservable);
  bool advised = false;
  for (const auto& a : o.advice) advised = advised || a.find("about the rotation axis") != std::string::npos;
  EXPECT_TRUE(advised);
  // What is determined.
  const Eigen::Vector3d axis_cam = d.truth.q_imu_cam.conjugate() * axis_imu;
  const double axis_error_deg = std::acos(std::min(1.0, (r.q_imu_cam * axis_cam).dot(axis_imu))) * test::kRadToDeg;
  std::cout << "  constant-rate axis error " << axis_error_deg << " deg, gyro bias error "
            << (r.gyro_bias_radps - d.truth.gyro_bias_radps).transpose() << std::endl;
  EXPECT_LT(axis_error_deg, 0.1);
  ASSERT_TRUE(r.sigma.gyro_bias_radps.has_value());
  EXPECT_TRUE(test::within_sigma(r.gyro_bias_radps - d.truth.gyro_bias_radps, *r.sigma.gyro_bias_radps, 3.0));
  EXPECT_LT((r.gyro_bias_radps - d.truth.gyro_bias_radps).cwiseAbs().maxCoeff(), 5e-4);
  // Gravity on the right sheet: the accelerometer bias stays small (truth |b_a| = 0.04 m/s^2; the
  // mirrored solution this run used to reach had 16.7 m/s^2).
  ASSERT_TRUE(r.accel_bias_mps2.has_value());
  EXPECT_LT(r.accel_bias_mps2->norm(), 0.5);

  // With a configured extrinsic (CAD), the rotation about the axis is held there: given the true
  // one, R_imu_cam comes out at the truth (measured 0.006 deg; the tilt is estimated, so within
  // the 0.1 deg of the axis check above).
  CalibrateConfig cad = test::config_for_sim(s);
  cad.solver.initial_q_imu_cam = d.truth.q_imu_cam;
  cad.solver.initial_p_imu_cam_m = d.truth.p_imu_cam_m;
  const CalibrationResult r_cad = calibrate_data(d.imu, d.trajectory, cad);
  EXPECT_EQ(r_cad.status, Status::degenerate);
  EXPECT_LT(test::rotation_error_axes_deg(d.truth.q_imu_cam, r_cad.q_imu_cam).cwiseAbs().maxCoeff(), 0.1);
  EXPECT_FALSE(r_cad.sigma.rotation_deg.has_value());  // still not determined by the data

  // observability.single_axis_snr_below: 0 turns the check off (the rotation is then judged on
  // the information alone, as before it existed).
  CalibrateConfig off = test::config_for_sim(s);
  off.observability.single_axis_snr = 0.0;
  const CalibrationResult r_off = calibrate_data(d.imu, d.trajectory, off);
  for (const auto& p : r_off.observability.parameters)
    EXPECT_EQ(p.note.find("exact symmetry"), std::string::npos) << p.name;
}

// The same spin with the camera rotation noise understated 10x (SingleAxis.UnderstatedCamera...
// shows the stated noise alone would hide the symmetry): the rotation residuals' variance
// component (~10) scales the noise the check compares with, so it still fires.
TEST(Observability, ConstantRateWithUnderstatedCameraNoise) {
  sim::SimConfig s = sim::preset("constant-rate");
  s.duration_s = 40.0;
  s.imu.accel_noise_density_mps2_sqrthz = 2e-4;
  s.camera.rotation_noise_deg = 0.1;
  const sim::SimDataset d = sim::simulate(s);
  CalibrateConfig c = test::config_for_sim(s);
  c.solver.rotation_noise_deg = 0.01;
  const CalibrationResult r = calibrate_data(d.imu, d.trajectory, c);
  ASSERT_TRUE(r.observability.cross_axis_accel_snr.has_value());
  EXPECT_LT(*r.observability.cross_axis_accel_snr, 3.0);
  EXPECT_EQ(find_parameter(r, "rotation.z")->verdict, Verdict::unobservable);
  EXPECT_FALSE(r.sigma.rotation_deg.has_value());
}

TEST(Observability, PlanarAsYawOnly) {
  // docs/math.md §5: rotation about the vertical only -> p_imu_cam along that axis is a null direction.
  sim::SimDataset d;
  const CalibrationResult r = run_preset("planar", &d);
  const auto v = verdicts(r);
  EXPECT_EQ(r.status, Status::degenerate);
  EXPECT_EQ(v.at("translation_m.z"), "unobservable");
  EXPECT_EQ(v.at("translation_m.x"), "observable");
  EXPECT_EQ(v.at("accel_bias_mps2.z"), "observable");  // |g| fixed: b_a along g is determined
  // The determined values stay accurate. Rotation about the yaw axis comes from the planar
  // acceleration (measured 0.002-0.027 deg over 3 seeds at 30 and 60 s; the x/y tilt is bounded
  // as in the yaw-only test, 0.1 deg), x/y lever arm to the 3 mm step-2 target, z held at 0.
  EXPECT_LT(test::rotation_error_axes_deg(d.truth.q_imu_cam, r.q_imu_cam).cwiseAbs().maxCoeff(), 0.1);
  ASSERT_TRUE(r.p_imu_cam_m.has_value());
  EXPECT_NEAR(r.p_imu_cam_m->x(), d.truth.p_imu_cam_m.x(), 3e-3);
  EXPECT_NEAR(r.p_imu_cam_m->y(), d.truth.p_imu_cam_m.y(), 3e-3);
  EXPECT_NEAR(r.p_imu_cam_m->z(), 0.0, 1e-4);
  EXPECT_NEAR(r.time_offset_s, d.truth.time_offset_s, 1e-3);
  EXPECT_FALSE(r.sigma.translation_m.has_value());
  EXPECT_FALSE(r.observability.cross_axis_accel_snr.value_or(0) < 3.0);  // no single-axis symmetry here
}

TEST(Observability, SingleAxisLeavesTranslationAlongTheAxisFree) {
  sim::SimDataset d;
  const CalibrationResult r = run_preset("single-axis", &d);
  const auto v = verdicts(r);
  EXPECT_EQ(r.status, Status::degenerate);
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
  EXPECT_EQ(r.status, Status::degenerate);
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
  r.status = Status::degenerate;
  EXPECT_TRUE(untrustworthy(r, c));
  c.allow_degenerate = true;
  EXPECT_FALSE(untrustworthy(r, c));
  r.status = Status::failed;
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

// The same smooth motion sampled by 20 Hz and by 300 Hz poses: the excitation is judged over
// blocks of at least 50 ms, so both give the same statistic (to the blocks' discretisation), where
// consecutive 300 Hz intervals alone gave 0.017x (dt^1.5) and called the offset undetermined.
TEST(Observability, TimeOffsetSnrDoesNotFallWithThePoseRate) {
  auto series = [](double rate_hz) {
    RateSeries r;
    for (int k = 0; k < static_cast<int>(40 * rate_hz); ++k) {
      const double t = k / rate_hz;
      r.t_s.push_back(t);
      r.gyro_radps.push_back(
          Eigen::Vector3d(0.3 * std::sin(0.9 * t), 0.25 * std::cos(1.3 * t), 0.4 * std::sin(0.8 * t)));
    }
    return r;
  };
  const double at20 = time_offset_excitation_snr(series(20.0), 1.7e-4);
  const double at300 = time_offset_excitation_snr(series(300.0), 1.7e-4);
  EXPECT_GT(at20, 3.0);
  EXPECT_NEAR(at300 / at20, 1.0, 0.1);
}

}  // namespace
}  // namespace camimu
