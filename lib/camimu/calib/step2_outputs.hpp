// What step 2 hands to the result (analysis/calibration_result.hpp): its rows and their fit, the
// length check, and the IMU intrinsics it estimated. Filled by step2_outputs() from a Step2Result
// (calib/step2.hpp), so the pipeline takes them whole.
#pragma once
#include <Eigen/Core>
#include <array>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace camimu {

// Step 2's fit against the inputs' own noise (calib/step2_fit.hpp).
struct Step2Fit {
  bool computed = false;
  double expected_velocity_mps = 0, measured_velocity_mps = 0;  // per axis, median row / robust scatter
  double expected_position_m = 0, measured_position_m = 0;      // per axis, median row / robust scatter
  double ratio = 0, ratio_sigma = 0, bound = 0;
  size_t rows = 0;  // velocity-free values judged
  size_t span = 1;  // step 2's rows per composite judged (calib/step2_fit.hpp)
  double correlation_time = 1, effective_rows = 0;
  // The noise sources used.
  double accel_noise_density_mps2_sqrthz = 0;
  std::string accel_noise_source;  // "configured" or "estimated from the accelerometer"
  double position_noise_m = 0;     // per axis, metric
  std::string position_noise_source = "fourth differences of the trajectory";
  double rotation_noise_rad = 0;  // per axis: the smaller of fourth differences and step 1's residuals
  // The scale the velocity-free values ask for with no solve (calib/step2_fit.hpp) and its sigma;
  // scale_misfit: the scale was fixed and scale_fit lies above twice it and beyond 3 sigma (a
  // metric trajectory's scale error is a few % at most, VIO drift; the smallest unit mix-up, feet
  // for metres, is 3.28; position noise only pulls scale_fit down).
  double scale_fit = 1, scale_fit_sigma = 0;
  bool scale_misfit = false;
  bool within() const { return !computed || (ratio <= bound && !scale_misfit); }
};

// One candidate length of step 2's rows (calib/step2_interval.hpp).
struct IntervalCandidate {
  size_t poses_per_interval = 0;
  double length_s = 0;
  size_t triplets = 0;
  double row_sigma = 0;                     // sqrt(V(m)), the three-frame rows' noise (m s^2 in their own units)
  double sigma_p_m = 0;                     // predicted lever-arm sigma (trace), metres
  double sigma_scale_rel = 0;               // predicted relative scale sigma (free scale), else 0
  double bias_p_m = 0, bias_scale_rel = 0;  // errors-in-variables bias estimates
};

// Step 2 re-solved at a neighbouring candidate length (calib/step2_length_check.cpp): rotation,
// gyro bias and offset held at the solution; lever arm, gravity, scale and accelerometer bias free.
struct NeighbourLength {
  size_t poses_per_interval = 0;
  double length_s = 0;
  Eigen::Vector3d p_imu_cam_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d sigma_p_m = Eigen::Vector3d::Zero();  // from its own information
  double scale = 1, sigma_scale = 0;                    // sigma_scale 0 when the scale is fixed
};

// Step 2 re-solved with the camera orientations perturbed by +d and -d (calib/step2_length_check.cpp
// check_rotation_noise): what the orientation noise's errors in variables move the estimates by.
struct RotationNoiseCheck {
  bool done = false;
  double scale_bias_rel = 0;                            // relative (free scale)
  Eigen::Vector3d p_bias_m = Eigen::Vector3d::Zero();  // lever arm
};

