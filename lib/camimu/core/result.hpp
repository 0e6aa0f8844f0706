// Everything a calibration run produces, as one plain struct: filled by pipeline/, written by report/.
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "camimu/core/types.hpp"

namespace camimu {

struct ResidualStats {
  size_t count = 0;
  double rms = 0, mean = 0, median = 0, p95 = 0, max = 0;
};

// Statistics of residual norms (and per-axis rms) before (initial guess) and after the solve.
struct ResidualSummary {
  std::string unit;  // "deg", "m", "mps"
  ResidualStats before, after;
  Eigen::Vector3d rms_axis_before = Eigen::Vector3d::Zero();
  Eigen::Vector3d rms_axis_after = Eigen::Vector3d::Zero();
  size_t outliers = 0;  // whitened norm beyond the robust-loss scale at the solution
};

// One echoed option (CalibrationResult::options) with its type: a number, a flag or a word, so
// calibration.yaml and calibration.json write it as such.
struct OptionValue {
  enum class Kind { number, flag, text };
  static constexpr int kDigits = 6;  // significant digits a number is written with
  Kind kind = Kind::text;
  double number = 0;
  bool flag = false;
  std::string text;
  OptionValue() = default;
  OptionValue(double v) : kind(Kind::number), number(v) {}  // NOLINT: implicit on purpose
  OptionValue(bool v) : kind(Kind::flag), flag(v) {}        // NOLINT
  OptionValue(std::string v) : text(std::move(v)) {}        // NOLINT
  OptionValue(const char* v) : text(v) {}                   // NOLINT
  std::string to_string() const;                            // the value as written (numbers with kDigits digits)
};

struct InputSummary {
  std::string path;
  std::string format;
  size_t count = 0;
  double rate_hz = 0;
  double duration_s = 0;
  int64_t first_ns = 0, last_ns = 0;
  std::string sha256;                        // a split IMU: of its streams' hashes (imu_sha256, pipeline/calibrate.cpp)
  std::vector<StreamStats> streams;          // the IMU's file(s): timing per stream
  std::string pose_rotation, pose_position;  // the trajectory file's conventions as read (formats.hpp)
  std::string pose_frame;                    // trajectory.frame: camera | body | marker (empty: camera)
  TopicSource topic;                         // the recording's topic the series came from (empty topic: a text file)
};

// Per-parameter verdict of the observability analysis (docs/observability.md); verdict_name
// gives the word written to calibration.yaml and report.html.
enum class Verdict { observable, weak, unobservable, fixed, not_estimated };
const char* verdict_name(Verdict v);

// The group of a tangent parameter name: "rotation.x" rotation, "gyro_bias.y" gyro_bias,
// "time_offset_s" time_offset, "translation_m.z" translation, "accel_bias_mps2.x" accel_bias,
// "gravity.0" gravity, "log_scale" (or "scale") scale; anything else other.
enum class ParameterGroup {
  rotation,
  gyro_bias,
  time_offset,
  translation,
  accel_bias,
  gravity,
  scale,
  accel_scale,
  clock_drift,
  imu_matrix,  // accel_misalignment.* (the accelerometer correction's off-diagonal) and gyro_matrix.* (T_g)
  other
};
ParameterGroup parameter_group(const std::string& name);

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

// One row per camera interval, for residuals.csv and plots.
struct IntervalResidual {
  double t_s = 0;  // interval start, IMU clock, seconds since the first IMU sample
  Eigen::Vector3d rotation_before_deg = Eigen::Vector3d::Zero();
  Eigen::Vector3d rotation_after_deg = Eigen::Vector3d::Zero();
  bool outlier = false;
  // The rotation residual norm at which this interval is an outlier: the robust loss's scale
  // along the residual's direction, |r| loss_scale / |sqrt(information) r| (NaN when unknown).
  double rotation_threshold_deg = NAN;
  bool has_translation = false;
  Eigen::Vector3d velocity_after_mps = Eigen::Vector3d::Zero();
  Eigen::Vector3d position_after_m = Eigen::Vector3d::Zero();
};

// Angular-rate series for plots (report.html): one row per camera interval midpoint.
struct RateSeries {
  std::vector<double> t_s;                            // IMU clock, seconds since the first IMU sample
  std::vector<Eigen::Vector3d> gyro_radps;            // bias-corrected gyro, mean over the interval, IMU frame
  std::vector<Eigen::Vector3d> camera_radps;          // camera rate rotated into the IMU frame, after alignment
  std::vector<double> camera_norm_unaligned_radps;    // |camera rate| at the raw stamps (before alignment)
  std::vector<double> gyro_norm_at_raw_stamps_radps;  // |gyro| at the raw camera stamps (before alignment)
};

// The specific force the trajectory predicts against the accelerometer's, in the IMU frame, for
// report.html (pipeline/aligned_outputs.hpp): one row per pose used.
struct SpecificForceSeries {
  std::vector<double> t_s;                          // IMU clock, seconds since the first IMU sample
  std::vector<Eigen::Vector3d> trajectory_mps2;     // R_imu_world (a_world_imu - g_world), a from the scaled poses
  std::vector<Eigen::Vector3d> accelerometer_mps2;  // corrected (intrinsics, bias), same smoothing
  double smoothing_half_width_s = 0;                // of the second difference's hat window
};

// One pose of the aligned trajectory export (--export aligned-trajectory): the IMU's pose in the
// trajectory's world frame, metric, stamped on the IMU clock.
struct AlignedPose {
  double t_imu_s = 0;
  Eigen::Vector3d p_world_imu_m = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_world_imu = Eigen::Quaterniond::Identity();
};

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

// A run's verdict (docs/design.md §3): ok; degenerate (a requested parameter unobservable from the
// motion, solved with it held); failed (not converged, or the inputs disagree).
enum class Status { ok, degenerate, failed };
const char* status_name(Status s);  // as written out: "ok" | "degenerate" | "failed"

// What was solved (estimate:, --estimate) and whether the trajectory's scale was (scale:,
// --scale); the config holds them as CalibrateConfig::estimate_full and SolverOptions::free_scale.
enum class Estimate { full, rotation_only };
const char* estimate_name(Estimate e);  // as written out: "full" | "rotation-only"
enum class ScaleMode { fixed, free };
const char* scale_mode_name(ScaleMode m);  // as written out: "fixed" | "free"
// The clock drift (time_offset.drift, --clock-drift): estimated where the recording determines it
// (auto), always, or held at 0.
enum class DriftMode { automatic, estimate, fixed };
const char* drift_mode_name(DriftMode m);  // as written out and read: "auto" | "estimate" | "fixed"
std::optional<DriftMode> parse_drift_mode(const std::string& name);

struct CalibrationResult {
  Status status = Status::failed;
  Estimate estimate = Estimate::full;
  ScaleMode scale_mode = ScaleMode::fixed;

