// IMU preintegration between two instants on the IMU clock (Forster et al., with a midpoint rule).
//
// For each step [tau_a, tau_b] of length dt between the window ends and the samples inside it,
// the measurement is linearly interpolated at the step midpoint; with w = w_mid - b_g,
// a = a_mid - b_a, E = Exp(w dt), H = Exp(w dt / 2) and R_m = dR H (the rotation at mid-step):
//   dp += dv dt + 1/2 R_m a dt^2,   dv += R_m a dt,   dR <- dR E.
// Using R_m instead of dR removes the first-order bias plain Euler leaves in dv/dp.
//
// Bias Jacobians (right perturbation dR(b_g + d) ~ dR Exp(dR_dbg d)); with
// G = H^T dR_dbg - 1/2 J_r(w dt/2) dt (so R_m(b_g + d) ~ R_m Exp(G d)):
//   dp_dba += dv_dba dt - 1/2 R_m dt^2         dp_dbg += dv_dbg dt - 1/2 R_m [a]x G dt^2
//   dv_dba -= R_m dt                           dv_dbg -= R_m [a]x G dt
//   dR_dbg <- E^T dR_dbg - J_r(w dt) dt
// Accelerometer scale Jacobians (per-axis correction factors t, the corrected acceleration
// T (a_meas - b_a_lin) with T = diag(t), linearised at T = I; column k is d/dt_k, and dv, dp are
// linear in T, so with b_a_lin = 0 the model dv(T, b) = dv + dv_dsa (t - 1) + dv_dba b is exact
// for the held rotation):
//   dp_dsa += dv_dsa dt + 1/2 R_m diag(a) dt^2     dv_dsa += R_m diag(a) dt
// IMU intrinsics (optional, `intrinsics_jacobians`): the rates are corrected by the gyro matrix
// T_g (true = T_g (measured - b_g), linearised at T_g,lin, which the steps apply), and the
// accelerometer correction T_a is lower triangular (its diagonal is t above; the off-diagonal
// entries m = (T_yx, T_zx, T_zy) enter linearly, like the scale). With u = w_mid_measured - b_g,
// a perturbation T_g = T_g,lin + D changes the step's rate by D u = W vec(D), W = [u_x I, u_y I,
// u_z I] (vec column-major), where a bias change d changes it by -T_g,lin d. So the T_g Jacobians
// follow the bias recursions with W in place of -I, and the bias Jacobians are the recursions'
// sums times T_g,lin:
//   G_T = H^T dR_dTg + 1/2 J_r(w dt/2) dt W
//   dp_dTg += dv_dTg dt - 1/2 R_m [a]x G_T dt^2     dv_dTg -= R_m [a]x G_T dt
//   dR_dTg <- E^T dR_dTg + J_r(w dt) dt W
//   dp_dm += dv_dm dt + 1/2 R_m S dt^2   dv_dm += R_m S dt,   S = [e_y a_x, e_z a_x, e_z a_y]
// Noise (docs/math.md §3, error state eta = [dphi, dv, dp]):  Sigma <- A Sigma A^T + B Qg B^T + C Qa C^T,
//   A = [E^T 0 0; -R_m[a]x H^T dt  I  0; -1/2 R_m[a]x H^T dt^2  I dt  I],
//   B = [J_r(w dt) dt; -1/2 R_m[a]x J_r(w dt/2) dt^2; -1/4 R_m[a]x J_r(w dt/2) dt^3],
//   C = [0; R_m dt; 1/2 R_m dt^2],  Qg = sg^2/dt I,  Qa = sa^2/dt I.
#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <vector>

#include "camimu/core/types.hpp"

