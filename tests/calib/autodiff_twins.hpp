// AutoDiff twins of the analytic step-1/step-2 residuals: the same residuals written once more
// from their math, templated on the scalar, for ceres::AutoDiffCostFunction to differentiate.
// They are the oracles of the analytic Jacobians (tests/calib/autodiff_twins_test.cpp) and what
// the optional bench times them against (bench/cost_bench.cpp). SO(3) through lib/camimu/lie/so3.hpp
// (templated: the library's own Exp, Log and series branches run on Jets) and Eigen's quaternion.
//
// Rotation (calib/rotation_residual.hpp), q = [x, y, z, w] normalised inside, R_imu_cam = R(q):
//   delta_k = (offset - d0) + 1e-6 (drift_ppm - kappa0_ppm) tau_k,   k = i, j
//   A = dR Exp(J db + J_T vec(T_g - T_g,lin)),  db = b_g - b_lin   (the T_g term only with tg and intrinsics)
//   C = Exp(w_i delta_i) R_cam_i_cam_j Exp(-w_j delta_j),  M = R_imu_cam C R_imu_cam^T
//   r = L Log(A^T M)
// Translation (calib/translation_residual.hpp), R_k = R_ck R_imu_cam^T, s = exp(sigma), g = G u,
// p_bk = s P_k - R_k p_imu_cam:
//   y_v = v_j - v_i - g dt,  y_p = p_bj - p_bi - v_i dt - g dt^2/2
//   r_v = R_i^T y_v - (dv + J^g_v dbg + J^a_v dba + J^s_v (t_a - 1) + J^m_v m + J^T_v vec(T_g - T_g,lin))
//   r_p likewise with the dp rows; the m and T_g terms only with intrinsics on the interval
//   (m = 0, T_g = I when their blocks are not given, as TranslationCost holds them);
//   r = L [r_v; r_p], or L [r_v; r_p / s] with position_per_scale.
#pragma once
#include <ceres/autodiff_cost_function.h>
#include <ceres/dynamic_autodiff_cost_function.h>

#include <memory>
#include <utility>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "camimu/calib/rotation_residual.hpp"
#include "camimu/calib/translation_residual.hpp"
#include "camimu/imu/preintegration.hpp"
#include "camimu/lie/so3.hpp"

