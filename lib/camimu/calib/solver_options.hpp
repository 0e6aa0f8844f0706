// Options shared by the step-1 and step-2 solvers, with their defaults.
#pragma once
#include <array>
#include <optional>
#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "camimu/calib/hold_spec.hpp"
#include "camimu/imu/preintegration.hpp"

namespace camimu {

enum class RobustLoss { none, huber, cauchy };

// The loss's name in configs, on the command line and in calibration.yaml.
inline const char* robust_loss_name(RobustLoss loss) {
  return loss == RobustLoss::huber ? "huber" : loss == RobustLoss::cauchy ? "cauchy" : "none";
}
inline std::optional<RobustLoss> robust_loss_from_name(const std::string& name) {
  for (const RobustLoss l : {RobustLoss::huber, RobustLoss::cauchy, RobustLoss::none})
    if (name == robust_loss_name(l)) return l;
  return std::nullopt;
}

struct SolverOptions {
  ImuNoise imu_noise;  // datasheet densities; gyro density weights step 1
  // Effective accelerometer density used to weight step 2 (covers unmodelled errors; see docs).
  double accel_weight_noise_density_mps2_sqrthz = 0.03;
  double rotation_noise_deg = 0.05;  // per camera pose, isotropic
  double position_noise_m = 0.0002;  // per camera pose (metric), isotropic; ratio to the accel density is what matters
  RobustLoss loss = RobustLoss::huber;
  double loss_scale = 3.0;             // in whitened (sigma) units
  int max_iterations = 100;            // Ceres iterations per solve
  int max_relinearisations = 6;        // re-preintegration rounds
  double max_gap_periods = 5.0;        // IMU step longer than this x median period is a gap
  double min_rotation_init_deg = 1.0;  // windows with less rotation skip the closed-form init
  double init_window_s = 0.5;          // window length for the closed-form rotation init
  // Offset start: scan of the robust step-1 cost around the coarse offset (calib/offset_scan.hpp),
  // at most this far (the alignment's search window).
  double time_offset_scan_max_half_width_s = 1.0;
  // ... and at least this far (the coarse correlation peak's half width; 0 = none).
  double time_offset_scan_min_half_width_s = 0.0;
  // Camera rotation noise per axis estimated from the trajectory (sync/pose_noise.hpp); 0 = none.
  double pose_rotation_noise_estimate_deg = 0.0;
  // Position noise per axis, trajectory units, estimated the same way (step 2's interval choice).
  double pose_position_noise_estimate = 0.0;
  // Step 2's interval length: < 0 chosen from the data (auto, the default; calib/step2_interval.hpp),
  // 0 consecutive poses, > 0 that many seconds.
  double step2_interval_s = -1.0;
  // Overlap of step 2's intervals (poses per interval): each row's weight is divided by it, the
  // variance component is estimated without it (set by step 2 itself).
  int step2_overlap = 1;
  // Threads for camimu's own parallel loops (preintegration, velocity elimination), which give
  // identical results for any count. Ceres itself runs single-threaded: its multi-threaded
  // reductions are not bitwise reproducible, and batch reruns promise byte-identical outputs.
  int num_threads = 2;
  // Variance components: multipliers on the modelled residual sigmas, re-estimated by the solvers
  // from the residuals (median of the squared whitened norms against the chi^2 median), so the
  // rotation and translation residuals are weighted by their real scatter. 1 = as configured.
  bool estimate_noise_scale = true;
  double rotation_sigma_scale = 1.0;
  double translation_sigma_scale = 1.0;

  // Fixing and priors.
  bool fix_rotation = false;
  bool fix_gyro_bias = false;
  bool fix_time_offset = false;
  // The clock drift (Step1State::clock_drift_ppm): estimated in step 1 and the joint step 2 when set,
  // else held at initial_clock_drift_ppm. time_reference_ns: the camera stamp (on the poses' clock as
  // given to the solvers) where time_offset_s holds.
  bool estimate_clock_drift = false;
  double initial_clock_drift_ppm = 0.0;
  int64_t time_reference_ns = 0;
  std::optional<Eigen::Quaterniond> initial_q_imu_cam;
  std::optional<Eigen::Vector3d> initial_gyro_bias_radps;
  std::optional<double> initial_time_offset_s;

  // Step 2.
  bool estimate_translation = true;
  bool free_scale = false;
  bool fix_translation = false;
  bool fix_accel_bias = false;
  bool fix_gravity = false;
  double gravity_norm_mps2 = 9.81;
  std::optional<Eigen::Vector3d> initial_p_imu_cam_m;
  std::optional<Eigen::Vector3d> initial_accel_bias_mps2;
  bool joint_refinement = true;
  // Per-axis accelerometer scale correction t_a (a_true = diag(t_a) a_meas - b, see
  // calib/translation_residual.hpp): which axes step 2 estimates; the others stay at 1.
  std::array<bool, 3> estimate_accel_scale = {false, false, false};
  // One common factor for the estimated axes (t_a = t (1, 1, 1)): the part a phone's motion
  // determines through |g| when the per-axis factors are not.
  bool accel_scale_isotropic = false;
  // --imu-intrinsics auto: step 2 starts with the scale held and, after its first
  // (least-squares) round, estimates what the information there determines (calib/step2_intrinsics.hpp).
  bool accel_scale_auto = false;
  // > 0: a prior b_a ~ N(0, sigma^2 I) on the accelerometer bias while the accelerometer scale is
  // estimated (the two are confounded when gravity stays near one axis; step2_intrinsics.hpp).
  double accel_bias_prior_sigma_mps2 = 0.0;
  bool any_accel_scale() const { return estimate_accel_scale[0] || estimate_accel_scale[1] || estimate_accel_scale[2]; }
  // --imu-intrinsics scale / scale-misalignment: the accelerometer correction's lower
  // off-diagonal entries (T_yx, T_zx, T_zy: the Kalibr scale-misalignment frame, the accelerometer's
  // x axis and xy plane define the IMU frame) and the gyro correction T_g (true rate = T_g (w -
  // b_g); entries column-major, 9), each entry estimated or held at identity. A T_g entry or an
  // off-diagonal entry estimated makes step 2 carry both blocks (velocity_elimination.hpp).
  std::array<bool, 3> estimate_accel_misalignment = {false, false, false};
  std::array<bool, 9> estimate_gyro_matrix = {false, false, false, false, false, false, false, false, false};
  bool any_gyro_intrinsics() const {
    for (bool b : estimate_gyro_matrix)
      if (b) return true;
    return estimate_accel_misalignment[0] || estimate_accel_misalignment[1] || estimate_accel_misalignment[2];
  }

  // Unobservable directions held at prior values (set by the pipeline after the observability
  // analysis of a first pass; empty otherwise).
  HoldSpec hold;
};

}  // namespace camimu