  Eigen::Quaterniond q_imu_cam = Eigen::Quaterniond::Identity();
  std::optional<Eigen::Vector3d> p_imu_cam_m;
  double time_offset_s = 0;
  double clock_offset_s = 0;
  // Clock drift (calib/offset_windows.hpp): t_imu = t_cam + clock_offset_s + time_offset_s +
  // clock_drift_ppm 1e-6 (t_cam - time_reference_s); 0 when held. time_reference_s: a camera
  // stamp on the trajectory file's clock, the middle of the calibrated span.
  double clock_drift_ppm = 0;
  double time_reference_s = 0;
  Eigen::Vector3d gyro_bias_radps = Eigen::Vector3d::Zero();
  std::optional<Eigen::Vector3d> accel_bias_mps2;
  std::optional<Eigen::Vector3d> gravity_world_mps2;
  double scale = 1.0;
  std::optional<double> gravity_norm_linear_init_mps2;  // |g| from the linear init (data check)

  // IMU intrinsics (calibration.yaml imu_intrinsics): measured = M true + bias for each sensor,
  // M = diag(1 / t_a) with t_a the correction step 2 estimates (a_true = diag(t_a) a_meas - b).
  struct ImuIntrinsics {
    std::string mode = "none";   // none | scale | auto (what was asked)
    std::string model = "none";  // none | scale (what was estimated)
    std::array<bool, 3> accel_scale_estimated = {false, false, false};
    Eigen::Vector3d accel_scale_correction = Eigen::Vector3d::Ones();  // t_a
    std::optional<Eigen::Vector3d> accel_scale_correction_sigma;       // per estimated axis, else 0
    double accel_bias_prior_sigma_mps2 = 0;  // prior on the accelerometer bias while estimated (0: none)
    std::string note;                        // what auto decided and why
    bool note_warns = false;                 // the note is also a run warning (pipeline/calibrate.cpp)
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
  } imu_intrinsics;

