// Step-2 velocity/position residual for one camera interval i -> j (docs/math.md §4), with the
// extrinsic rotation and gyro bias free too, so the same cost serves the joint refinement.
// What the solve runs (translation_residual.cpp): velocity_elimination.cpp sums
// linearise_translation over the intervals; TranslationCost (translation_cost.hpp) is the tests' form.
//
// With R_k = R_ck R_imu_cam^T (IMU orientation in the trajectory world), g = G u (|u| = 1),
// s = exp(sigma), p_bk = s P_k - R_k p_imu_cam (IMU position, metric), dbg = b_g - b_g_lin,
// dba = b_a - b_a_lin, dt_a = t_a - 1 (the per-axis accelerometer scale correction, the
// corrected acceleration T_a (a_meas - b_a_lin) - dba with T_a = diag(t_a); preintegration.hpp):
//   y_v = v_j - v_i - g dt,              r_v = R_i^T y_v - (dv + J^g_v dbg + J^a_v dba + J^s_v dt_a)
//   y_p = p_bj - p_bi - v_i dt - g dt^2/2, r_p = R_i^T y_p - (dp + J^g_p dbg + J^a_p dba + J^s_p dt_a)
// Tangent Jacobians (right perturbation R_imu_cam <- R_imu_cam Exp(phi), so R_k <- R_k Exp(-R_imu_cam phi)):
//   d_rv_d_vi = -R_i^T            d_rp_d_vi = -R_i^T dt         d_rv_d_vj = R_i^T
//   d_rv_d_u  = -G R_i^T dt       d_rp_d_u  = -G R_i^T dt^2/2   (ambient; SphereManifold lifts it)
//   d_rp_d_sigma = s R_i^T (p_world_cam_j - p_world_cam_i)                          d_rp_d_p = I - R_i^T R_j
//   d_rv_d_ba = -J^a_v            d_rp_d_ba = -J^a_p            d_r_d_bg = -J^g_v, -J^g_p
//   d_rv_d_ta = -J^s_v            d_rp_d_ta = -J^s_p
//   d_rv_d_phi = -[R_i^T y_v]x R_imu_cam
//   d_rp_d_phi = -[R_i^T y_p]x R_imu_cam - R_i^T R_j [p_imu_cam]x R_imu_cam + [p_imu_cam]x R_imu_cam
// IMU intrinsics (when the interval carries them, imu/preintegration.hpp): the accelerometer's
// lower off-diagonal entries m and the gyro correction T_g enter like the biases,
//   r_v -= J^m_v m + J^T_v vec(T_g - T_g,lin),   r_p -= J^m_p m + J^T_p vec(T_g - T_g,lin)
//   d_r_d_m = -J^m,   d_r_d_tg = -J^T  (v and p rows alike)
// The time offset is held at its linearisation value here: the rotation residual constrains it.
//
// Free scale (position_per_scale): the position rows are r_p / s instead of r_p. In r_p the noisy
// camera positions are multiplied by the unknown s, an errors-in-variables setup that shrinks s
// (measured: -1.6 % with 1 mm pose noise); in r_p / s = R_i^T (p_world_cam_j - p_world_cam_i) - X / s the noisy
// positions enter with a fixed coefficient and s multiplies only IMU terms. The weights stay
// those of r_p scaled by 1 / scale_ref (the current estimate), and
//   d(r_p / s)/d_sigma = R_i^T (p_world_cam_j - p_world_cam_i) - r_p / s,  every other position-row Jacobian / s.
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <memory>

namespace camimu {

struct IntrinsicsJacobians;  // imu/preintegration.hpp

struct TranslationInterval {
  double dt_s = 0;
  Eigen::Vector3d dv = Eigen::Vector3d::Zero(), dp = Eigen::Vector3d::Zero();
  Eigen::Matrix3d d_dv_d_bg = Eigen::Matrix3d::Zero(), d_dv_d_ba = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d d_dp_d_bg = Eigen::Matrix3d::Zero(), d_dp_d_ba = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d d_dv_d_sa = Eigen::Matrix3d::Zero(), d_dp_d_sa = Eigen::Matrix3d::Zero();
  Eigen::Vector3d gyro_bias_lin_radps = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_bias_lin_mps2 = Eigen::Vector3d::Zero();
  Eigen::Matrix3d R_world_cam_i = Eigen::Matrix3d::Identity(), R_world_cam_j = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p_world_cam_i = Eigen::Vector3d::Zero(), p_world_cam_j = Eigen::Vector3d::Zero();  // trajectory units
  double gravity_norm_mps2 = 9.81;
  bool position_per_scale = false;
  Eigen::Matrix<double, 6, 6> sqrt_information = Eigen::Matrix<double, 6, 6>::Identity();
  std::shared_ptr<const IntrinsicsJacobians> intrinsics;  // null: m and T_g held at their linearisation
};

struct TranslationState {
  Eigen::Quaterniond q_imu_cam;
  Eigen::Vector3d gyro_bias_radps, v_i, v_j, gravity_unit, p_imu_cam_m, accel_bias_mps2;
  double log_scale = 0;
  Eigen::Vector3d accel_scale = Eigen::Vector3d::Ones();          // t_a, the per-axis correction (1 = none)
  Eigen::Vector3d accel_misalignment = Eigen::Vector3d::Zero();   // m = (T_yx, T_zx, T_zy)
  Eigen::Matrix3d gyro_correction = Eigen::Matrix3d::Identity();  // T_g
};

// Unweighted [r_v; r_p] (metric).
Eigen::Matrix<double, 6, 1> translation_residual(const TranslationInterval& m, const TranslationState& x);
// The residual the cost whitens: [r_v; r_p] or [r_v; r_p / s] (see position_per_scale).
Eigen::Matrix<double, 6, 1> translation_cost_residual(const TranslationInterval& m, const TranslationState& x);

// The whitened residual L [r_v; r_p (/ s)] and its Jacobians, the quaternion one in the tangent
// of the right perturbation (phi above), gravity against the ambient unit vector.
enum class TranslationJacobians { none, velocities, all };
struct TranslationLinearisation {
  Eigen::Matrix<double, 6, 1> residual;
  Eigen::Matrix<double, 6, 3> d_r_d_phi, d_r_d_bg, d_r_d_vi, d_r_d_vj, d_r_d_u, d_r_d_p, d_r_d_ba, d_r_d_ta;
  Eigen::Matrix<double, 6, 1> d_r_d_sigma;
  Eigen::Matrix<double, 6, 3> d_r_d_ma;  // zero without intrinsics on the interval
  Eigen::Matrix<double, 6, 9> d_r_d_tg;  // T_g column-major; zero without intrinsics
};
TranslationLinearisation linearise_translation(const TranslationInterval& m, const TranslationState& x,
                                               TranslationJacobians which);

}  // namespace camimu
