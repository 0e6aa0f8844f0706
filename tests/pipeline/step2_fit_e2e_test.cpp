// End to end in memory: step 2's fit (calib/step2_fit.hpp) keeps a correct simulation ok with its
// ratio written, and refuses a misread position meaning, naming the reading that fits.
#include <gtest/gtest.h>

#include <filesystem>
#include <functional>
#include <string>

#include "camimu/core/log.hpp"
#include "camimu/io/imu_csv.hpp"
#include "camimu/io/trajectory_reader.hpp"
#include "camimu/pipeline/calibrate.hpp"
#include "camimu/sim/simulate.hpp"
#include "support/paths.hpp"
#include "support/sim_helpers.hpp"

namespace camimu {
namespace {

using test::Quiet;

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
// the ratio is near 1 (the velocity-free values hold no fitted velocity); it must be within the
// bound, and written.
TEST(Step2FitEndToEnd, CorrectSimulationStaysOkWithTheRatioWritten) {
  const Quiet quiet;
  const sim::SimDataset d = full_sim();
  const CalibrationResult r = calibrate_data(d.imu, d.trajectory, sim_config());
  EXPECT_EQ(r.status, Status::ok);
  ASSERT_TRUE(r.step2.fit.computed);
  EXPECT_GT(r.step2.fit.ratio, 0.0);
  EXPECT_LE(r.step2.fit.ratio, r.step2.fit.bound);
  EXPECT_GT(r.step2.fit.rows, 100u);
  EXPECT_FALSE(any_warning(r, "step 2 does not fit"));
}

// 10 s of the `full` simulation with default options (what the Slurm batch test runs): the
// velocity-free values leave no solved velocity's noise in the residuals, so a correct short run
// is near 1 (measured 0.91-1.03 on seeds 1-7; before, the velocity rows gave 5.6-5.8 against 5.4)
// and ok; the estimate is the truth's (lever arm within 5 mm, about 3 of its sigmas).
TEST(Step2FitEndToEnd, ShortSimulationsWithDefaultsFitAndStayOk) {
  const Quiet quiet;
  for (uint64_t seed : {1, 2, 3}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    sim::SimConfig s = sim::preset("full");
    s.duration_s = 10.0;
    s.seed = seed;
    const sim::SimDataset d = sim::simulate(s);
    CalibrateConfig c;
    c.source = "test";
    const CalibrationResult r = calibrate_data(d.imu, d.trajectory, c);
    ASSERT_TRUE(r.step2.fit.computed);
    EXPECT_LE(r.step2.fit.ratio, r.step2.fit.bound);
    EXPECT_LT(r.step2.fit.ratio, 2.0);
    EXPECT_EQ(r.status, Status::ok);
    EXPECT_FALSE(any_warning(r, "step 2 does not fit"));
    ASSERT_TRUE(r.p_imu_cam_m);
    EXPECT_LT((*r.p_imu_cam_m - d.truth.p_imu_cam_m).norm(), 5e-3);
  }
}

// The positions written as the translation of T_cam_world (-R_cam_world c) and read as the camera
// centre: the rotations agree (they are untouched), step 2's residuals are far above the noise,
// and the refusal names the position meaning and the setting that undoes it.
TEST(Step2FitEndToEnd, TranslationOfTcamWorldReadAsCentreIsRefusedAndNamed) {
  const Quiet quiet;
  sim::SimDataset d = full_sim();
  for (StampedPose& p : d.trajectory.poses) p.p_world_cam = -(p.q_world_cam.conjugate() * p.p_world_cam);
  const CalibrationResult r = calibrate_data(d.imu, d.trajectory, sim_config());
  EXPECT_EQ(r.status, Status::failed);
  EXPECT_TRUE(untrustworthy(r, sim_config()));
  ASSERT_TRUE(r.step2.fit.computed);
  EXPECT_GT(r.step2.fit.ratio, r.step2.fit.bound);
  EXPECT_TRUE(any_warning(r, "step 2 does not fit"));
  EXPECT_NE(r.acceptance.diagnosis.find("translation of T_cam_world"), std::string::npos) << r.acceptance.diagnosis;
  EXPECT_NE(r.acceptance.diagnosis.find("trajectory.position: t_cam_world"), std::string::npos)
      << r.acceptance.diagnosis;
}

// A shared recording with its positions rewritten by `misread` and read as the camera centre in
// metres: not ok, and the refusal names `named` (the reading or unit that fits) and the setting.
void check_misread(const std::string& imu_path, const std::string& traj_path, const TrajectoryFormat& format,
                   const std::function<void(StampedPose&)>& misread, const std::string& named,
                   const std::string& setting) {
  const Quiet quiet;
  CalibrateConfig c;
  c.imu_path = imu_path;
  const ImuSeries imu = read_imu_csv(imu_path, c.imu_format);
  Trajectory traj = read_trajectory(traj_path, format);
  c.trajectory_format = format;
  for (StampedPose& p : traj.poses) misread(p);
  const CalibrationResult r = calibrate_data(imu, traj, c);
  EXPECT_EQ(r.status, Status::failed);
  ASSERT_TRUE(r.step2.fit.computed);
  EXPECT_FALSE(r.step2.fit.within());
  EXPECT_NE(r.acceptance.diagnosis.find(named), std::string::npos) << r.acceptance.diagnosis;
  EXPECT_NE(r.acceptance.diagnosis.find(setting), std::string::npos) << r.acceptance.diagnosis;
}

void translation_of_T_cam_world(StampedPose& p) { p.p_world_cam = -(p.q_world_cam.conjugate() * p.p_world_cam); }
void millimetres(StampedPose& p) { p.p_world_cam *= 1000.0; }
void kilometres(StampedPose& p) { p.p_world_cam *= 1e-3; }

// Measured (tools/any_rig/misread_variants.py): MH_01 ratios 22 and 3094, TUM-VI room1 378 and
// 9315, against bounds of 5.2-7.1 (over composites of the balanced length); MH_01 x0.001 4.2
// against 5.4 over its rows, but the scale it asks for is about 1000 (scale_misfit). The correct
// files give 0.21 and 5.8 against 5.1 and 6.2 (tools/any_rig/cases.py).
TEST(Step2FitEndToEnd, SharedMisreadPositionsAreRefusedAndNamed) {
  if (test::shared_euroc_dir().empty()) GTEST_SKIP() << "../shared data absent";
  namespace fs = std::filesystem;
  const fs::path mh = fs::path(test::shared_euroc_dir()) / "MH_01_easy";
  const fs::path room = fs::path(test::shared_euroc_dir()).parent_path() / "tumvi" / "room1";
  const std::string mh_imu = (mh / "mav0" / "imu0" / "data.csv").string(),
                    mh_traj = (mh / "cam0_groundtruth.tum").string();
  const std::string tv_imu = (room / "imu0.csv").string(), tv_traj = (room / "cam0_gt.tum").string();
  const TrajectoryFormat tum;
  {
    SCOPED_TRACE("MH_01 translation of T_cam_world");
    check_misread(mh_imu, mh_traj, tum, translation_of_T_cam_world, "translation of T_cam_world",
                  "trajectory.position: t_cam_world");
  }
  {
    SCOPED_TRACE("MH_01 x1000");
    check_misread(mh_imu, mh_traj, tum, millimetres, "positions not in metres", "scale: free");
  }
  {
    SCOPED_TRACE("MH_01 x0.001");
    check_misread(mh_imu, mh_traj, tum, kilometres, "positions not in metres", "scale: free");
  }
  {
    SCOPED_TRACE("TUM-VI room1 translation of T_cam_world");
    check_misread(tv_imu, tv_traj, tum, translation_of_T_cam_world, "translation of T_cam_world",
                  "trajectory.position: t_cam_world");
  }
  {
    SCOPED_TRACE("TUM-VI room1 x1000");
    check_misread(tv_imu, tv_traj, tum, millimetres, "positions not in metres", "scale: free");
  }
  {
    SCOPED_TRACE("TUM-VI room1 x0.001");
    check_misread(tv_imu, tv_traj, tum, kilometres, "positions not in metres", "scale: free");
  }
}

}  // namespace
}  // namespace camimu

