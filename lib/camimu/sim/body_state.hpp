// Analytic body (IMU) state of the simulated motion at one instant.
#pragma once
#include <Eigen/Core>

#include "camimu/sim/sim_config.hpp"

namespace camimu::sim {

struct BodyState {
  Eigen::Matrix3d R_world_imu = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p_world_imu_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_world_mps = Eigen::Vector3d::Zero();
  Eigen::Vector3d a_world_mps2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d omega_imu_radps = Eigen::Vector3d::Zero();          // angular velocity, body frame
  Eigen::Vector3d specific_force_imu_mps2 = Eigen::Vector3d::Zero();  // what an ideal accel reads
};

// Gravity in the gravity-aligned simulation world: [0, 0, -gravity_mps2].
Eigen::Vector3d gravity_world_mps2(const SimConfig& config);

// State at t_s seconds after the first IMU sample; no finite differences anywhere.
BodyState body_state(const SimConfig& config, double t_s);

}  // namespace camimu::sim
