// The clock drift (issue 28; docs/time_alignment.md, "Clocks that drift").
//
// Time model: t_imu = t_cam + clock_offset_s + time_offset_s + clock_drift_ppm 1e-6
// (t_cam - time_reference_s), time_reference_s the middle of the poses' overlap with the IMU (a
// camera stamp on the trajectory file's clock). The drift is a parameter of step 1 and of the
// joint step 2 (calib/rotation_residual.hpp). Modes: fixed holds it at 0; estimate estimates it;
// auto estimates it in step 1 and keeps it where it is determined (1-sigma at most 10
// resolutions, analysis/observability), significant (beyond 3 sigma) and matters (its shift at
// the span's ends exceeds the time offset's sigma); otherwise step 1's solution is taken with
// the drift held at 0 (calib/clock_drift_hold.hpp) and step 2 holds it.
// After step 1 the offset is also fitted over windows along the recording, for the report, for a
// step in the offset (a warning; under auto it holds the drift) and for the warning when a held
// drift shows in them; beside a joint step 2, which runs again when a step holds a kept drift.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "camimu/calib/step1.hpp"
#include "camimu/analysis/calibration_result.hpp"
#include "camimu/pipeline/config.hpp"

namespace camimu {

// The solver options for the drift: time_reference_ns (the middle of the overlap of `poses`, on
// the IMU's clock base, with the IMU at the coarse offset) and whether step 1 estimates it.
void set_clock_drift_options(const std::vector<ImuSample>& imu, const std::vector<StampedPose>& poses,
                             double coarse_offset_s, const CalibrateConfig& config, SolverOptions& options);

// After step 1 and fit_clock_drift: keeps the drift (true: step 2 estimates it too) or holds it at
// 0 in s1 (auto, header; also when the windows show a step); notes the decision in r.alignment.
bool decide_clock_drift(const CalibrateConfig& config, Step1Result& s1, CalibrationResult& r);

// Beside a joint step 2 the windows are fitted into a result of their own: the decision is taken
// before them (decide_clock_drift_before_windows), then completed by note_clock_drift_windows.

// What step 1 said of the drift, taken before a hold changes s1.
struct Step1Drift {
  double drift_ppm = 0, sigma_ppm = 0, offset_sigma_s = 0, effect_s = 0;
};
Step1Drift step1_drift(const Step1Result& s1);
bool decide_clock_drift_before_windows(const CalibrateConfig& config, const Step1Drift& d, Step1Result& s1,
                                       CalibrationResult& r);
// The windows' fields from `windows` (a result fit_clock_drift filled) into r, their warnings at
// r.warnings[warnings_at] (where fitting them first would have put them), and the decision's note
// as decide_clock_drift writes it; false when the windows hold a drift the decision before them
// kept (auto, a step in the offset): step 2 then runs again with s1's drift held
// (hold_clock_drift_at_zero).
bool note_clock_drift_windows(const CalibrateConfig& config, const Step1Drift& d, const CalibrationResult& windows,
                              size_t warnings_at, CalibrationResult& r);

// Fits the windows and the line at step 1's `state` on `poses` (on the IMU's clock base, shifted
// by r.clock_offset_s) about r.time_reference_s and fills r.alignment's windows and line fields;
// warns of a step, and under `fixed` of a drift the windows show beyond the offset's sigma.
void fit_clock_drift(const std::vector<ImuSample>& imu, const std::vector<StampedPose>& poses,
                     const IntervalSet& intervals, const Step1State& state, double offset_sigma_s,
                     const CalibrateConfig& config, CalibrationResult& r);

}  // namespace camimu
