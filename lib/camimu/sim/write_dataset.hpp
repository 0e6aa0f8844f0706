// Writes a simulated dataset as files that `camimu calibrate --config DIR/calibrate.yaml` reads.
#pragma once
#include <string>

#include "camimu/sim/simulate.hpp"

namespace camimu::sim {

// Writes into out_dir (created if needed), each file atomically (name.tmp, then rename):
//   imu.csv         EuRoC IMU CSV, t[ns], gyro [rad/s], accel [m/s^2]
//   trajectory.tum  t[s] tx ty tz qx qy qz qw of T_traj_cam, trajectory units
//   truth.yaml      the truth, with calibration.yaml's keys
//   calibrate.yaml  a ready config for camimu calibrate (paths relative to out_dir)
// Throws camimu::InputError when out_dir cannot be written.
void write_dataset(const SimDataset& dataset, const SimConfig& config, const std::string& out_dir);

// The file names above, for callers that print or check them.
inline const char* kImuFile = "imu.csv";
inline const char* kTrajectoryFile = "trajectory.tum";
inline const char* kTruthFile = "truth.yaml";
inline const char* kCalibrateConfigFile = "calibrate.yaml";

}  // namespace camimu::sim
