// Coarse time alignment (align_time) on simulated data with a known offset: accuracy against the
// grid step, the reported curve and peak statistics, the whole-span clock-base search and its cost,
// and the input errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "camimu/core/errors.hpp"
#include "camimu/sim/simulate.hpp"
#include "camimu/sync/rotation_misfit.hpp"
#include "camimu/sync/time_alignment.hpp"
#include "support/stamped_between.hpp"

namespace camimu {
namespace {

sim::SimDataset simulate(double duration_s, double offset_s, double clock_offset_s = 0.0, double imu_hz = 200.0,
                         double cam_hz = 20.0, const std::string& preset = "full") {
  sim::SimConfig s = sim::preset(preset);
  s.duration_s = duration_s;
  s.imu.rate_hz = imu_hz;
  s.camera.rate_hz = cam_hz;
  s.camera.time_offset_s = offset_s;
  s.camera.clock_offset_s = clock_offset_s;
  return sim::simulate(s);
}

TimeAlignment align(const sim::SimDataset& d, const TimeAlignmentOptions& o = {}) {
  return align_time(d.imu.samples, d.trajectory.poses, o);
}

// A fifth of the 5 ms grid step, well above the error on this data (~0.05 ms).
constexpr double kTolS = 1e-3;

TEST(TimeAlignment, RecoversOffsetsAcrossTheWindow) {
  for (double offset : {0.0, 0.0123, 0.05, -0.3, 0.45, -0.45}) {
    const TimeAlignment a = align(simulate(30.0, offset));
    SCOPED_TRACE("offset " + std::to_string(offset));
    EXPECT_NEAR(a.time_offset_s, offset, kTolS);
    EXPECT_EQ(a.clock_offset_s, 0.0);
    EXPECT_GT(a.peak_correlation, 0.99);
    EXPECT_LT(a.second_peak_correlation, 0.9 * a.peak_correlation);
    EXPECT_FALSE(a.weak_peak);
    EXPECT_TRUE(a.warnings.empty());
  }
}

// 1 kHz IMU, 30 Hz camera: the coarse step is 8 IMU periods there; the fine grid still decides.
TEST(TimeAlignment, HighRateImuWithinAFractionOfTheStep) {
  const TimeAlignment a = align(simulate(60.0, 0.017, 0.0, 1000.0, 30.0));
  EXPECT_NEAR(a.time_offset_s, 0.017, 0.2e-3);
  EXPECT_FALSE(a.weak_peak);
}

TEST(TimeAlignment, GridStepCoarserThanTheImuPeriod) {
  TimeAlignmentOptions o;
  o.grid_step_s = 0.015;  // three IMU periods
  const TimeAlignment a = align(simulate(30.0, -0.2), o);
  EXPECT_NEAR(a.time_offset_s, -0.2, 0.2 * o.grid_step_s);
}

TEST(TimeAlignment, DroppedFramesStillAlign) {
  sim::SimConfig s = sim::preset("full");
  s.duration_s = 40.0;
  s.camera.time_offset_s = 0.031;
  s.camera.drop_fraction = 0.15;
  const sim::SimDataset d = sim::simulate(s);
  const TimeAlignment a = align(d);
  EXPECT_NEAR(a.time_offset_s, 0.031, kTolS);
  EXPECT_FALSE(a.weak_peak);
}

// The curve spans the window, ascends, stays in [-1, 1], includes the fine grid (grid-step
// spacing) around the peak, and its highest point is the reported peak.
TEST(TimeAlignment, CurveCoversTheWindowAndContainsThePeak) {
  TimeAlignmentOptions o;
  o.search_window_s = 0.8;
  const TimeAlignment a = align(simulate(30.0, 0.1), o);
  ASSERT_EQ(a.curve_offsets_s.size(), a.curve_correlation.size());
  ASSERT_GT(a.curve_offsets_s.size(), 50u);
  EXPECT_NEAR(a.curve_offsets_s.front(), -0.8, 1e-9);
  EXPECT_NEAR(a.curve_offsets_s.back(), 0.8, 0.02);
  for (size_t i = 1; i < a.curve_offsets_s.size(); ++i) EXPECT_GT(a.curve_offsets_s[i], a.curve_offsets_s[i - 1]);
  for (double c : a.curve_correlation) {
    EXPECT_GE(c, -1.0);
    EXPECT_LE(c, 1.0);
  }
  const size_t best = static_cast<size_t>(std::max_element(a.curve_correlation.begin(), a.curve_correlation.end()) -
                                          a.curve_correlation.begin());
  EXPECT_NEAR(a.curve_correlation[best], a.peak_correlation, 1e-9);
  EXPECT_NEAR(a.curve_offsets_s[best], 0.1, 0.005);
  ASSERT_GT(best, 0u);
  ASSERT_LT(best + 1, a.curve_offsets_s.size());
  EXPECT_NEAR(a.curve_offsets_s[best + 1] - a.curve_offsets_s[best], 0.005, 1e-9);
  EXPECT_NEAR(a.curve_offsets_s[best] - a.curve_offsets_s[best - 1], 0.005, 1e-9);
}

TEST(TimeAlignment, PeakAtTheWindowEdgeWarns) {
  TimeAlignmentOptions o;
  o.search_window_s = 0.2;
  const TimeAlignment a = align(simulate(30.0, 0.35), o);
  ASSERT_FALSE(a.warnings.empty());
  EXPECT_NE(a.warnings.front().find("edge of the search window"), std::string::npos);
}

// Without rotation changes the rates carry no timing information: flagged, not trusted.
TEST(TimeAlignment, ConstantRateIsAWeakPeak) {
  const TimeAlignment a = align(simulate(30.0, 0.05, 0.0, 200.0, 20.0, "constant-rate"));
  EXPECT_TRUE(a.weak_peak);
  EXPECT_FALSE(a.warnings.empty());
}

// Streams that do not overlap: the whole span is searched, the whole seconds go to clock_offset_s.
TEST(TimeAlignment, ClockBaseShiftsAreWholeSecondsPlusTheFineOffset) {
  for (double clock : {1000.0, -37.0, 86400.0}) {
    const TimeAlignment a = align(simulate(30.0, 0.02, clock));
    SCOPED_TRACE("clock " + std::to_string(clock));
    EXPECT_EQ(a.clock_offset_s, clock);
    EXPECT_NEAR(a.time_offset_s, 0.02, kTolS);
    EXPECT_FALSE(a.weak_peak);
  }
}

// A 20-minute recording on a different clock base: the whole-span search (FFT over binned rates,
// O(n log n)) still finds the clock shift and the fine offset. Its speed is measured by the
// benchmarks, not asserted here (tests do not depend on timing).
TEST(TimeAlignment, WholeSpanSearchOnALongRecording) {
  const sim::SimDataset d = simulate(1200.0, -0.123, 5000.0);
  const TimeAlignment a = align(d);
  EXPECT_EQ(a.clock_offset_s, 5000.0);
  EXPECT_NEAR(a.time_offset_s, -0.123, kTolS);
}

TEST(TimeAlignment, UnrelatedStreamsOnDifferentClocksAreRejected) {
  const sim::SimDataset moving = simulate(30.0, 0.0, 1000.0);
  const sim::SimDataset still = simulate(30.0, 0.0, 0.0, 200.0, 20.0, "still");
  EXPECT_THROW(align_time(still.imu.samples, moving.trajectory.poses, {}), CalibrationError);
}

TEST(TimeAlignment, NoOverlapWithoutClockDetectionIsAnInputError) {
  TimeAlignmentOptions o;
  o.detect_clock_offset = false;
  EXPECT_THROW(align(simulate(30.0, 0.0, 1000.0), o), InputError);
}

// Stamps that overlap by 1 s of 15 and motion that matches at no shift (the IMU of another
// recording): the whole-overlap search finds no agreeing shift, so the thin overlap is an input
// error as before.
TEST(TimeAlignment, TooShortOverlapIsAnInputError) {
  const sim::SimDataset d = simulate(30.0, 0.0);
  sim::SimConfig other = sim::preset("full");
  other.duration_s = 30.0;
  other.seed = 7;
  other.motion.rotation_offset_rad = Eigen::Vector3d(-0.4, 0.3, 0.0);
  for (auto& t : other.motion.rotation_terms_rad) t.frequency_hz *= 1.37;
  const sim::SimDataset o = sim::simulate(other);
  const int64_t t0 = d.imu.samples.front().t_ns;
  const std::vector<ImuSample> imu = test::stamped_between(o.imu.samples, t0, -1.0, 15.0);
  const std::vector<StampedPose> poses = test::stamped_between(d.trajectory.poses, t0, 14.0, 1e9);
  EXPECT_THROW(align_time(imu, poses, {}), InputError);
  // Restricted to the stamps' own alignment, the thin overlap is refused before any search.
  TimeAlignmentOptions w;
  w.search_window_s = 1.0;
  EXPECT_THROW(align_time(imu, poses, w), InputError);
}

// Pose and IMU clocks seconds apart while their stamps still overlap (a phone's two sensor
// clocks), and the IMU covering only part of the camera's span: the whole-overlap search finds
// the shift with no option set; the whole seconds go to clock_offset_s. 1 ms: the bound,
// 5x the fine grid's error on this data.
TEST(TimeAlignment, ShiftsOfSecondsInsideTheOverlapNeedNoOption) {
  struct Case {
    double clock_s, fine_s, duration_s, imu_from_s, imu_to_s;
  };
  for (const Case& c :
       {Case{17.0, 0.012, 60.0, 20.0, 60.0}, Case{-42.0, -0.031, 100.0, 0.0, 80.0}, Case{3.0, 0.2, 40.0, 0.0, 40.0}}) {
    SCOPED_TRACE("clock " + std::to_string(c.clock_s));
    const sim::SimDataset d = simulate(c.duration_s, c.fine_s, c.clock_s);
    const TimeAlignment a =
        align_time(test::stamped_between(d.imu.samples, d.imu.samples.front().t_ns, c.imu_from_s, c.imu_to_s),
                   d.trajectory.poses, {});
    EXPECT_EQ(a.search, "whole_overlap");
    EXPECT_NEAR(a.clock_offset_s + a.time_offset_s, c.clock_s + c.fine_s, 1e-3);
    EXPECT_EQ(a.clock_offset_s, c.clock_s);
    EXPECT_FALSE(a.weak_peak);
    ASSERT_FALSE(a.candidates.empty());
    size_t chosen = 0;
    for (const auto& cand : a.candidates) chosen += cand.chosen ? 1 : 0;
    EXPECT_EQ(chosen, 1u);
  }
}

// The stamps already agree: the search is the earlier +-1 s one (no clock shift), same result.
TEST(TimeAlignment, StampsThatAgreeKeepTheLocalSearch) {
  const sim::SimDataset d = simulate(30.0, 0.3);
  const TimeAlignment whole = align(d);
  TimeAlignmentOptions o;
  o.search_window_s = 1.0;
  const TimeAlignment window = align(d, o);
  EXPECT_EQ(whole.clock_offset_s, 0.0);
  EXPECT_EQ(whole.time_offset_s, window.time_offset_s);
  EXPECT_EQ(whole.peak_correlation, window.peak_correlation);
  EXPECT_EQ(window.search, "window");
}

// A restricted window still finds its local peak, and says where the rotations agree instead.
TEST(TimeAlignment, RestrictedWindowNamesTheShiftThatFits) {
  const sim::SimDataset d = simulate(60.0, 0.0, 17.0);
  TimeAlignmentOptions o;
  o.search_window_s = 1.0;
  const TimeAlignment a = align(d, o);
  EXPECT_EQ(a.clock_offset_s, 0.0);
  bool named = false;
  for (const auto& w : a.warnings) named = named || w.find("agree best at t_imu = t_cam + 17") != std::string::npos;
  EXPECT_TRUE(named);
}

// The misfit: near 0 at the true shift (noise and the second-order vector-integral error), near 1
// at a wrong one; the 1/2 used to accept a whole-span shift lies between with a wide margin.
TEST(RotationMisfit, SmallAtTheTruthLargeElsewhere) {
  const sim::SimDataset d = simulate(60.0, 0.02);
  const GyroOrientation g = integrate_gyro_orientation(d.imu.samples);
  for (double window_s : {0.05, 0.4, 2.0}) {  // exact for any window: the orientation is integrated
    SCOPED_TRACE(window_s);
    EXPECT_LT(rotation_misfit(g, d.trajectory.poses, 0.02, window_s), 0.05);
    EXPECT_GT(rotation_misfit(g, d.trajectory.poses, 0.02 + 7.3, window_s), 0.5);
    EXPECT_GT(rotation_misfit(g, d.trajectory.poses, 0.02 - 3.1, window_s), 0.5);
  }
  EXPECT_TRUE(std::isnan(rotation_misfit(g, d.trajectory.poses, 1000.0, 0.05)));  // no window inside
  // The window grows until the camera noise is small against the rotation it measures.
  EXPECT_NEAR(misfit_window_s(d.trajectory.poses, 0.05, 1e-6), 0.05, 1e-12);
  EXPECT_GT(misfit_window_s(d.trajectory.poses, 0.05, 0.01), 0.05);
}

}  // namespace
}  // namespace camimu
