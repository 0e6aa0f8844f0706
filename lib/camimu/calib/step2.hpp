// Step 2: p_imu_cam, gravity in the trajectory world, scale and accelerometer bias from the
// preintegrated dv/dp and the camera positions, followed by a joint refinement with the
// step-1 rotation residuals (all parameters together) unless disabled.
#pragma once
#include <array>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "camimu/calib/information.hpp"
#include "camimu/calib/solver_options.hpp"
#include "camimu/calib/step1.hpp"
#include "camimu/calib/step2_interval.hpp"
#include "camimu/calib/translation_residual.hpp"
#include "camimu/calib/step2_outputs.hpp"

namespace camimu {

struct Step2State {
  Eigen::Vector3d p_imu_cam_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d gravity_world_mps2 = Eigen::Vector3d(0, 0, -9.81);
  Eigen::Vector3d accel_bias_mps2 = Eigen::Vector3d::Zero();
  double scale = 1.0;
  Eigen::Vector3d accel_scale = Eigen::Vector3d::Ones();          // t_a, the per-axis correction (1 = none)
  Eigen::Vector3d accel_misalignment = Eigen::Vector3d::Zero();   // (T_yx, T_zx, T_zy) of the correction
  Eigen::Matrix3d gyro_correction = Eigen::Matrix3d::Identity();  // T_g
};

struct LinearInit {
  Step2State state;
  double gravity_norm_mps2 = 0;                // |g| of the solution (the unconstrained one: a data-quality check)
  bool gravity_norm_fixed = false;             // solved with |g| fixed (then gravity_norm_mps2 = G)
  double unconstrained_gravity_norm_mps2 = 0;  // with gravity_norm_fixed: the free solution's |g|
  size_t triplets = 0;
};

// Three-frame elimination (docs/math.md §4a) over windows of about `window_s`, b_a = 0:
//   lambda s + Phi p_imu_cam + beta g = gamma, solved by least squares for [s,] p_imu_cam, g;
// with fixed_gravity_norm_mps2 > 0 subject to |g| = fixed_gravity_norm_mps2 (gravity_hint picks
// the side in the degenerate case: norm_constrained_least_squares.hpp).
LinearInit linear_init_step2(const std::vector<TranslationInterval>& intervals, const std::vector<size_t>& pose_i,
                             const std::vector<size_t>& pose_j, const Eigen::Quaterniond& q_imu_cam, bool free_scale,
                             double window_s, double fixed_gravity_norm_mps2 = 0,
                             const Eigen::Vector3d& gravity_hint = Eigen::Vector3d(0, 0, -1));

// Gravity from the mean specific force: summed over the intervals in IMU-frame-at-start
// coordinates, sum_k R_world_imu,k dv_k = (v_end - v_start) - g T exactly (b_a = 0, contiguous
// intervals), so g ~ -sum_k R_world_imu,k dv_k / T, off by the net velocity change over T
// (rest to rest: 0) and the rotated accelerometer bias (< 1 deg for |b_a| < 0.17 m/s^2). Needs no
// acceleration, so it holds where the three-frame elimination is degenerate (constant rate).
Eigen::Vector3d mean_specific_force_gravity(const std::vector<TranslationInterval>& intervals,
                                            const Eigen::Quaterniond& q_imu_cam);

// Why --imu-intrinsics auto chose as it did (calib/step2_intrinsics.hpp).
enum class AccelScaleReason {
  not_decided,        // imu_intrinsics not auto
  per_axis,           // estimated per axis: the motion determines every axis
  common_factor,      // one factor for all axes: the motion determines only their common factor
  held_undetermined,  // held at 1: the motion does not determine it
  held_calibrated,    // held at 1: within 1 % (or 3 sigma) of identity, a calibrated IMU
  held_inseparable,   // held at 1: a common factor fits, but the motion does not separate it from the bias
};

struct Step2Result {
  Step2State initial, state;
  Step1State step1;  // rotation, gyro bias and offset after the joint refinement
  std::optional<double> gravity_norm_linear_init_mps2;
  SolveSummary summary;
  Information information;
  Information predicted_information;  // same blocks, IMU-predicted camera rotations (observability)
  double rotation_sigma_scale = 1.0, translation_sigma_scale = 1.0;  // variance components used
  std::map<std::string, double> correlation_time;                    // per parameter (residual_correlation.hpp)
  // Raw residuals per consecutive interval at the start (after the linear initialisation); those at
  // the solution are velocity/position_residuals_per_interval below. The pipeline summarises them
  // (core/residual_stats.hpp). outlier_rows: rows whitened beyond the robust loss's scale.
  std::vector<Eigen::Vector3d> velocity_residuals_before, position_residuals_before;
  size_t outlier_rows = 0;
  IntervalSet intervals;                        // rotation intervals (consecutive poses) of the final solve
  Step2Interval interval;                       // the translation rows' length (step2_interval.hpp)
  double linear_init_window_s = 0;              // windows of the linear start that was used
  bool linear_init_gravity_norm_fixed = false;  // that start solved with |g| fixed (no free one plausible)
  double pose_rotation_noise_rad = 0;           // white, per axis, behind the interval choice's bias estimate
  size_t intervals_step2 = 0;                   // translation rows
  std::vector<size_t> interval_pose_i;
  std::vector<double> interval_dt_s;  // each translation row's length
  // Each row's end pose, start rotation R_i (world <- IMU; the residuals are in frame i) and camera
  // displacement P_j - P_i (world, trajectory units): what calib/step2_fit.hpp combines.
  std::vector<size_t> interval_pose_j;
  std::vector<Eigen::Matrix3d> interval_R_world_imu_i;
  std::vector<Eigen::Vector3d> interval_displacement;
  std::vector<Eigen::Vector3d> velocity_residuals_per_interval, position_residuals_per_interval;
  std::vector<std::string> warnings;
  // The accelerometer scale as solved (auto: as decided after the first round, step2_intrinsics.hpp).
  std::array<bool, 3> accel_scale_estimated = {false, false, false};
  bool accel_scale_isotropic = false;
  double accel_bias_prior_sigma_mps2 = 0.0;  // the prior used (0: none)
  std::string accel_scale_decision;          // what auto decided and why (empty otherwise)
  AccelScaleReason accel_scale_reason = AccelScaleReason::not_decided;
  bool accel_gravity_reading_off = false;  // auto: |accelerometer| reads gravity beyond kGravityReadingBound
  // auto, held as a guess (inseparable or undetermined): per parameter name, how far the held
  // common factor's plausible error moves it (step2_intrinsics.hpp); joined to its sigma.
  std::map<std::string, double> accel_scale_held_sensitivity;
  // The gyro's scale, held at 1 (not estimated): per parameter name, what it may cost
  // (step2_intrinsics.hpp held_gyro_scale_sensitivity); joined to its sigma.
  std::map<std::string, double> gyro_scale_held_sensitivity;
  // The other intrinsics' entries as solved (solver_options.hpp).
  std::array<bool, 3> accel_misalignment_estimated = {false, false, false};
  std::array<bool, 9> gyro_matrix_estimated = {false, false, false, false, false, false, false, false, false};
};

Step2Result solve_step2(const std::vector<ImuSample>& imu, const std::vector<StampedPose>& poses,
                        const Step1Result& step1, const SolverOptions& options);

// What a solve hands to the result (calib/step2_outputs.hpp, calib/step2_outputs.cpp): the rows'
// length, noise, candidates and neighbours (the fit and the length sensitivities are judged after),
// and the IMU intrinsics as estimated (their sigmas come from the analysis, the mode asked from the
// config).
Step2Info step2_info(const Step2Result& s2);
ImuIntrinsics step2_intrinsics(const Step2Result& s2);

// Builds the step-2 interval data from preintegrated intervals (accel terms included).
// `scale_ref` is the current scale estimate; with free scale the position rows are weighted per
// trajectory unit (see TranslationInterval::position_per_scale).
std::vector<TranslationInterval> make_translation_intervals(const IntervalSet& set,
                                                            const std::vector<StampedPose>& poses,
                                                            const SolverOptions& options, double scale_ref = 1.0);

}  // namespace camimu
