// Everything a calibration run produces, as one plain struct: each stage's own outputs (core's
// shared types, calib/step2_outputs.hpp, analysis/analysis_report.hpp) aggregated by pipeline/,
// judged by analysis/, written by report/.
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "camimu/analysis/analysis_report.hpp"
#include "camimu/calib/step2_outputs.hpp"
#include "camimu/core/result.hpp"

namespace camimu {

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

  ImuIntrinsics imu_intrinsics;  // calib/step2_outputs.hpp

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

  Step2Info step2;     // step 2's rows, their fit and the length check (calib/step2_outputs.hpp)
  GyroOnly gyro_only;  // step 1 alone against the final solve (analysis/gyro_only_check.hpp)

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

// The frame the result is of, as T_imu_<frame> names it: "cam" for a camera's poses (the default),
// "body" or "marker" for trajectory.frame body | marker. The output keys keep "cam" (docs/config.md).
std::string result_frame(const CalibrationResult& r);

}  // namespace camimu
