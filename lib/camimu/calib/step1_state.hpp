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
  // The gyro correction T_g the rates are multiplied by (true = T_g (w - b_g)): identity unless step 2
  // estimates the IMU intrinsics (solver_options.hpp), whose linearisation point it then is.
  Eigen::Matrix3d gyro_correction = Eigen::Matrix3d::Identity();
};

}  // namespace camimu
