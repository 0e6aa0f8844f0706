// Step-1 rotation residual for one camera interval i -> j (docs/math.md §1, §3b; exact Jacobians).
// What the solve runs (rotation_residual.cpp): rotation_normal_equations.cpp sums
// linearise_rotation(_tg) over the intervals; RotationCost (rotation_cost.hpp) is the tests' form.
//
// Time model: the camera pose stamped s describes IMU instant s + d(s) with
//   d(s) = time_offset_s + kappa (s - t_ref),  kappa = 1e-6 clock_drift_ppm,  t_ref a camera stamp
// The IMU window was preintegrated over [s_i + d0_i, s_j + d0_j] at the linearisation point
// d0_k = d0 + kappa0 tau_k, tau_k = s_k - t_ref. For an offset d_k = d0_k + delta_k at end k the camera
// pose that describes IMU instant s_k + d0_k is the one stamped s_k - delta_k,
// R_c(s_k - delta_k) ~ R_ck Exp(-w_k delta_k); so the seed's t_d is -delta. With
//   delta_k = (time_offset_s - d0) + (kappa - kappa0) tau_k
//   A = dR Exp(J db),  db = b_g - b_lin,  J = d_dR_d_bg
//   C = Exp(w_i delta_i) R_cam_i_cam_j Exp(-w_j delta_j),  R_cam_i_cam_j = R_ci^T R_cj
//   M = R_imu_cam C R_imu_cam^T
// the residual is  e = Log(A^T M)  and, with right perturbations R_imu_cam <- R_imu_cam Exp(phi):
//   d_e_d_phi     =  J_r^-1(e) R_imu_cam (C^T - I)                    (a*)
//   d_e_d_bg      = -J_l^-1(e) J_r(J db) J                            (b*)
//   d_e_d_delta_i =  J_r^-1(e) R_imu_cam C^T w_i   (Exp(w_i (delta_i + h)) C' = C Exp(C^T w_i h))
//   d_e_d_delta_j = -J_r^-1(e) R_imu_cam w_j       (C' Exp(-w_j (delta_j + h)) = C Exp(-w_j h))
//   d_e_d_offset  = d_e_d_delta_i + d_e_d_delta_j = -J_r^-1(e) R_imu_cam (w_j - C^T w_i)   (c*)
//   d_e_d_drift   = 1e-6 (tau_i d_e_d_delta_i + tau_j d_e_d_delta_j)   (per ppm: the parameter is in ppm,
//                   so numeric differentiation steps, e.g. Ridders' 1e-2, stay inside the linear range)
// IMU intrinsics (when the interval carries them, imu/preintegration.hpp): the gyro correction T_g
// free too, A = dR Exp(J db + J_T vec(T_g - T_g,lin)), J_T = d_dR_d_tg, and like (b*)
//   d_e_d_tg      = -J_l^-1(e) J_r(J db + J_T vec(T_g - T_g,lin)) J_T
// The cost returns r = L e with L^T L = Sigma_e^-1; ambient quaternion Jacobian via
// lift_quaternion_jacobian (pattern A).
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <memory>

namespace camimu {

struct IntrinsicsJacobians;  // imu/preintegration.hpp

struct RotationInterval {
  Eigen::Matrix3d dR = Eigen::Matrix3d::Identity();  // IMU preintegrated rotation at b_lin
  Eigen::Matrix3d d_dR_d_bg = Eigen::Matrix3d::Zero();
  Eigen::Vector3d gyro_bias_lin_radps = Eigen::Vector3d::Zero();
  Eigen::Matrix3d R_cam_i_cam_j = Eigen::Matrix3d::Identity();  // R_ci^T R_cj
  Eigen::Vector3d w_i_radps = Eigen::Vector3d::Zero();  // camera-frame angular rate, from the gyro (set_gyro_rates)
  Eigen::Vector3d w_j_radps = Eigen::Vector3d::Zero();
  double time_offset_lin_s = 0.0;                                  // d0
  double clock_drift_lin_ppm = 0.0;                                // 1e6 kappa0
  double tau_i_s = 0.0, tau_j_s = 0.0;                             // s_i - t_ref, s_j - t_ref (camera stamps)
  Eigen::Matrix3d sqrt_information = Eigen::Matrix3d::Identity();  // L
  std::shared_ptr<const IntrinsicsJacobians> intrinsics;           // null: T_g held at T_g,lin
  // The IMU window as preintegrated (imu/preintegration.hpp): its ends on the IMU clock, its
  // length, and the bias-corrected IMU-frame rate at its ends (w_i, w_j come from these).
  int64_t t_i_ns = 0, t_j_ns = 0;
  double dt_s = 0.0;
  Eigen::Vector3d omega_i_radps = Eigen::Vector3d::Zero(), omega_j_radps = Eigen::Vector3d::Zero();
};

// Unweighted residual e and (optionally) its tangent Jacobians.
Eigen::Vector3d rotation_residual(const RotationInterval& m, const Eigen::Quaterniond& q_imu_cam,
                                  const Eigen::Vector3d& gyro_bias_radps, double time_offset_s, double clock_drift_ppm,
                                  Eigen::Matrix3d* d_e_d_phi = nullptr, Eigen::Matrix3d* d_e_d_bg = nullptr,
                                  Eigen::Vector3d* d_e_d_offset = nullptr, Eigen::Vector3d* d_e_d_drift = nullptr);

// Whitened residual r = L e and its tangent Jacobian d_r_d_x = L [d_e_d_phi d_e_d_bg d_e_d_offset
// d_e_d_drift] (columns: rotation 3, gyro bias 3, time offset 1, clock drift 1), as RotationCost and
// the compressed sums use them.
struct RotationLinearisation {
  Eigen::Vector3d residual;
  Eigen::Matrix<double, 3, 8> jacobian;
};
RotationLinearisation linearise_rotation(const RotationInterval& m, const Eigen::Quaterniond& q_imu_cam,
                                         const Eigen::Vector3d& gyro_bias_radps, double time_offset_s,
                                         double clock_drift_ppm);

// With the gyro correction T_g (column-major 3 x 3) as well: the 8 columns above, then T_g's 9.
// Without intrinsics on the interval its columns are zero and T_g is not read.
constexpr int kRotationDimGyroMatrix = 17;
struct RotationLinearisationTg {
  Eigen::Vector3d residual;
  Eigen::Matrix<double, 3, kRotationDimGyroMatrix> jacobian;
};
Eigen::Vector3d rotation_residual_tg(const RotationInterval& m, const Eigen::Quaterniond& q_imu_cam,
                                     const Eigen::Vector3d& gyro_bias_radps, double time_offset_s,
                                     double clock_drift_ppm, const Eigen::Matrix3d& gyro_correction);
RotationLinearisationTg linearise_rotation_tg(const RotationInterval& m, const Eigen::Quaterniond& q_imu_cam,
                                              const Eigen::Vector3d& gyro_bias_radps, double time_offset_s,
                                              double clock_drift_ppm, const Eigen::Matrix3d& gyro_correction);

}  // namespace camimu
