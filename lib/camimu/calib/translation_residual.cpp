#include "camimu/calib/translation_residual.hpp"

#include <cmath>

#include "camimu/imu/preintegration.hpp"
#include "camimu/lie/so3.hpp"

namespace camimu {

using Eigen::Matrix3d;
using Eigen::Vector3d;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat63 = Eigen::Matrix<double, 6, 3>;

namespace {
struct Terms {
  Matrix3d R_imu_cam, R_i, R_j;
  Vector3d y_v, y_p, g;
  double s;
  Vec6 r;
};

Terms evaluate_terms(const TranslationInterval& m, const Eigen::Quaterniond& q, const Vector3d& bg, const Vector3d& v_i,
                     const Vector3d& v_j, const Vector3d& u, double log_scale, const Vector3d& p_bc, const Vector3d& ba,
                     const Vector3d& ta, const Vector3d& ma, const Matrix3d& tg) {
  Terms t;
  t.R_imu_cam = q.normalized().toRotationMatrix();
  t.R_i = m.R_world_cam_i * t.R_imu_cam.transpose();
  t.R_j = m.R_world_cam_j * t.R_imu_cam.transpose();
  t.s = std::exp(log_scale);
  t.g = m.gravity_norm_mps2 * u;
  const double dt = m.dt_s;
  const Vector3d p_bi = t.s * m.p_world_cam_i - t.R_i * p_bc;
  const Vector3d p_bj = t.s * m.p_world_cam_j - t.R_j * p_bc;
  t.y_v = v_j - v_i - t.g * dt;
  t.y_p = p_bj - p_bi - v_i * dt - 0.5 * t.g * dt * dt;
  const Vector3d dbg = bg - m.gyro_bias_lin_radps, dba = ba - m.accel_bias_lin_mps2;
  const Vector3d dta = ta - Vector3d::Ones();
  t.r.head<3>() = t.R_i.transpose() * t.y_v - (m.dv + m.d_dv_d_bg * dbg + m.d_dv_d_ba * dba + m.d_dv_d_sa * dta);
  t.r.tail<3>() = t.R_i.transpose() * t.y_p - (m.dp + m.d_dp_d_bg * dbg + m.d_dp_d_ba * dba + m.d_dp_d_sa * dta);
  if (m.intrinsics) {
    const IntrinsicsJacobians& ij = *m.intrinsics;
    const Matrix3d dT = tg - ij.gyro_correction_lin;
    const Eigen::Map<const Eigen::Matrix<double, 9, 1>> dtg(dT.data());
    t.r.head<3>() -= ij.d_dv_d_ma * ma + ij.d_dv_d_tg * dtg;
    t.r.tail<3>() -= ij.d_dp_d_ma * ma + ij.d_dp_d_tg * dtg;
  }
  return t;
}
}  // namespace

Vec6 translation_residual(const TranslationInterval& m, const TranslationState& x) {
  return evaluate_terms(m, x.q_imu_cam, x.gyro_bias_radps, x.v_i, x.v_j, x.gravity_unit, x.log_scale, x.p_imu_cam_m,
                        x.accel_bias_mps2, x.accel_scale, x.accel_misalignment, x.gyro_correction)
      .r;
}

Vec6 translation_cost_residual(const TranslationInterval& m, const TranslationState& x) {
  Vec6 r = translation_residual(m, x);
  if (m.position_per_scale) r.tail<3>() /= std::exp(x.log_scale);
  return r;
}

TranslationLinearisation linearise_translation(const TranslationInterval& m_, const TranslationState& x,
                                               TranslationJacobians which) {
  const Terms t =
      evaluate_terms(m_, x.q_imu_cam, x.gyro_bias_radps, x.v_i, x.v_j, x.gravity_unit, x.log_scale, x.p_imu_cam_m,
                     x.accel_bias_mps2, x.accel_scale, x.accel_misalignment, x.gyro_correction);
  TranslationLinearisation out;
  // Row scaling for the free-scale form: position rows divided by s.
  const double inv_s = m_.position_per_scale ? 1.0 / t.s : 1.0;
  Vec6 rc = t.r;
  rc.tail<3>() *= inv_s;
  Eigen::Matrix<double, 6, 6> L = m_.sqrt_information;
  L.rightCols<3>() *= inv_s;  // L * diag(I, I/s): applies the row scaling to every Jacobian below
  out.residual = m_.sqrt_information * rc;
  if (which == TranslationJacobians::none) return out;
  const double dt = m_.dt_s;
  const Matrix3d RiT = t.R_i.transpose();
  // L [-RiT; -dt RiT] and L [RiT; 0], as 6x3 by 3x3 products (half the work of L times 6x3).
  out.d_r_d_vj = L.leftCols<3>() * RiT;
  out.d_r_d_vi = -(L.leftCols<3>() + dt * L.rightCols<3>()) * RiT;
  if (which == TranslationJacobians::velocities) return out;
  const Vector3d& p_bc = x.p_imu_cam_m;
  {
    Mat63 d;
    d.topRows<3>() = -lie::hat(RiT * t.y_v) * t.R_imu_cam;
    d.bottomRows<3>() = -lie::hat(RiT * t.y_p) * t.R_imu_cam - RiT * t.R_j * lie::hat(p_bc) * t.R_imu_cam +
                        lie::hat(p_bc) * t.R_imu_cam;
    out.d_r_d_phi = L * d;
  }
  {
    Mat63 d;
    d.topRows<3>() = -m_.d_dv_d_bg;
    d.bottomRows<3>() = -m_.d_dp_d_bg;
    out.d_r_d_bg = L * d;
  }
  {
    Mat63 d;
    d.topRows<3>() = -m_.gravity_norm_mps2 * RiT * dt;
    d.bottomRows<3>() = -0.5 * m_.gravity_norm_mps2 * RiT * dt * dt;
    out.d_r_d_u = L * d;
  }
  {
    Vec6 d;
    d.head<3>().setZero();
    d.tail<3>() = t.s * RiT * (m_.p_world_cam_j - m_.p_world_cam_i);
    out.d_r_d_sigma = L * d;
    // d(r_p / s)/d_sigma has the extra term -r_p / s.
    if (m_.position_per_scale) out.d_r_d_sigma -= m_.sqrt_information.rightCols<3>() * rc.tail<3>();
  }
  {
    Mat63 d;
    d.topRows<3>().setZero();
    d.bottomRows<3>() = Matrix3d::Identity() - RiT * t.R_j;
    out.d_r_d_p = L * d;
  }
  {
    Mat63 d;
    d.topRows<3>() = -m_.d_dv_d_ba;
    d.bottomRows<3>() = -m_.d_dp_d_ba;
    out.d_r_d_ba = L * d;
    d.topRows<3>() = -m_.d_dv_d_sa;
    d.bottomRows<3>() = -m_.d_dp_d_sa;
    out.d_r_d_ta = L * d;
  }
  if (m_.intrinsics) {
    const IntrinsicsJacobians& ij = *m_.intrinsics;
    Mat63 d;
    d.topRows<3>() = -ij.d_dv_d_ma;
    d.bottomRows<3>() = -ij.d_dp_d_ma;
    out.d_r_d_ma = L * d;
    Eigen::Matrix<double, 6, 9> dt9;
    dt9.topRows<3>() = -ij.d_dv_d_tg;
    dt9.bottomRows<3>() = -ij.d_dp_d_tg;
    out.d_r_d_tg = L * dt9;
  } else {
    out.d_r_d_ma.setZero();
    out.d_r_d_tg.setZero();
  }
  return out;
}

}  // namespace camimu
