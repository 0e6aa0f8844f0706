// camimu::sim::simulate: an in-memory synthetic dataset with its known truth.
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <vector>

#include "camimu/core/types.hpp"
#include "camimu/sim/sim_config.hpp"

namespace camimu::sim {

// The values a calibration should recover (same meaning as calibration.yaml's keys).
struct Truth {
  Eigen::Quaterniond q_imu_cam = Eigen::Quaterniond::Identity();
  Eigen::Vector3d p_imu_cam_m = Eigen::Vector3d::Zero();
  double time_offset_s = 0.0;                                 // t_imu = t_cam + clock_offset_s + time_offset_s
  double clock_offset_s = 0.0;                                // the whole-ns clock-base shift actually used
  double clock_drift_ppm = 0.0;                               // + drift 1e-6 (t_cam - time_reference) (+ steps)
  int64_t time_reference_ns = 0;                              // camera stamp at which time_offset_s holds
  Eigen::Vector3d gyro_bias_radps = Eigen::Vector3d::Zero();  // constant part; mean over the run with random walk
  Eigen::Vector3d accel_bias_mps2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d gravity_world_mps2 = Eigen::Vector3d::Zero();  // in the trajectory world frame
  double scale = 1.0;                                            // metric = scale * trajectory units
  // Frames behind the above, for tests and reports.
  Eigen::Quaterniond q_traj_world = Eigen::Quaterniond::Identity();
  Eigen::Vector3d p_traj_world_m = Eigen::Vector3d::Zero();
  std::vector<size_t> outlier_indices;  // indices into trajectory.poses
  size_t dropped_frames = 0;
  size_t dropped_imu_samples = 0;
};

struct SimDataset {
  ImuSeries imu;
  Trajectory trajectory;  // T_traj_cam, positions in trajectory units
  Truth truth;
};

// Deterministic for a given config (including config.seed). Validates the config first
// (camimu::InputError on bad values).
SimDataset simulate(const SimConfig& config);

// Stamp conversions used by simulate (exposed for tests):
//   the IMU instant a camera stamp describes, in seconds after the first IMU sample:
//   t_rel_s = (t_cam_ns + clock_offset_ns - imu.start_ns) * 1e-9 + time_offset_s
//             + clock_drift_ppm 1e-6 (t_cam_ns - t_ref_ns) 1e-9 + (the steps at or before it),
// t_ref_ns the stamp of the middle camera frame (camera_reference_stamp_ns).
int64_t clock_offset_ns(const SimConfig& config);
int64_t camera_reference_stamp_ns(const SimConfig& config);
double imu_time_of_camera_stamp_s(const SimConfig& config, int64_t t_cam_ns);

}  // namespace camimu::sim