  struct Sigma {
    std::optional<Eigen::Vector3d> rotation_deg, translation_m, gyro_bias_radps, accel_bias_mps2;
    std::optional<Eigen::Vector3d> accel_scale;         // of t_a; 0 on the held axes
    std::optional<Eigen::Vector3d> accel_misalignment;  // of m; 0 on the held entries
    std::optional<Eigen::Matrix3d> gyro_correction;     // of T_g's entries; 0 where held
    std::optional<double> time_offset_s, scale, gravity_direction_deg;
    std::optional<double> clock_drift_ppm;  // when the drift was estimated
    double variance_factor = 1.0;           // chi2 / dof inflation applied (>= 1)
    // Per parameter, the integrated autocorrelation time of its score (calib/residual_correlation.hpp);
    // each sigma above is already multiplied by sqrt(tau).
    std::map<std::string, double> correlation_time;
  } sigma;

  ResidualSummary rotation_residuals;
  std::optional<ResidualSummary> velocity_residuals;
  std::optional<ResidualSummary> position_residuals;
  std::vector<IntervalResidual> interval_residuals;
  RateSeries rates;
  SpecificForceSeries specific_force;           // empty for a rotation-only run
  std::vector<AlignedPose> aligned_trajectory;  // filled only when that export is requested

  ObservabilityReport observability;

  struct TimeAlignmentInfo {
    double coarse_time_offset_s = 0;
    double peak_correlation = 0;
    double second_peak_correlation = 0;
    bool weak_peak = false;
    double search_window_s = 0;                           // the local passes' +- window
    std::string search;                                   // whole_overlap | window (sync/time_alignment.hpp)
    std::array<double, 2> searched_range_s = {NAN, NAN};  // total shifts of the whole-span search
    double peak_half_width_s = 0;                         // the coarse peak's lobe, half width
    double agreeing_shift_outside_window_s = NAN;         // sync/time_alignment.hpp
    struct Candidate {
      double total_offset_s = 0, correlation = 0, rotation_misfit = NAN;
      bool chosen = false;
    };
    std::vector<Candidate> candidates;  // whole-span peaks, best correlation first
    // The offset over windows along the recording and the line through them (issue 28).
    struct Window {
      double t_s = 0, offset_s = 0, sigma_s = 0;  // t_s: middle camera stamp, the file's clock
    };
    std::vector<Window> windows;
    // The step the windows' test found (warned), else step_found false: its camera stamp (the
    // file's clock) and size.
    bool step_found = false;
    double step_t_s = 0, step_s = 0;
    DriftMode drift_mode = DriftMode::automatic;
    double drift_estimate_ppm = NAN, drift_sigma_ppm = NAN;  // of the line through the windows
    bool drift_applied = false;  // the drift was estimated in the solve (pipeline/clock_drift.hpp)
    std::string drift_note;      // the solver's decision, then the windows' line
    std::vector<double> curve_offsets_s, curve_correlation;
    size_t rejected_poses = 0;              // glitch poses left out (sync/pose_noise.hpp)
    std::vector<double> rejected_pose_t_s;  // their stamps, seconds after the first pose
    double pose_rotation_noise_deg = 0;     // per axis, estimated from the trajectory itself
    double pose_position_noise = 0;         // per axis, trajectory units
    // Step 1's offset scan (calib/offset_scan.hpp): its minimum and grid; width 0 = not run.
    double scan_time_offset_s = 0, scan_half_width_s = 0, scan_step_s = 0;
  } alignment;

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
    Step2Fit fit;  // the rows' residuals against the inputs' own noise (calib/step2_fit.hpp)
  } step2;

  // Step 1 alone (gyro and camera rotations), against which the final solve is checked.
  struct GyroOnly {
    std::optional<Eigen::Quaterniond> q_imu_cam;
    std::optional<double> time_offset_s, time_offset_sigma_s;
    std::optional<Eigen::Vector3d> rotation_sigma_deg;
    double rotation_change_deg = 0, rotation_chi2 = 0, time_offset_z = 0;
    bool consistent = true;
  } gyro_only;

  RotationAgreement acceptance;  // the acceptance test (analysis/rotation_agreement.hpp)

  struct SolverInfo {
    int iterations = 0;
    int relinearisations = 0;
    bool converged = false;
    std::string termination;
    double time_s = 0;
    std::vector<std::pair<std::string, double>> stage_times_s;  // in pipeline order
    bool timings_recorded = true;  // false: writers leave the timings out (byte-identical outputs)
    size_t intervals_used = 0, intervals_dropped_gap = 0, intervals_dropped_span = 0;
  } solver;

  InputSummary imu, trajectory;
  std::map<std::string, OptionValue> options;  // echo of the effective options
  std::vector<std::string> warnings;
};

// The frame the result is of, as T_imu_<frame> names it: "cam" for a camera's poses (the default),
// "body" or "marker" for trajectory.frame body | marker. The output keys keep "cam" (docs/config.md).
std::string result_frame(const CalibrationResult& r);

}  // namespace camimu
