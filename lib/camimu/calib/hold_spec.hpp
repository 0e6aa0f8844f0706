// What a hold holds (calib/hold_prior.hpp adds it to a problem): plain data, no Ceres, so that the
// options and the analysis can carry it.
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace camimu {

// Directions over tangent-dimension names (as in Information::names), in resolution-scaled
// units (see analysis/observability.cpp), and the values to hold.
struct HoldSpec {
  std::vector<std::string> names;
  Eigen::MatrixXd directions;  // k x names.size()
  Eigen::VectorXd resolution;  // names.size()
  Eigen::Quaterniond q_imu_cam = Eigen::Quaterniond::Identity();
  Eigen::Vector3d gyro_bias_radps = Eigen::Vector3d::Zero();
  double time_offset_s = 0;
  Eigen::Vector3d p_imu_cam_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_bias_mps2 = Eigen::Vector3d::Zero();
  bool empty() const { return directions.rows() == 0; }
};

// Parameter blocks the hold may act on; null pointers are skipped (block absent or fixed).
struct HoldBlocks {
  double* q_imu_cam = nullptr;  // [x, y, z, w], RightQuaternionManifold
  double* gyro_bias = nullptr;
  double* time_offset = nullptr;
  double* p_imu_cam = nullptr;
  double* accel_bias = nullptr;
};

}  // namespace camimu
