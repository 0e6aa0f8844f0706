// report.html's header tables, plain HTML readable without JavaScript: result (T_imu_cam,
// quaternion, offsets, biases, gravity, scale), 1-sigma uncertainty, residual statistics, inputs
// (files, IMU streams, topics, effective options), solver, the checks behind the status, warnings.
#pragma once
#include <string>

#include "camimu/analysis/calibration_result.hpp"

namespace camimu::html {

std::string header_tables(const CalibrationResult& r);

}  // namespace camimu::html
