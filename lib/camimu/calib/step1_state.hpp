// The step-1 parameters (calib/step1.hpp), as plain data for the layers that carry them.
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace camimu {

struct Step1State {
  Eigen::Quaterniond q_imu_cam = Eigen::Quaterniond::Identity();
  Eigen::Vector3d gyro_bias_radps = Eigen::Vector3d::Zero();
  double time_offset_s = 0.0;  // fine offset, on top of the clock shift already applied to poses
};

}  // namespace camimu
