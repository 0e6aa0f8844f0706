#include "camimu/calib/rotation_cost.hpp"

#include <Eigen/Geometry>

#include "camimu/calib/right_quaternion_manifold.hpp"
#include "camimu/lie/so3.hpp"

namespace camimu {

using Eigen::Matrix3d;
using Eigen::Vector3d;

Vector3d rotation_residual(const RotationInterval& m, const Eigen::Quaterniond& q_imu_cam,
                           const Vector3d& gyro_bias_radps, double time_offset_s, double clock_drift_ppm,
                           Matrix3d* d_e_d_phi, Matrix3d* d_e_d_bg, Vector3d* d_e_d_offset, Vector3d* d_e_d_drift) {
  const Matrix3d R_imu_cam = q_imu_cam.normalized().toRotationMatrix();
  const Vector3d db = gyro_bias_radps - m.gyro_bias_lin_radps;
  const double d_offset = time_offset_s - m.time_offset_lin_s,
               d_drift = 1e-6 * (clock_drift_ppm - m.clock_drift_lin_ppm);
  const double delta_i = d_offset + d_drift * m.tau_i_s, delta_j = d_offset + d_drift * m.tau_j_s;
  const Vector3d dphi_bg = m.d_dR_d_bg * db;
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
  if (d_e_d_bg) *d_e_d_bg = -lie::left_jacobian_inverse(e) * lie::right_jacobian(dphi_bg) * m.d_dR_d_bg;
  return e;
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

bool RotationCost::Evaluate(double const* const* parameters, double* residuals, double** jacobians) const {
  const Eigen::Map<const Eigen::Quaterniond> q(parameters[0]);
  const Eigen::Map<const Vector3d> bg(parameters[1]);
  const double offset = parameters[2][0], drift = parameters[3][0];
  Eigen::Map<Vector3d> r(residuals);
  if (!jacobians) {
    r = m_.sqrt_information * rotation_residual(m_, q, bg, offset, drift);
    return true;
  }
  const RotationLinearisation t = linearise_rotation(m_, q, bg, offset, drift);
  r = t.residual;
  if (jacobians[0])
    Eigen::Matrix<double, 3, 4, Eigen::RowMajor>::Map(jacobians[0]) =
        lift_quaternion_jacobian<3>(Matrix3d(t.jacobian.leftCols<3>()), parameters[0]);
  if (jacobians[1]) Eigen::Matrix<double, 3, 3, Eigen::RowMajor>::Map(jacobians[1]) = t.jacobian.middleCols<3>(3);
  if (jacobians[2]) Vector3d::Map(jacobians[2]) = t.jacobian.col(6);
  if (jacobians[3]) Vector3d::Map(jacobians[3]) = t.jacobian.col(7);
  return true;
}

}  // namespace camimu
