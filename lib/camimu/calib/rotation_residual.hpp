// Step-1 rotation residual for one camera interval i -> j (docs/math.md §1, exact Jacobians).
//
// The IMU window was preintegrated over [s_i + d0, s_j + d0] (camera stamps s, linearisation
// offset d0, t_imu = t_cam + time_offset_s). For an offset d = d0 + delta the camera pose that
// describes IMU instant s_k + d0 is the one stamped s_k - delta, R_c(s_k - delta) ~ R_ck Exp(-w_k delta);
// so the seed's t_d is -delta. With
//   A = dR Exp(J db),  db = b_g - b_lin,  J = d_dR_d_bg
//   C = Exp(w_i delta) R_cam_i_cam_j Exp(-w_j delta),  R_cam_i_cam_j = R_ci^T R_cj
//   M = R_imu_cam C R_imu_cam^T
// the residual is  e = Log(A^T M)  and, with right perturbations R_imu_cam <- R_imu_cam Exp(phi):
//   d_e_d_phi   =  J_r^-1(e) R_imu_cam (C^T - I)                      (a*)
//   d_e_d_bg    = -J_l^-1(e) J_r(J db) J                              (b*)
//   d_e_d_delta = -J_r^-1(e) R_imu_cam (w_j - C^T w_i)                (c*, with t_d = -delta)
// The cost returns r = L e with L^T L = Sigma_e^-1; ambient quaternion Jacobian via
// lift_quaternion_jacobian (pattern A).
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace camimu {

struct RotationInterval {
  Eigen::Matrix3d dR = Eigen::Matrix3d::Identity();  // IMU preintegrated rotation at b_lin
  Eigen::Matrix3d d_dR_d_bg = Eigen::Matrix3d::Zero();
  Eigen::Vector3d gyro_bias_lin_radps = Eigen::Vector3d::Zero();
  Eigen::Matrix3d R_cam_i_cam_j = Eigen::Matrix3d::Identity();  // R_ci^T R_cj
  Eigen::Vector3d w_i_radps = Eigen::Vector3d::Zero();  // camera-frame angular rate, from the gyro (set_gyro_rates)
  Eigen::Vector3d w_j_radps = Eigen::Vector3d::Zero();
  double time_offset_lin_s = 0.0;
  Eigen::Matrix3d sqrt_information = Eigen::Matrix3d::Identity();  // L
};

// Unweighted residual e and (optionally) its tangent Jacobians.
Eigen::Vector3d rotation_residual(const RotationInterval& m, const Eigen::Quaterniond& q_imu_cam,
                                  const Eigen::Vector3d& gyro_bias_radps, double time_offset_s,
                                  Eigen::Matrix3d* d_e_d_phi = nullptr, Eigen::Matrix3d* d_e_d_bg = nullptr,
                                  Eigen::Vector3d* d_e_d_offset = nullptr);

// Whitened residual r = L e and its tangent Jacobian d_r_d_x = L [d_e_d_phi d_e_d_bg d_e_d_offset]
// (columns: rotation 3, gyro bias 3, time offset 1), as RotationCost and the compressed sums use them.
struct RotationLinearisation {
  Eigen::Vector3d residual;
  Eigen::Matrix<double, 3, 7> jacobian;
};
RotationLinearisation linearise_rotation(const RotationInterval& m, const Eigen::Quaterniond& q_imu_cam,
                                         const Eigen::Vector3d& gyro_bias_radps, double time_offset_s);

}  // namespace camimu