// Step 2's translation rows (calib/step2_interval.hpp).
struct Step2Info {
  double interval_s = 0, linear_init_window_s = 0;
  bool linear_init_gravity_norm_fixed = false;  // the linear start needed |g| fixed (calib/step2_init.cpp)
  double pose_position_noise = 0, pose_rotation_noise_deg = 0;  // white, per axis (bias estimates)
  double pose_position_noise_attenuation = 0;  // free scale: from the scale's attenuation (0: not larger)
  size_t poses_per_interval = 0, intervals = 0;
  bool configured = false;
  std::vector<IntervalCandidate> candidates;  // the data-driven choice's table
  std::vector<NeighbourLength> neighbours;    // the length check's re-solves
  // Per axis, how far the neighbours' lever arms stray beyond both sigmas (analysis/sigma_widening.hpp);
  // already in sigma.translation_m. length_sensitivity_scale likewise for the scale (absolute).
  Eigen::Vector3d length_sensitivity_m = Eigen::Vector3d::Zero();
  double length_sensitivity_scale = 0;
  RotationNoiseCheck rotation_noise;  // free scale: joined to sigma.scale and sigma.translation_m
  Step2Fit fit;  // the rows' residuals against the inputs' own noise (calib/step2_fit.hpp)
};

// IMU intrinsics (calibration.yaml imu_intrinsics), as step 2 estimates them: measured = M true +
// bias for each sensor, M = diag(1 / t_a) with t_a the correction step 2 estimates
// (a_true = diag(t_a) a_meas - b).
struct ImuIntrinsics {
  std::string mode = "none";   // none | scale | auto (what was asked)
  std::string model = "none";  // none | scale (what was estimated)
  std::array<bool, 3> accel_scale_estimated = {false, false, false};
  Eigen::Vector3d accel_scale_correction = Eigen::Vector3d::Ones();  // t_a
  std::optional<Eigen::Vector3d> accel_scale_correction_sigma;       // per estimated axis, else 0
  double accel_bias_prior_sigma_mps2 = 0;  // prior on the accelerometer bias while estimated (0: none)
  std::string note;                        // what auto decided and why
  bool note_warns = false;                 // the note is also a run warning (pipeline/calibrate.cpp)
  // auto, the scale held at 1 (or its axes to one factor): per parameter, what that may cost (step2_intrinsics.hpp),
  // joined to the sigmas in quadrature (analysis/sigma_widening.hpp).
  std::map<std::string, double> held_scale_sensitivity;
  // The gyro's scale held at 1 (not estimated): per parameter, what it may cost
  // (calib/step2_intrinsics.hpp), joined to the sigmas in quadrature.
  std::map<std::string, double> gyro_scale_held_sensitivity;
  // scale / scale-misalignment: the accelerometer correction's lower off-diagonal entries m =
  // (T_yx, T_zx, T_zy) and the gyro correction T_g (true rate = T_g (w_meas - b_g)), with sigmas
  // per entry (0 where held).
  std::array<bool, 3> accel_misalignment_estimated = {false, false, false};
  Eigen::Vector3d accel_misalignment = Eigen::Vector3d::Zero();
  std::optional<Eigen::Vector3d> accel_misalignment_sigma;
  std::array<bool, 9> gyro_matrix_estimated = {false, false, false, false, false, false, false, false, false};
  Eigen::Matrix3d gyro_correction = Eigen::Matrix3d::Identity();
  std::optional<Eigen::Matrix3d> gyro_correction_sigma;
  // The corrections (true from measured) and the matrices written out (measured from true).
  Eigen::Matrix3d accel_correction() const {
    Eigen::Matrix3d T = accel_scale_correction.asDiagonal();
    T(1, 0) = accel_misalignment(0);
    T(2, 0) = accel_misalignment(1);
    T(2, 1) = accel_misalignment(2);
    return T;
  }
  // (+ 0: the inverse's structural zeros come out as -0, which the outputs would print.)
  Eigen::Matrix3d accel_matrix() const { return accel_correction().inverse().array() + 0.0; }
  Eigen::Matrix3d gyro_matrix() const { return gyro_correction.inverse().array() + 0.0; }
  bool any_gyro() const {
    for (bool b : gyro_matrix_estimated)
      if (b) return true;
    return false;
  }
};

}  // namespace camimu
