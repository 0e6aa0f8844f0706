// Text of the result files: calibration.yaml (docs/design.md §3), camchain-imucam.yaml (Kalibr layout)
// and residuals.csv (one row per camera interval).
#pragma once
#include <Eigen/Core>
#include <string>

#include "camimu/analysis/calibration_result.hpp"
#include "camimu/report/document.hpp"

namespace camimu {

Eigen::Matrix4d T_imu_cam_matrix(const CalibrationResult& r);  // translation 0 when not estimated

// calibration.yaml's document, every key typed: written as calibration.yaml (below) and as
// calibration.json (exports.hpp), so both files give each value the same type.
doc::Node calibration_document(const CalibrationResult& r);
// Significant digits of the numbers in calibration.yaml, calibration.json and camchain-imucam.yaml.
inline constexpr int kCalibrationDigits = 12;
// For poses of a body or a marker (trajectory.frame; result_frame() not "cam"): "# " comment lines
// saying that the keys' "cam" names that frame (T_imu_cam is T_imu_body ...). Empty for a camera.
std::string frame_note(const CalibrationResult& r);

std::string calibration_yaml(const CalibrationResult& r);
std::string camchain_imucam_yaml(const CalibrationResult& r);
std::string residuals_csv(const CalibrationResult& r);

}  // namespace camimu
