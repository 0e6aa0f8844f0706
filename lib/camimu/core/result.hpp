// The result types every layer shares: residual statistics, echoed options, input summaries,
// parameter groups, the per-interval rows and series, and the run's status and modes. What one
// layer produces is that layer's (calib/step2_outputs.hpp, analysis/observability_report.hpp);
// analysis/calibration_result.hpp aggregates them.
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

}  // namespace camimu
