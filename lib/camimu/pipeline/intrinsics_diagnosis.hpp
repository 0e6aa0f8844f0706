// A refusal the IMU's intrinsics explain: when the joint solve and the gyro-only rotation
// disagree (or step 2 misfits) under a model without the gyro matrix, the same data are solved
// once more with --imu-intrinsics scale-misalignment (only on a refusal, so a good run never
// pays for it). The intrinsics are named as the cause when that run is ok and its rotation rows
// fit better by more than twelve extra parameters explain: with RSS = rms^2 * count of the rotation
// residual norms (deg^2) of both runs over the same intervals and n = 3 count components,
//   F = ((RSS_0 - RSS_1) / 12) / (RSS_1 / (n - 12)) > 33.4 / 12,
// 33.4 being the chi^2 with 12 dof at the 3-sigma probability (the 0.99865 quantile; F(12, n) tends to
// chi^2_12 / 12 for the thousands of components of any recording). Empty when not the cause.
#pragma once
#include <string>

#include "camimu/analysis/calibration_result.hpp"
#include "camimu/core/types.hpp"
#include "camimu/pipeline/config.hpp"

namespace camimu {

constexpr double kIntrinsicsChi2_12 = 33.4;

// The F statistic above from the two runs' rotation residuals (0 when either has none).
double intrinsics_f_statistic(const ResidualSummary& without, const ResidualSummary& with);

// The sentence naming the intrinsics and the run that fits, or empty.
std::string intrinsics_cause(const ImuSeries& imu, const Trajectory& trajectory, const CalibrateConfig& config,
                             const CalibrationResult& refused);

}  // namespace camimu
