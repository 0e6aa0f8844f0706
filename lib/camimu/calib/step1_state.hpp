// The step-1 parameters (calib/step1.hpp), as plain data for the layers that carry them.
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace camimu {

struct Step1State {
  Eigen::Quaterniond q_imu_cam = Eigen::Quaterniond::Identity();
  Eigen::Vector3d gyro_bias_radps = Eigen::Vector3d::Zero();
  double time_offset_s = 0.0;  // fine offset, on top of the clock shift already applied to poses
  // The offset at camera stamp s is time_offset_s + 1e-6 clock_drift_ppm (s - t_ref), t_ref =
  // SolverOptions::time_reference_ns (calib/rotation_residual.hpp).
  double clock_drift_ppm = 0.0;
};

}  // namespace camimu
