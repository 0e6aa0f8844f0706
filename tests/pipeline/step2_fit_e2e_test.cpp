// End to end in memory: step 2's fit (calib/step2_fit.hpp) keeps a correct simulation ok with its
// ratio written, and refuses a misread position meaning, naming the reading that fits.
#include <gtest/gtest.h>

#include <string>

#include "camimu/core/log.hpp"
#include "camimu/pipeline/calibrate.hpp"
#include "camimu/sim/simulate.hpp"
#include "support/sim_helpers.hpp"

namespace camimu {
namespace {

struct Quiet {
  Quiet() { log::set_level(log::Level::error); }
  ~Quiet() { log::set_level(log::Level::warn); }
};

sim::SimDataset full_sim() {
  sim::SimConfig s = sim::preset("full");
  s.duration_s = 40.0;
  return sim::simulate(s);
}

CalibrateConfig sim_config() {
  sim::SimConfig s = sim::preset("full");
  return test::config_for_sim(s);
}

bool any_warning(const CalibrationResult& r, const std::string& text) {
  for (const std::string& w : r.warnings)
    if (w.find(text) != std::string::npos) return true;
  return false;
}

// The simulation's noise is what the statistic models (white accelerometer and pose noise), so
// the ratio is near or below 1 (the velocities' fit takes some of the residual); it must be
// within the bound, and written.
TEST(Step2FitEndToEnd, CorrectSimulationStaysOkWithTheRatioWritten) {
  const Quiet quiet;
  const sim::SimDataset d = full_sim();
  const CalibrationResult r = calibrate_data(d.imu, d.trajectory, sim_config());
  EXPECT_EQ(r.status, "ok");
  ASSERT_TRUE(r.step2.fit.computed);
  EXPECT_GT(r.step2.fit.ratio, 0.0);
  EXPECT_LE(r.step2.fit.ratio, r.step2.fit.bound);
  EXPECT_GT(r.step2.fit.rows, 100u);
  EXPECT_FALSE(any_warning(r, "step 2 does not fit"));
}

// The positions written as the translation of T_cam_world (-R_cam_world c) and read as the camera
// centre: the rotations agree (they are untouched), step 2's residuals are far above the noise,
// and the refusal names the position meaning and the setting that undoes it.
TEST(Step2FitEndToEnd, TranslationOfTcamWorldReadAsCentreIsRefusedAndNamed) {
  const Quiet quiet;
  sim::SimDataset d = full_sim();
  for (StampedPose& p : d.trajectory.poses) p.p_world_cam = -(p.q_world_cam.conjugate() * p.p_world_cam);
  const CalibrationResult r = calibrate_data(d.imu, d.trajectory, sim_config());
  EXPECT_EQ(r.status, "failed");
  EXPECT_TRUE(untrustworthy(r, sim_config()));
  ASSERT_TRUE(r.step2.fit.computed);
  EXPECT_GT(r.step2.fit.ratio, r.step2.fit.bound);
  EXPECT_TRUE(any_warning(r, "step 2 does not fit"));
  EXPECT_NE(r.acceptance.diagnosis.find("translation of T_cam_world"), std::string::npos) << r.acceptance.diagnosis;
  EXPECT_NE(r.acceptance.diagnosis.find("trajectory.position: t_cam_world"), std::string::npos)
      << r.acceptance.diagnosis;
}

}  // namespace
}  // namespace camimu
