// Single-axis motion without acceleration across the axis: an exact symmetry of the cost.
//
// When all rotation is about one fixed axis (IMU frame n_b, world n) and the IMU's acceleration
// across that axis is constant in the IMU frame (the usual case: the IMU stands still or moves
// along the axis, e.g. a turntable or a constant-rate spin), then for every angle theta
//   R_imu_cam -> Exp(theta n_b) R_imu_cam,   p_imu_cam -> Exp(theta n_b) p_imu_cam,
//   g_world   -> Exp(-theta n) g_world,      b_a -> b_a + (I - Exp(theta n_b)) a_b,perp
// leaves every residual unchanged: R_world_imu(t) = R0 Exp(phi(t) n_b) commutes with the rotation
// about n_b, so the IMU trajectory is the same and its specific force R^T (a - g) + b_a too.
// R_imu_cam about the axis (and gravity about it) is then not determined at all, whatever the
// local information at a solution says: camera noise breaks the symmetry slightly, and the
// solver lands anywhere on the circle (140 deg off on the constant-rate preset) with a
// noise-sized local sigma. docs/observability.md "Constant rate / single axis".
//
// Detected from the data, not from the information:
//  1. single axis: the per-interval mean gyro (bias-corrected) across its dominant axis n_b,
//     against gyro white noise,  snr_rate = rms|w_perp| / (sqrt(2) sigma_g / sqrt(dt));
//  2. no cross-axis acceleration: per camera interval k the mean specific force in the world,
//     s_k = R_world_imu(t_k) dv_k / dt_k (preintegrated without accel bias), must be explained
//     across the axis by the symmetry's model  P s_k = A + P R_world_imu(t_k) M_k B  (A: -g and any
//     constant across the axis, 2 unknowns in the world plane; B: accel bias plus a constant
//     IMU-frame acceleration across the axis, 2 unknowns in the IMU plane; M_k = mean dR over the
//     interval, P the projection across n). The fit's rms residual against the noise of s_k,
//       sigma_k^2 = sigma_a^2 / dt_k + (sigma_rot |s_k|)^2  per component
//     (accelerometer white noise averaged over the interval, camera rotation noise turning s_k; the
//     pipeline passes the configured rotation noise times the rotation residuals' estimated
//     variance component when that is above 1, so an understated noise cannot hide the symmetry),
//     is snr_accel. Any other motion across the axis (hand-held translation) leaves a residual.
// Both at the noise level (below 3 by default) means the symmetry holds.
#pragma once
#include <Eigen/Core>
#include <optional>
#include <vector>

#include "camimu/calib/step1_state.hpp"
#include "camimu/analysis/calibration_result.hpp"
#include "camimu/core/types.hpp"

namespace camimu {

struct SingleAxisCheck {
  bool analysed = false;
  Eigen::Vector3d axis_imu = Eigen::Vector3d::UnitZ();    // n_b, unit
  Eigen::Vector3d axis_cam = Eigen::Vector3d::UnitZ();    // R_cam_imu n_b: the rotation tangent's direction
  Eigen::Vector3d axis_world = Eigen::Vector3d::UnitZ();  // n in the trajectory world
  double off_axis_rate_snr = 0;                           // 1. above
  std::optional<double> cross_axis_accel_snr;             // 2. above; only computed for single-axis rotation
  bool symmetric = false;                                 // both below the threshold
};

// `rates`: per camera interval mean gyro (bias-corrected) as in CalibrationResult::rates.
// `poses` on the IMU clock base (whole-second clock shift applied), stamped t_cam: the IMU instant
// is t_cam + state.time_offset_s. Needs at least 10 intervals, else analysed = false.
// `snr_below` (default 3, observability.single_axis_snr_below): below it an excitation is
// indistinguishable from noise, as for the time offset. 2. is computed only when 1. is below it
// (it preintegrates every camera interval: 0.8 s on an hour at 1 kHz, for no purpose when the
// rotation has a second axis).
SingleAxisCheck check_single_axis(const RateSeries& rates, const std::vector<ImuSample>& imu,
                                  const std::vector<StampedPose>& poses, const Step1State& state,
                                  double gyro_noise_density_radps_sqrthz, double accel_noise_density_mps2_sqrthz,
                                  double rotation_noise_rad, double snr_below = 3.0);

}  // namespace camimu