namespace camimu::test {

template <typename T>
using M3 = Eigen::Matrix<T, 3, 3>;
template <typename T>
using V3 = Eigen::Matrix<T, 3, 1>;
template <typename T>
using V6 = Eigen::Matrix<T, 6, 1>;

// R(q / |q|) of a quaternion block [x, y, z, w], as the analytic costs form it.
template <typename T>
M3<T> rotation_of(const T* q_xyzw) {
  return Eigen::Quaternion<T>(q_xyzw[3], q_xyzw[0], q_xyzw[1], q_xyzw[2]).normalized().toRotationMatrix();
}

// Whitened rotation residual; tg (9, column-major) may be null: T_g held at T_g,lin.
template <typename T>
V3<T> rotation_twin_residual(const RotationInterval& m, const T* q, const T* bg, const T* offset, const T* drift,
                             const T* tg) {
  const M3<T> R_imu_cam = rotation_of(q);
  const V3<T> db = Eigen::Map<const V3<T>>(bg) - m.gyro_bias_lin_radps.cast<T>();
  const T d_offset = offset[0] - m.time_offset_lin_s;
  const T d_drift = 1e-6 * (drift[0] - m.clock_drift_lin_ppm);
  const T delta_i = d_offset + d_drift * m.tau_i_s, delta_j = d_offset + d_drift * m.tau_j_s;
  V3<T> dphi = m.d_dR_d_bg.cast<T>() * db;
  if (tg && m.intrinsics) {
    const M3<T> dT = Eigen::Map<const M3<T>>(tg) - m.intrinsics->gyro_correction_lin.cast<T>();
    dphi += m.intrinsics->d_dR_d_tg.cast<T>() * Eigen::Map<const Eigen::Matrix<T, 9, 1>>(dT.data());
  }
  const M3<T> A = m.dR.cast<T>() * lie::exp<T>(dphi);
  const V3<T> phi_i = m.w_i_radps.cast<T>() * delta_i, phi_j = -(m.w_j_radps.cast<T>() * delta_j);
  const M3<T> C = lie::exp<T>(phi_i) * m.R_cam_i_cam_j.cast<T>() * lie::exp<T>(phi_j);
  const M3<T> M = R_imu_cam * C * R_imu_cam.transpose();
  return m.sqrt_information.cast<T>() * lie::log<T>(M3<T>(A.transpose() * M));
}

// RotationCost's blocks: q[4], gyro_bias[3], time_offset[1], clock_drift_ppm[1].
struct RotationTwin {
  RotationInterval m;
  template <typename T>
  bool operator()(const T* q, const T* bg, const T* offset, const T* drift, T* residual) const {
    V3<T>::Map(residual) = rotation_twin_residual<T>(m, q, bg, offset, drift, nullptr);
    return true;
  }
};
using RotationTwinCost = ceres::AutoDiffCostFunction<RotationTwin, 3, 4, 3, 1, 1>;

// linearise_rotation_tg's columns: the blocks above and T_g[9] (column-major).
struct RotationTwinTg {
  RotationInterval m;
  template <typename T>
  bool operator()(const T* q, const T* bg, const T* offset, const T* drift, const T* tg, T* residual) const {
    V3<T>::Map(residual) = rotation_twin_residual<T>(m, q, bg, offset, drift, tg);
    return true;
  }
};
using RotationTwinTgCost = ceres::AutoDiffCostFunction<RotationTwinTg, 3, 4, 3, 1, 1, 9>;

// Whitened translation residual; ma (3) and tg (9, column-major) may be null (header comment).
template <typename T>
V6<T> translation_twin_residual(const TranslationInterval& m, const T* q, const T* bg_p, const T* vi_p,
                                const T* vj_p, const T* u_p, const T* log_scale, const T* pbc_p, const T* ba_p,
                                const T* ta_p, const T* ma_p, const T* tg_p) {
  using std::exp;
  const Eigen::Map<const V3<T>> bg(bg_p), v_i(vi_p), v_j(vj_p), u(u_p), p_bc(pbc_p), ba(ba_p), ta(ta_p);
  const M3<T> R_imu_cam = rotation_of(q);
  const M3<T> R_i = m.R_world_cam_i.cast<T>() * R_imu_cam.transpose();
  const M3<T> R_j = m.R_world_cam_j.cast<T>() * R_imu_cam.transpose();
  const T s = exp(log_scale[0]);
  const V3<T> g = m.gravity_norm_mps2 * u;
  const double dt = m.dt_s;
  const V3<T> p_bi = s * m.p_world_cam_i.cast<T>() - R_i * p_bc;
  const V3<T> p_bj = s * m.p_world_cam_j.cast<T>() - R_j * p_bc;
  const V3<T> y_v = v_j - v_i - g * dt;
  const V3<T> y_p = p_bj - p_bi - v_i * dt - 0.5 * dt * dt * g;
  const V3<T> dbg = bg - m.gyro_bias_lin_radps.cast<T>();
  const V3<T> dba = ba - m.accel_bias_lin_mps2.cast<T>();
  const V3<T> dta = ta - V3<T>::Ones();
  V3<T> pred_v = m.dv.cast<T>() + m.d_dv_d_bg.cast<T>() * dbg + m.d_dv_d_ba.cast<T>() * dba +
                 m.d_dv_d_sa.cast<T>() * dta;
  V3<T> pred_p = m.dp.cast<T>() + m.d_dp_d_bg.cast<T>() * dbg + m.d_dp_d_ba.cast<T>() * dba +
                 m.d_dp_d_sa.cast<T>() * dta;
  if (m.intrinsics) {
    const IntrinsicsJacobians& ij = *m.intrinsics;
    const V3<T> ma = ma_p ? V3<T>(Eigen::Map<const V3<T>>(ma_p)) : V3<T>::Zero();
    const M3<T> T_g = tg_p ? M3<T>(Eigen::Map<const M3<T>>(tg_p)) : M3<T>::Identity();
    const M3<T> dT = T_g - ij.gyro_correction_lin.cast<T>();
    const Eigen::Map<const Eigen::Matrix<T, 9, 1>> dtg(dT.data());
    pred_v += ij.d_dv_d_ma.cast<T>() * ma + ij.d_dv_d_tg.cast<T>() * dtg;
    pred_p += ij.d_dp_d_ma.cast<T>() * ma + ij.d_dp_d_tg.cast<T>() * dtg;
  }
  V6<T> r;
  r.template head<3>() = R_i.transpose() * y_v - pred_v;
  r.template tail<3>() = R_i.transpose() * y_p - pred_p;
  if (m.position_per_scale) r.template tail<3>() /= s;
  return m.sqrt_information.cast<T>() * r;
}

// TranslationCost's blocks: q[4], gyro_bias[3], v_i[3], v_j[3], gravity_unit[3], log_scale[1],
// p_imu_cam[3], accel_bias[3], accel_scale[3].
struct TranslationTwin {
  TranslationInterval m;
  template <typename T>
  bool operator()(const T* q, const T* bg, const T* vi, const T* vj, const T* u, const T* log_scale, const T* pbc,
                  const T* ba, const T* ta, T* residual) const {
    V6<T>::Map(residual) =
        translation_twin_residual<T>(m, q, bg, vi, vj, u, log_scale, pbc, ba, ta, nullptr, nullptr);
    return true;
  }
};
using TranslationTwinCost = ceres::AutoDiffCostFunction<TranslationTwin, 6, 4, 3, 3, 3, 3, 1, 3, 3, 3>;

// linearise_translation's columns: the blocks above, then m[3] and T_g[9] (column-major).
struct TranslationTwinIntrinsics {
  TranslationInterval m;
  template <typename T>
  bool operator()(const T* q, const T* bg, const T* vi, const T* vj, const T* u, const T* log_scale, const T* pbc,
                  const T* ba, const T* ta, const T* ma, const T* tg, T* residual) const {
    V6<T>::Map(residual) = translation_twin_residual<T>(m, q, bg, vi, vj, u, log_scale, pbc, ba, ta, ma, tg);
    return true;
  }
};
using TranslationTwinIntrinsicsCost =
    ceres::AutoDiffCostFunction<TranslationTwinIntrinsics, 6, 4, 3, 3, 3, 3, 1, 3, 3, 3, 3, 9>;

// A twin under ceres::DynamicAutoDiffCostFunction, blocks of the given sizes: what the tests
// differentiate. Every twin then runs on one Jet size (kTwinStride); one fixed-size Jet per block
// layout (9, 18, 26 and 38 derivatives) took autodiff_twins_test.cpp 50 s to compile, alone.
// The fixed-size aliases above are the bench's (it times them).
constexpr int kTwinStride = 8;
template <typename Twin, int... Sizes>
struct DynamicTwin {
  Twin twin;
  template <typename T>
  bool operator()(T const* const* blocks, T* residual) const {
    return call(blocks, residual, std::make_index_sequence<sizeof...(Sizes)>());
  }
  template <typename T, size_t... I>
  bool call(T const* const* blocks, T* residual, std::index_sequence<I...>) const {
    return twin(blocks[I]..., residual);
  }
};
template <int kResiduals, int... Sizes, typename Twin>
std::unique_ptr<ceres::CostFunction> dynamic_twin(Twin twin) {
  using Functor = DynamicTwin<Twin, Sizes...>;
  auto f = std::make_unique<ceres::DynamicAutoDiffCostFunction<Functor, kTwinStride>>(new Functor{std::move(twin)});
  (f->AddParameterBlock(Sizes), ...);
  f->SetNumResiduals(kResiduals);
  return f;
}

}  // namespace camimu::test
