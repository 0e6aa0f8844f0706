#include "camimu/calib/translation_cost.hpp"

#include <cmath>

#include "camimu/calib/right_quaternion_manifold.hpp"
#include "camimu/lie/so3.hpp"

namespace camimu {

using Eigen::Matrix3d;
using Eigen::Vector3d;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat63 = Eigen::Matrix<double, 6, 3>;

namespace {
struct Terms {
  Matrix3d R_cb, R_i, R_j;
  Vector3d y_v, y_p, g;
  double s;
  Vec6 r;
};

Terms evaluate_terms(const TranslationInterval& m, const Eigen::Quaterniond& q, const Vector3d& bg,
                     const Vector3d& v_i, const Vector3d& v_j, const Vector3d& u, double log_scale,
                     const Vector3d& p_bc, const Vector3d& ba) {
  Terms t;
  t.R_cb = q.normalized().toRotationMatrix();
  t.R_i = m.R_world_cam_i * t.R_cb.transpose();
  t.R_j = m.R_world_cam_j * t.R_cb.transpose();
  t.s = std::exp(log_scale);
  t.g = m.gravity_norm_mps2 * u;
  const double dt = m.dt_s;
  const Vector3d p_bi = t.s * m.P_i - t.R_i * p_bc;
  const Vector3d p_bj = t.s * m.P_j - t.R_j * p_bc;
  t.y_v = v_j - v_i - t.g * dt;
  t.y_p = p_bj - p_bi - v_i * dt - 0.5 * t.g * dt * dt;
  const Vector3d dbg = bg - m.gyro_bias_lin_radps, dba = ba - m.accel_bias_lin_mps2;
  t.r.head<3>() = t.R_i.transpose() * t.y_v - (m.dv + m.d_dv_d_bg * dbg + m.d_dv_d_ba * dba);
  t.r.tail<3>() = t.R_i.transpose() * t.y_p - (m.dp + m.d_dp_d_bg * dbg + m.d_dp_d_ba * dba);
  return t;
}
}  // namespace

Vec6 translation_residual(const TranslationInterval& m, const TranslationState& x) {
  return evaluate_terms(m, x.q_imu_cam, x.gyro_bias_radps, x.v_i, x.v_j, x.gravity_unit, x.log_scale,
                        x.p_imu_cam_m, x.accel_bias_mps2)
      .r;
}

Vec6 translation_cost_residual(const TranslationInterval& m, const TranslationState& x) {
  Vec6 r = translation_residual(m, x);
  if (m.position_per_scale) r.tail<3>() /= std::exp(x.log_scale);
  return r;
}

bool TranslationCost::Evaluate(double const* const* parameters, double* residuals, double** jacobians) const {
  const Eigen::Map<const Eigen::Quaterniond> q(parameters[0]);
  const Eigen::Map<const Vector3d> bg(parameters[1]), v_i(parameters[2]), v_j(parameters[3]), u(parameters[4]);
  const double log_scale = parameters[5][0];
  const Eigen::Map<const Vector3d> p_bc(parameters[6]), ba(parameters[7]);
  const Terms t = evaluate_terms(m_, q, bg, v_i, v_j, u, log_scale, p_bc, ba);
  // Row scaling for the free-scale form: position rows divided by s.
  const double inv_s = m_.position_per_scale ? 1.0 / t.s : 1.0;
  Vec6 rc = t.r;
  rc.tail<3>() *= inv_s;
  Eigen::Matrix<double, 6, 6> L = m_.sqrt_information;
  L.rightCols<3>() *= inv_s;  // L * diag(I, I/s): applies the row scaling to every Jacobian below
  Eigen::Map<Vec6> r(residuals);
  r = m_.sqrt_information * rc;
  if (!jacobians) return true;
  const double dt = m_.dt_s;
  const Matrix3d RiT = t.R_i.transpose();
  const Matrix3d I = Matrix3d::Identity();
  using RowMat63 = Eigen::Matrix<double, 6, 3, Eigen::RowMajor>;
  if (jacobians[0]) {
    Mat63 d_r_d_phi;
    d_r_d_phi.topRows<3>() = -lie::hat(RiT * t.y_v) * t.R_cb;
    d_r_d_phi.bottomRows<3>() = -lie::hat(RiT * t.y_p) * t.R_cb - RiT * t.R_j * lie::hat(p_bc) * t.R_cb +
                                lie::hat(p_bc) * t.R_cb;
    Eigen::Map<Eigen::Matrix<double, 6, 4, Eigen::RowMajor>> J(jacobians[0]);
    J = lift_quaternion_jacobian<6>(Mat63(L * d_r_d_phi), parameters[0]);
  }
  if (jacobians[1]) {
    Mat63 d;
    d.topRows<3>() = -m_.d_dv_d_bg;
    d.bottomRows<3>() = -m_.d_dp_d_bg;
    RowMat63::Map(jacobians[1]) = L * d;
  }
  if (jacobians[2]) {
    Mat63 d;
    d.topRows<3>() = -RiT;
    d.bottomRows<3>() = -RiT * dt;
    RowMat63::Map(jacobians[2]) = L * d;
  }
  if (jacobians[3]) {
    Mat63 d;
    d.topRows<3>() = RiT;
    d.bottomRows<3>().setZero();
    RowMat63::Map(jacobians[3]) = L * d;
  }
  if (jacobians[4]) {
    Mat63 d;
    d.topRows<3>() = -m_.gravity_norm_mps2 * RiT * dt;
    d.bottomRows<3>() = -0.5 * m_.gravity_norm_mps2 * RiT * dt * dt;
    RowMat63::Map(jacobians[4]) = L * d;
  }
  if (jacobians[5]) {
    Vec6 d;
    d.head<3>().setZero();
    d.tail<3>() = t.s * RiT * (m_.P_j - m_.P_i);
    Vec6 dd = L * d;
    // d(r_p / s)/d_sigma has the extra term -r_p / s.
    if (m_.position_per_scale) dd -= m_.sqrt_information.rightCols<3>() * rc.tail<3>();
    Vec6::Map(jacobians[5]) = dd;
  }
  if (jacobians[6]) {
    Mat63 d;
    d.topRows<3>().setZero();
    d.bottomRows<3>() = I - RiT * t.R_j;
    RowMat63::Map(jacobians[6]) = L * d;
  }
  if (jacobians[7]) {
    Mat63 d;
    d.topRows<3>() = -m_.d_dv_d_ba;
    d.bottomRows<3>() = -m_.d_dp_d_ba;
    RowMat63::Map(jacobians[7]) = L * d;
  }
  return true;
}

}  // namespace camimu
