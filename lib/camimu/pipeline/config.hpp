// Calibrate configuration: every input path, format option and solver option in one struct,
// loaded from YAML (unknown keys are errors naming file:line) and overridden by the CLI.
// The YAML schema is documented in docs/config.md and configs/calibrate_example.yaml.
#pragma once
#include <yaml-cpp/yaml.h>

#include <optional>
#include <string>
#include <vector>

#include "camimu/analysis/observability_options.hpp"
#include "camimu/calib/solver_options.hpp"
#include "camimu/analysis/calibration_result.hpp"
#include "camimu/io/formats.hpp"
#include "camimu/sync/time_alignment.hpp"

namespace camimu {

// Quality gates (exit code 4 when one fails).
struct QualityGates {
  std::optional<double> max_rotation_residual_deg;  // rms after
  std::optional<double> max_sigma_rotation_deg;     // largest axis
  std::optional<double> max_sigma_time_offset_s;
  std::optional<double> max_sigma_translation_m;
  // Expectation of the result.
  std::optional<Eigen::Matrix4d> expect_T_imu_cam;
  std::optional<double> expect_time_offset_s;
  double tolerance_deg = 0.1, tolerance_m = 0.01, tolerance_s = 0.002;
};

struct CalibrateConfig {
  std::string source = "command line";  // the config file, for messages
  std::string imu_path, trajectory_path, output_dir;
  // A split IMU (io/imu_streams.hpp): both set instead of imu_path.
  std::string gyro_path, accel_path;
  std::string imu_format_name = "euroc", trajectory_format_name = "tum";
  ImuFormat imu_format;
  TrajectoryFormat trajectory_format;
  bool estimate_full = true;  // false: rotation-only (step 1 alone)
  SolverOptions solver;
  TimeAlignmentOptions alignment;
  ObservabilityThresholds observability;
  QualityGates gates;
  std::vector<std::string> exports;
  bool report = true;
  bool residuals_csv = true;
  std::optional<bool> timings;  // outputs.timings; unset: calibrate records them, batch does not
  bool allow_degenerate = false;
  // time_offset.drift (--clock-drift): auto estimates the drift when the windows determine it and
  // it matters, estimate always, fixed never (held at 0).
  DriftMode clock_drift = DriftMode::automatic;
  // imu.intrinsics / --imu-intrinsics: none | scale | auto (the default: estimate the per-axis
  // accelerometer scale where the motion determines it, hold the rest at identity).
  std::string imu_intrinsics = "auto";
  // On a refusal, rank the other readings of the files (pipeline/readings.hpp) to name the one
  // that fits. Off inside that ranking's own calibrations. Not a config key.
  bool diagnose_readings = true;
  // imu.accel_noise_density_mps2_sqrthz / --accel-noise-density given: step 2's fit
  // (calib/step2_fit.hpp) uses it where it is above the density estimated from the accelerometer.
  bool accel_noise_density_given = false;
};

// Applies one YAML map (a config file, or a batch job's overrides) onto `config`. Relative
// paths resolve against `base_dir`. Throws InputError(source, line, key, ...) on unknown keys,
// wrong types or bad values.
void apply_config_yaml(const YAML::Node& node, const std::string& source, const std::string& base_dir,
                       CalibrateConfig& config);

// Loads a config file onto the defaults.
CalibrateConfig load_calibrate_config(const std::string& path);

// Checks that the required settings are present; reports every missing one together.
void validate_calibrate_config(const CalibrateConfig& config, bool need_output_dir = true);

// Named formats: euroc | kalibr | generic (IMU); tum | euroc-csv | generic (trajectory).
void set_imu_format(const std::string& name, CalibrateConfig& config, const std::string& source = "", size_t line = 0);
void set_trajectory_format(const std::string& name, CalibrateConfig& config, const std::string& source = "",
                           size_t line = 0);

// Pose conventions (io/formats.hpp): poses T_world_cam | T_cam_world sets both parts; rotation
// R_world_cam | R_cam_world; position p_world_cam (camera_centre) | p_cam_world (t_cam_world).
void set_pose_convention(const std::string& value, TrajectoryFormat& format, const std::string& source = "",
                         size_t line = 0);
void set_pose_rotation(const std::string& value, TrajectoryFormat& format, const std::string& source = "",
                       size_t line = 0);
void set_pose_position(const std::string& value, TrajectoryFormat& format, const std::string& source = "",
                       size_t line = 0);
// What the poses are of (formats.hpp PoseFrame): camera | body | marker.
void set_pose_frame(const std::string& value, TrajectoryFormat& format, const std::string& source = "",
                    size_t line = 0);

// Values of the input keys as a config file or a flag writes them (time_unit s|ms|us|ns;
// delimiter: one character, tab or space; gyro unit radps|degps; accelerometer unit mps2|g).
// InputError(source, line, key, ...) naming the values allowed otherwise.
TimeUnit time_unit_value(const std::string& value, const std::string& source, size_t line, const std::string& key);
char delimiter_value(const std::string& value, const std::string& source, size_t line, const std::string& key);
GyroUnit gyro_unit_value(const std::string& value, const std::string& source, size_t line, const std::string& key);
AccelUnit accel_unit_value(const std::string& value, const std::string& source, size_t line, const std::string& key);

// Stamps of a recording's messages (io/formats.hpp StampSource): header | receive.
void set_stamp_source(const std::string& value, TopicSelection& topic, const std::string& source = "", size_t line = 0);

}  // namespace camimu
