// The scale verdict end to end (analysis/final_sigma_verdict.hpp): a free scale the motion does
// not determine is never `ok`; one it does stays `ok` and within its sigma.
//
// The recording: the `full` preset (60 s, rotation about all axes) seen by an SfM-like camera
// (30 Hz, 0.2 deg and 5 mm of pose noise, trajectory units of 1 / 0.03 m), its translation
// scaled down. At 10 % of the preset's translation (8 cm amplitudes) the scale is determined to
// ~2 %; at 2 % (16 mm amplitudes, accelerations ~0.02 m/s^2, near the pose noise's double
// difference) the camera's acceleration barely rises above its noise: the estimate is anywhere
// and its final sigma far beyond 10 %.
#include <gtest/gtest.h>

#include <iostream>
#include <string>

#include "camimu/pipeline/calibrate.hpp"
#include "camimu/sim/simulate.hpp"
#include "support/sim_helpers.hpp"

namespace camimu {
namespace {

sim::SimConfig low_translation(double translation_fraction) {
  sim::SimConfig s = sim::preset("full");
  s.camera.rate_hz = 30;
  s.camera.rotation_noise_deg = 0.2;
  s.camera.position_noise_m = 0.005;
  s.trajectory_world.scale = 0.03;
  for (sim::Sinusoid& term : s.motion.position_terms_m) term.amplitude *= translation_fraction;
  return s;
}

CalibrateConfig free_scale_config(const sim::SimConfig& s) {
  CalibrateConfig c = test::config_for_sim(s);
  c.solver.free_scale = true;
  return c;
}

const ParameterObservability* find(const CalibrationResult& r, const std::string& name) {
  for (const auto& p : r.observability.parameters)
    if (p.name == name) return &p;
  return nullptr;
}

TEST(ScaleVerdict, UndeterminedScaleIsDegenerateAndNamed) {
  const sim::SimConfig s = low_translation(0.02);
  const sim::SimDataset d = sim::simulate(s);
  const CalibrateConfig c = free_scale_config(s);
  const CalibrationResult r = calibrate_data(d.imu, d.trajectory, c);
  std::cout << "[low translation 2 %] status " << status_name(r.status) << ", scale " << r.scale
            << " (truth 0.03), sigma " << (r.sigma.scale ? *r.sigma.scale : -1) << std::endl;
  EXPECT_EQ(r.status, Status::degenerate);
  EXPECT_TRUE(untrustworthy(r, c));  // exit 3 without --allow-degenerate
  const ParameterObservability* p = find(r, "log_scale");
  ASSERT_NE(p, nullptr);
  EXPECT_EQ(p->verdict, Verdict::unobservable) << p->note;
  bool named = false;
  for (const std::string& a : r.observability.advice) named = named || a.find("scale") != std::string::npos;
  EXPECT_TRUE(named);
  // The table and the printed sigma agree: an unobservable scale's printed sigma (if any) is
  // above the 10 % limit.
  if (r.sigma.scale) {
    EXPECT_GT(*r.sigma.scale / r.scale, 0.1);
  }
}

// 3 sigma: the sigma's own coverage (the length check and the errors-in-variables bias included).
TEST(ScaleVerdict, DeterminedScaleStaysOk) {
  const sim::SimConfig s = low_translation(0.1);
  const sim::SimDataset d = sim::simulate(s);
  const CalibrationResult r = calibrate_data(d.imu, d.trajectory, free_scale_config(s));
  std::cout << "[low translation 10 %] status " << status_name(r.status) << ", scale " << r.scale
            << " (truth 0.03), sigma " << (r.sigma.scale ? *r.sigma.scale : -1) << std::endl;
  EXPECT_EQ(r.status, Status::ok);
  ASSERT_TRUE(r.sigma.scale.has_value());
  EXPECT_LT(std::abs(r.scale - 0.03), 3 * *r.sigma.scale);
  EXPECT_LT(*r.sigma.scale / r.scale, 0.1);
}

}  // namespace
}  // namespace camimu