namespace camimu {
namespace {

// A clock drifting by 200 ppm over 300 s with the drift held (time_offset.drift: fixed): the
// constant offset leaves step 2 misfit (measured ratio 13.9, bound 6.4), and the refusal names
// the drift the offset windows measure (200 +- 0.3 ppm), not a misreading.
TEST(Step2FitEndToEnd, DriftingClockIsNamedAsTheCause) {
  const Quiet quiet;
  sim::SimConfig s = sim::preset("full");
  s.duration_s = 300.0;
  s.camera.time_offset_s = 0.012;
  s.camera.clock_drift_ppm = 200.0;
  const sim::SimDataset d = sim::simulate(s);
  CalibrateConfig c = test::config_for_sim(s);
  c.clock_drift = DriftMode::fixed;
  const CalibrationResult r = calibrate_data(d.imu, d.trajectory, c);
  EXPECT_EQ(r.status, Status::failed);
  EXPECT_NE(r.acceptance.diagnosis.find("a drifting camera clock"), std::string::npos) << r.acceptance.diagnosis;
  EXPECT_NE(r.acceptance.diagnosis.find("--clock-drift estimate"), std::string::npos) << r.acceptance.diagnosis;
  EXPECT_TRUE(any_warning(r, "a drifting camera clock"));
}

}  // namespace
}  // namespace camimu
