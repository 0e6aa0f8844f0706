#include "camimu/calib/rotation_residual.hpp"

#include <Eigen/Geometry>

#include "camimu/imu/preintegration.hpp"
#include "camimu/lie/so3.hpp"

namespace camimu {

using Eigen::Matrix3d;
using Eigen::Vector3d;

namespace {
using Mat39 = Eigen::Matrix<double, 3, 9>;

// The residual (rotation_residual.hpp) with T_g free when `gyro_correction` is given and the
// interval carries intrinsics.
Vector3d residual_with(const RotationInterval& m, const Eigen::Quaterniond& q_imu_cam, const Vector3d& gyro_bias_radps,
                       double time_offset_s, double clock_drift_ppm, const Matrix3d* gyro_correction,
                       Matrix3d* d_e_d_phi, Matrix3d* d_e_d_bg, Vector3d* d_e_d_offset, Vector3d* d_e_d_drift,
                       Mat39* d_e_d_tg) {
  const Matrix3d R_imu_cam = q_imu_cam.normalized().toRotationMatrix();
  const Vector3d db = gyro_bias_radps - m.gyro_bias_lin_radps;
  const double d_offset = time_offset_s - m.time_offset_lin_s,
               d_drift = 1e-6 * (clock_drift_ppm - m.clock_drift_lin_ppm);
  const double delta_i = d_offset + d_drift * m.tau_i_s, delta_j = d_offset + d_drift * m.tau_j_s;
  const bool with_tg = gyro_correction && m.intrinsics;
  Vector3d dphi_bg = m.d_dR_d_bg * db;
  if (with_tg) {
    const Matrix3d dT = *gyro_correction - m.intrinsics->gyro_correction_lin;
    dphi_bg += m.intrinsics->d_dR_d_tg * Eigen::Map<const Eigen::Matrix<double, 9, 1>>(dT.data());
  }
  const Matrix3d A = m.dR * lie::exp(dphi_bg);
  const Matrix3d C = lie::exp(m.w_i_radps * delta_i) * m.R_cam_i_cam_j * lie::exp(-m.w_j_radps * delta_j);
  const Matrix3d M = R_imu_cam * C * R_imu_cam.transpose();
  const Vector3d e = lie::log(A.transpose() * M);
  if (d_e_d_phi || d_e_d_offset || d_e_d_drift) {
    const Matrix3d Jr_inv = lie::right_jacobian_inverse(e);
    if (d_e_d_phi) *d_e_d_phi = Jr_inv * R_imu_cam * (C.transpose() - Matrix3d::Identity());
    const Vector3d d_e_d_delta_i = Jr_inv * R_imu_cam * (C.transpose() * m.w_i_radps);
    const Vector3d d_e_d_delta_j = -Jr_inv * R_imu_cam * m.w_j_radps;
    if (d_e_d_offset) *d_e_d_offset = d_e_d_delta_i + d_e_d_delta_j;
    if (d_e_d_drift) *d_e_d_drift = 1e-6 * (m.tau_i_s * d_e_d_delta_i + m.tau_j_s * d_e_d_delta_j);
  }
  if (d_e_d_bg || d_e_d_tg) {
    const Matrix3d d_e_d_dphi = -lie::left_jacobian_inverse(e) * lie::right_jacobian(dphi_bg);
    if (d_e_d_bg) *d_e_d_bg = d_e_d_dphi * m.d_dR_d_bg;
    if (d_e_d_tg) {
      if (with_tg) *d_e_d_tg = d_e_d_dphi * m.intrinsics->d_dR_d_tg;
      else d_e_d_tg->setZero();
    }
  }
  return e;
}
}  // namespace

Vector3d rotation_residual(const RotationInterval& m, const Eigen::Quaterniond& q_imu_cam,
                           const Vector3d& gyro_bias_radps, double time_offset_s, double clock_drift_ppm,
                           Matrix3d* d_e_d_phi, Matrix3d* d_e_d_bg, Vector3d* d_e_d_offset, Vector3d* d_e_d_drift) {
  return residual_with(m, q_imu_cam, gyro_bias_radps, time_offset_s, clock_drift_ppm, nullptr, d_e_d_phi, d_e_d_bg,
                       d_e_d_offset, d_e_d_drift, nullptr);
}

Vector3d rotation_residual_tg(const RotationInterval& m, const Eigen::Quaterniond& q_imu_cam,
                              const Vector3d& gyro_bias_radps, double time_offset_s, double clock_drift_ppm,
                              const Matrix3d& gyro_correction) {
  return residual_with(m, q_imu_cam, gyro_bias_radps, time_offset_s, clock_drift_ppm, &gyro_correction, nullptr,
                       nullptr, nullptr, nullptr, nullptr);
}

RotationLinearisationTg linearise_rotation_tg(const RotationInterval& m, const Eigen::Quaterniond& q_imu_cam,
                                              const Vector3d& gyro_bias_radps, double time_offset_s,
                                              double clock_drift_ppm, const Matrix3d& gyro_correction) {
  Matrix3d d_e_d_phi, d_e_d_bg;
  Vector3d d_e_d_offset, d_e_d_drift;
  Mat39 d_e_d_tg;
  const Vector3d e = residual_with(m, q_imu_cam, gyro_bias_radps, time_offset_s, clock_drift_ppm, &gyro_correction,
                                   &d_e_d_phi, &d_e_d_bg, &d_e_d_offset, &d_e_d_drift, &d_e_d_tg);
  RotationLinearisationTg out;
  const Matrix3d& L = m.sqrt_information;
  out.residual = L * e;
  out.jacobian << L * d_e_d_phi, L * d_e_d_bg, L * d_e_d_offset, L * d_e_d_drift, L * d_e_d_tg;
  return out;
}

RotationLinearisation linearise_rotation(const RotationInterval& m, const Eigen::Quaterniond& q_imu_cam,
                                         const Vector3d& gyro_bias_radps, double time_offset_s,
                                         double clock_drift_ppm) {
  Matrix3d d_e_d_phi, d_e_d_bg;
  Vector3d d_e_d_offset, d_e_d_drift;
  const Vector3d e = rotation_residual(m, q_imu_cam, gyro_bias_radps, time_offset_s, clock_drift_ppm, &d_e_d_phi,
                                       &d_e_d_bg, &d_e_d_offset, &d_e_d_drift);
  RotationLinearisation out;
  out.residual = m.sqrt_information * e;
  out.jacobian << m.sqrt_information * d_e_d_phi, m.sqrt_information * d_e_d_bg, m.sqrt_information * d_e_d_offset,
      m.sqrt_information * d_e_d_drift;
  return out;
}

}  // namespace camimu
