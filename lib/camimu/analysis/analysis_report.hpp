// What the analysis layer writes into a result (analysis/calibration_result.hpp): the
// observability report, the rotation agreement (the acceptance test) and the check against the
// gyro-only step 1.
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

namespace camimu {

// Per-parameter verdict of the observability analysis (docs/observability.md); verdict_name
// gives the word written to calibration.yaml and report.html.
enum class Verdict { observable, weak, unobservable, fixed, not_estimated };
const char* verdict_name(Verdict v);

struct ParameterObservability {
  std::string name;  // e.g. "rotation", "translation_m.x", "time_offset_s"
  Verdict verdict = Verdict::observable;
  double score = 0;  // normalised, 1 = as well determined as the best parameter direction
  std::string note;
};

struct WeakDirection {
  double relative_eigenvalue = 0;  // lambda / lambda_max
  std::string description;         // in parameter names
};

// How much an estimated parameter depends on a held (unobservable) direction's prior: the held
// solve determines it only given that prior (see analysis/held_prior.hpp).
struct HeldDependence {
  std::string parameter;             // e.g. "rotation.z"
  std::string held;                  // the held direction in parameter names, e.g. "translation_m.z"
  bool held_lever_arm = false;       // `held` has a lever-arm (translation_m) component
  std::string parameter_unit;        // deg, m, s, rad/s, m/s^2, rad (gravity direction), 1 (log scale)
  std::string held_unit;             // m, s, ...; "prior_sigma" when the direction mixes units
  double held_prior_sigma = 0;       // in held_unit (1 for "prior_sigma")
  double per_held_unit = 0;          // d parameter / d held, parameter_unit per held_unit
  double shift_per_prior_sigma = 0;  // |per_held_unit| * held_prior_sigma, parameter_unit
};

struct ObservabilityReport {
  bool analysed = false;
  std::vector<ParameterObservability> parameters;
  std::vector<WeakDirection> weakest_directions;
  Eigen::Vector3d rotation_excitation_deg = Eigen::Vector3d::Zero();   // per IMU axis, rms of rate*dt summed
  Eigen::Vector3d angular_rate_rms_radps = Eigen::Vector3d::Zero();    // per IMU axis
  Eigen::Vector3d angular_accel_rms_radps2 = Eigen::Vector3d::Zero();  // per IMU axis
  double time_offset_excitation_snr = 0;  // rate change vs gyro noise (see analysis/observability.hpp)
  // Single-axis symmetry check (analysis/single_axis.hpp; full runs only, else not analysed).
  bool single_axis_analysed = false;
  Eigen::Vector3d rotation_axis_imu = Eigen::Vector3d::Zero();  // dominant rotation axis, IMU frame, unit
  double off_axis_rate_snr = 0;                                 // rate across that axis vs gyro noise
  std::optional<double> cross_axis_accel_snr;  // acceleration across it the symmetry cannot absorb, vs noise
                                               // (computed only when off_axis_rate_snr is below the threshold)
  double thresholds_weak = 0, thresholds_unobservable = 0, thresholds_single_axis_snr = 0;
  std::vector<std::string> advice;
  std::vector<HeldDependence> held_prior_dependence;  // empty unless directions were held
};

// Gyro vs camera rotation over windows where motion dominates the pose noise
// (analysis/rotation_agreement.hpp).
struct RotationAgreement {
  size_t window_intervals = 0;  // w
  double window_s = 0;          // median duration of a window
  size_t windows = 0;
  double noise_floor_deg = 0;  // expected median residual from noise alone
  double median_rotation_deg = 0;
  double median_residual_deg = 0;
  double excess_ratio = 0;    // (median residual - noise floor) / median rotation
  double residual_ratio = 0;  // median residual / median rotation (no floor subtracted)
  double norm_ratio = 0;      // median |phi_imu| / median |phi_cam|
  double limit = 0;           // excess_ratio above it: the inputs disagree
  bool agree = true;
  std::string diagnosis;  // when they disagree: the reading the data looks like
};

// Step 1 alone (gyro and camera rotations), against which the final solve is checked.
struct GyroOnly {
  std::optional<Eigen::Quaterniond> q_imu_cam;
  std::optional<double> time_offset_s, time_offset_sigma_s;
  std::optional<Eigen::Vector3d> rotation_sigma_deg;
  double rotation_change_deg = 0, rotation_chi2 = 0, time_offset_z = 0;
  bool consistent = true;
};

}  // namespace camimu
