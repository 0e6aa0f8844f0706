// The one entry point: calibrate(config) -> CalibrationResult. Data flows one way:
// read -> validate -> align in time -> step 1 (preintegrate, init, solve) -> step 2 -> analyse.
// `camimu calibrate` and `camimu batch` both call only this (and write_results), so they agree.
#pragma once
#include "camimu/analysis/calibration_result.hpp"
#include "camimu/core/types.hpp"
#include "camimu/pipeline/config.hpp"

namespace camimu {

// Reads the files named in `config`, then calibrates.
CalibrationResult calibrate(const CalibrateConfig& config);

// Calibrates data already in memory (tests, simulation). `imu.path`/`trajectory.path` are used
// only for the input summary.
CalibrationResult calibrate_data(const ImuSeries& imu, const Trajectory& trajectory, const CalibrateConfig& config);

// The IMU's sha256 as calibration.yaml records it: of the file, or for a split IMU the sha256 of
// "<gyro file's sha256>\n<accel file's sha256>" (each stream's own is in inputs.imu.streams).
std::string imu_sha256(const CalibrateConfig& config);

// The inputs as the config names them: a text file, a split IMU (two files) or a recording's
// topic (io/topic_readers.hpp, when the format's topic is set).
ImuSeries read_imu_input(const CalibrateConfig& config);
Trajectory read_trajectory_input(const CalibrateConfig& config);
// The IMU file for messages and records: the path, or "<gyro path> + <accel path>".
std::string imu_path_label(const CalibrateConfig& config);

// True when the result must not be used (exit code 3 unless degenerate results are allowed).
bool untrustworthy(const CalibrationResult& r, const CalibrateConfig& config);

}  // namespace camimu
