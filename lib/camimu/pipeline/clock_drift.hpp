// The clock drift stage (issue 28): the offset over windows along the recording at the solution,
// the line through them, and whether to apply that drift by re-stamping the poses and calibrating
// again (docs/time_alignment.md, "Clocks that drift").
//
// Time model: t_imu = t_cam + clock_offset_s + time_offset_s + clock_drift_ppm 1e-6
// (t_cam - time_reference_s), time_reference_s the middle of the calibrated span (a camera stamp
// on the trajectory file's clock). A drift is applied as re-stamped poses
//   t_cam' = t_cam + drift (t_cam - time_reference_s),
// on which the usual constant-offset calibration then estimates time_offset_s at the reference.
// Modes: fixed holds it at 0 (windows still reported); estimate applies the line's drift; auto
// applies it when the windows determine it (|drift| > 3 sigma) and it matters (its shift at the
// span's ends exceeds the time offset's sigma), and no step breaks the line.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "camimu/calib/step1.hpp"
#include "camimu/core/result.hpp"
#include "camimu/pipeline/config.hpp"

namespace camimu {

// Fits the windows and the line at `state` on `poses` (on the IMU's clock base, shifted by
// r.clock_offset_s) and fills r.alignment's windows and drift fields, r.time_reference_s and, for
// a step, a warning. Returns the drift (dimensionless) to apply, or nullopt.
std::optional<double> fit_clock_drift(const std::vector<ImuSample>& imu, const std::vector<StampedPose>& poses,
                                      const IntervalSet& intervals, const Step1State& state,
                                      const CalibrateConfig& config, CalibrationResult& r);

// The trajectory re-stamped by a drift about the reference stamp (the file's clock).
Trajectory restamp_for_drift(const Trajectory& trajectory, double drift, double time_reference_s);

}  // namespace camimu
