// Clocks that drift (issue 28), end to end on camimu's simulator: the drift estimated where the
// windows determine it, the offset right at both ends of the recording, no drift reported where
// there is none, and a step in the offset warned with its time.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "camimu/pipeline/calibrate.hpp"
#include "camimu/sim/simulate.hpp"
#include "support/sim_helpers.hpp"

namespace camimu {
namespace {

struct DriftRun {
  CalibrationResult r;
  double end_error_s = 0;  // the larger offset error at the first and last pose
};

// The offset at camera stamp t (the file's clock): estimated vs simulated.
DriftRun run(const sim::SimConfig& s, DriftMode mode = DriftMode::automatic) {
  const sim::SimDataset d = sim::simulate(s);
  CalibrateConfig c = test::config_for_sim(s);
  c.clock_drift = mode;
  DriftRun out;
  out.r = calibrate_data(d.imu, d.trajectory, c);
  const double t_ref_true = 1e-9 * static_cast<double>(d.truth.time_reference_ns);
  for (const auto& p : {d.trajectory.poses.front(), d.trajectory.poses.back()}) {
    const double t = 1e-9 * static_cast<double>(p.t_ns);
    const double est = out.r.time_offset_s + 1e-6 * out.r.clock_drift_ppm * (t - out.r.time_reference_s);
    const double truth = d.truth.time_offset_s + 1e-6 * d.truth.clock_drift_ppm * (t - t_ref_true);
    out.end_error_s = std::max(out.end_error_s, std::abs(est - truth));
  }
  std::cout << "[drift " << s.camera.clock_drift_ppm << " ppm, " << s.duration_s << " s] status "
            << status_name(out.r.status) << ", drift " << out.r.clock_drift_ppm << " ppm ("
            << out.r.alignment.drift_note << "), end error " << 1e3 * out.end_error_s << " ms" << std::endl;
  return out;
}

sim::SimConfig drifting(double duration_s, double ppm, double imu_hz = 200.0, double cam_hz = 20.0) {
  sim::SimConfig s = sim::preset("full");
  s.duration_s = duration_s;
  s.imu.rate_hz = imu_hz;
  s.camera.rate_hz = cam_hz;
  s.camera.time_offset_s = 0.012;
  s.camera.clock_drift_ppm = ppm;
  return s;
}

// The targets: drift within +-5 ppm, offset within 0.5 ms at both ends (measured: 199.98
// ppm, -80.00 ppm; ends within 0.01 ms).
TEST(ClockDrift, EstimatedAndTheOffsetRightAtBothEnds) {
  for (const auto& [duration, ppm] : {std::pair<double, double>{300.0, 200.0}, {600.0, -80.0}}) {
    const DriftRun d = run(drifting(duration, ppm));
    EXPECT_EQ(d.r.status, Status::ok);
    EXPECT_TRUE(d.r.alignment.drift_applied);
    EXPECT_NEAR(d.r.clock_drift_ppm, ppm, 5.0);
    EXPECT_LT(d.end_error_s, 0.5e-3);
    ASSERT_TRUE(d.r.sigma.clock_drift_ppm.has_value());
    EXPECT_LE(std::abs(d.r.clock_drift_ppm - ppm), 3 * *d.r.sigma.clock_drift_ppm);
  }
}

// No drift: held (or within 3 ppm), the result that of a constant offset; `fixed` holds it too.
TEST(ClockDrift, NoneInTheDataIsHeld) {
  const DriftRun d = run(drifting(300.0, 0.0));
  EXPECT_EQ(d.r.status, Status::ok);
  EXPECT_LE(std::abs(d.r.clock_drift_ppm), 3.0);
  EXPECT_LE(std::abs(d.r.alignment.drift_estimate_ppm), 3.0);
  EXPECT_LT(d.end_error_s, 0.5e-3);
  const DriftRun f = run(drifting(300.0, 200.0), DriftMode::fixed);
  EXPECT_EQ(f.r.clock_drift_ppm, 0.0);
  EXPECT_FALSE(f.r.alignment.drift_applied);
  EXPECT_NEAR(f.r.alignment.drift_estimate_ppm, 200.0, 5.0);  // still measured and reported
  bool warned = false;
  for (const auto& w : f.r.warnings)
    warned = warned || w.find("held at 0 (time_offset.drift: fixed)") != std::string::npos;
  EXPECT_TRUE(warned);
}

// A 5 ms step at mid-recording (IMU time 150 s): warned, with its time within 30 s, and the drift
// not applied in auto (the line does not describe the offset).
TEST(ClockDrift, StepIsWarnedWithItsTime) {
  sim::SimConfig s = drifting(300.0, 0.0);
  s.camera.offset_steps = {{150.0, 0.005}};
  const DriftRun d = run(s);
  bool warned = false;
  for (const auto& w : d.r.warnings) {
    const size_t at = w.find("the time offset steps by 5 ms");
    if (at == std::string::npos) continue;
    warned = true;
    const size_t after = w.find(" s after the first pose");
    ASSERT_NE(after, std::string::npos) << w;
    const size_t open = w.rfind('(', after);
    const double t = std::stod(w.substr(open + 1, after - open - 1));
    EXPECT_NEAR(t, 150.0 - 0.5, 30.0) << w;  // the camera starts 0.5 s (the margin) after the IMU
  }
  EXPECT_TRUE(warned);
  EXPECT_FALSE(d.r.alignment.drift_applied);
}

// A drift step 1 determines, and a 5 ms step the windows find (fitted beside step 2): auto holds
// the drift, and step 2 runs again with it held, so the result is that of deciding before step 2:
// no drift, no drift sigma, the step warned.
TEST(ClockDrift, StepHoldsADriftStepOneKept) {
  sim::SimConfig s = drifting(300.0, 100.0);
  s.camera.offset_steps = {{150.0, 0.005}};
  const DriftRun d = run(s);
  bool warned = false;
  for (const auto& w : d.r.warnings) warned = warned || w.find("the time offset steps by") != std::string::npos;
  EXPECT_TRUE(warned);
  EXPECT_TRUE(d.r.alignment.step_found);
  EXPECT_FALSE(d.r.alignment.drift_applied);
  EXPECT_EQ(d.r.clock_drift_ppm, 0.0);
  EXPECT_FALSE(d.r.sigma.clock_drift_ppm.has_value());
  EXPECT_NE(d.r.alignment.drift_note.find("show a step"), std::string::npos) << d.r.alignment.drift_note;
}

}  // namespace
}  // namespace camimu