namespace camimu {

struct ImuNoise {
  double gyro_noise_density_radps_sqrthz = 1.6968e-4;  // EuRoC datasheet
  double accel_noise_density_mps2_sqrthz = 2.0e-3;
};

// The intrinsics Jacobians of one window (header comment); shared between copies, read-only.
struct IntrinsicsJacobians {
  Eigen::Matrix3d gyro_correction_lin = Eigen::Matrix3d::Identity();  // T_g,lin
  Eigen::Matrix<double, 3, 9> d_dR_d_tg = Eigen::Matrix<double, 3, 9>::Zero();
  Eigen::Matrix<double, 3, 9> d_dv_d_tg = Eigen::Matrix<double, 3, 9>::Zero();
  Eigen::Matrix<double, 3, 9> d_dp_d_tg = Eigen::Matrix<double, 3, 9>::Zero();
  Eigen::Matrix3d d_dv_d_ma = Eigen::Matrix3d::Zero();  // columns T_yx, T_zx, T_zy
  Eigen::Matrix3d d_dp_d_ma = Eigen::Matrix3d::Zero();
};

struct Preintegrated {
  bool valid = false;  // false when the window leaves the IMU span or crosses a gap
  int64_t t_i_ns = 0, t_j_ns = 0;
  double dt_s = 0.0;
  Eigen::Vector3d gyro_bias_lin_radps = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_bias_lin_mps2 = Eigen::Vector3d::Zero();
  Eigen::Matrix3d dR = Eigen::Matrix3d::Identity();
  Eigen::Vector3d dv = Eigen::Vector3d::Zero();
  Eigen::Vector3d dp = Eigen::Vector3d::Zero();
  Eigen::Matrix3d d_dR_d_bg = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d d_dv_d_bg = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d d_dv_d_ba = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d d_dp_d_bg = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d d_dp_d_ba = Eigen::Matrix3d::Zero();
  // Per-axis accelerometer scale correction (column k: d/dt_k at T = I, header comment).
  Eigen::Matrix3d d_dv_d_sa = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d d_dp_d_sa = Eigen::Matrix3d::Zero();
  Eigen::Matrix<double, 9, 9> covariance = Eigen::Matrix<double, 9, 9>::Zero();  // [dphi, dv, dp]
  // Only when asked for (a pointer: most solves do not estimate them, and a 1 h recording keeps
  // hundreds of thousands of windows).
  std::shared_ptr<const IntrinsicsJacobians> intrinsics;
  // Body angular rate (bias-corrected) interpolated at the window ends, IMU frame.
  Eigen::Vector3d omega_i_radps = Eigen::Vector3d::Zero();
  Eigen::Vector3d omega_j_radps = Eigen::Vector3d::Zero();
};

// Index of the last sample with t_ns <= t (or 0), searching from `hint` forwards or by bisection.
size_t find_sample(const std::vector<ImuSample>& samples, int64_t t_ns, size_t hint = 0);

// Which part of the covariance to propagate: none, the rotation block only (step 1), or all 9x9.
enum class CovarianceMode { none, rotation, full };

// Preintegrates [t_i_ns, t_j_ns]. `max_step_ns` marks gaps: a sample step longer than it inside
// the window makes the result invalid. `hint` speeds up sequential calls (may be null).
// `gyro_correction` is T_g,lin (the rates are T_g,lin (w - b_g)); `intrinsics_jacobians` fills
// `intrinsics` (not with rotation_only's translation terms: their Jacobians stay zero).
// `rotation_only` computes dR, d_dR_d_bg and the rotation covariance block only (dv, dp and their
// Jacobians stay zero; the covariance mode must then be none or rotation).
// The full covariance is propagated on steps of up to `covariance_step_s`, merging shorter
// sample steps (1 kHz: 8 per step; a step closes when one more sample period would exceed it) with the mean rate and acceleration over the merged step: the
// noise model is continuous-time (Q = s^2 / dt), so this changes the covariance only at higher
// order (tests/imu, 1 kHz "full" preset), while the estimates and bias Jacobians stay per sample.
// With the default, IMUs at 200 Hz and below (EuRoC) keep one step per sample.
constexpr double kDefaultCovarianceStepS = 0.008;
Preintegrated preintegrate(const std::vector<ImuSample>& samples, int64_t t_i_ns, int64_t t_j_ns,
                           const Eigen::Vector3d& gyro_bias_radps, const Eigen::Vector3d& accel_bias_mps2,
                           const ImuNoise& noise, int64_t max_step_ns, size_t* hint = nullptr,
                           CovarianceMode covariance = CovarianceMode::full, bool rotation_only = false,
                           double covariance_step_s = kDefaultCovarianceStepS,
                           const Eigen::Matrix3d& gyro_correction = Eigen::Matrix3d::Identity(),
                           bool intrinsics_jacobians = false);

// The preintegration over [t_i, t_j] from a = [t_i, t_k] and b = [t_k, t_j], both linearised at
// the same biases (Forster et al. 2017, the chain rule of their eqs. 33-35, with this file's right
// perturbation dR_true = dR Exp(dphi)):
//   dR = dR_a dR_b,   dv = dv_a + dR_a dv_b,   dp = dp_a + dv_a dt_b + dR_a dp_b;
//   d_dR_d_bg = dR_b^T d_dR_d_bg_a + d_dR_d_bg_b,
//   d_dv_d_bg = d_dv_d_bg_a - dR_a [dv_b]x d_dR_d_bg_a + dR_a d_dv_d_bg_b,   d_dv_d_ba = d_dv_d_ba_a + dR_a d_dv_d_ba_b,
//   d_dp_d_bg = d_dp_d_bg_a + d_dv_d_bg_a dt_b - dR_a [dp_b]x d_dR_d_bg_a + dR_a d_dp_d_bg_b (ba alike, no [.]x term);
//   d_dv_d_sa, d_dp_d_sa as d_dv_d_ba, d_dp_d_ba (the accelerometer scale enters like its bias);
//   the intrinsics' d_dX_d_tg as d_dX_d_bg and d_dX_d_ma as d_dX_d_ba (when both parts have them);
//   eta = F eta_a + G eta_b with independent noise, so Sigma = F Sigma_a F^T + G Sigma_b G^T,
//   F = [dR_b^T 0 0; -dR_a [dv_b]x I 0; -dR_a [dp_b]x I dt_b I],  G = diag(I, dR_a, dR_a).
// Invalid when either part is. Matches preintegrate() over [t_i, t_j] exactly when t_k is a sample
// time and the covariance keeps one step per sample (tests/imu).
Preintegrated compose(const Preintegrated& a, const Preintegrated& b);

}  // namespace camimu
