// Configuration of a synthetic camera-IMU dataset (camimu simulate).
//
// Motion model (world = gravity-aligned, z up, gravity = [0, 0, -gravity_mps2]):
//   phi(t)           = rotation_offset_rad + rotation_rate_radps * t + sum_k A_k sin(2 pi f_k t + ph_k)
//   R_world_imu(t)   = Exp(phi(t))
//   p_world_imu_m(t) = position_offset_m + sum_k B_k sin(2 pi g_k t + ps_k)
// with t in seconds since the first IMU sample. Presets are named fillings of these fields.
#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

namespace camimu::sim {

// amplitude * sin(2 pi frequency_hz t + phase_rad): a vector oscillating along `amplitude`.
// Units of amplitude: rad for rotation terms, m for position terms.
struct Sinusoid {
  Eigen::Vector3d amplitude = Eigen::Vector3d::Zero();
  double frequency_hz = 0.0;
  double phase_rad = 0.0;
};

struct MotionConfig {
  std::string preset = "full";  // full | planar | yaw-only | single-axis | constant-rate | still
  // single-axis only: rotation axis in the body frame (= world frame, since phi stays parallel
  // to it). Every rotation term, the offset and the rate are re-aimed along it (their norms kept).
  Eigen::Vector3d axis = Eigen::Vector3d(1.0, 0.0, 1.0).normalized();
  Eigen::Vector3d rotation_offset_rad = Eigen::Vector3d::Zero();
  Eigen::Vector3d rotation_rate_radps = Eigen::Vector3d::Zero();  // constant-rate: phi = w t
  std::vector<Sinusoid> rotation_terms_rad;
  Eigen::Vector3d position_offset_m = Eigen::Vector3d::Zero();
  std::vector<Sinusoid> position_terms_m;
};

// A span of IMU samples to drop, seconds after the first IMU sample.
struct ImuGapSpec {
  double start_s = 0.0;
  double duration_s = 0.0;
};

struct ImuSimConfig {
  double rate_hz = 200.0;
  int64_t start_ns = 1'400'000'000'000'000'000;  // epoch-like first IMU stamp
  // White noise densities (continuous); discrete sigma = density * sqrt(rate_hz).
  double gyro_noise_density_radps_sqrthz = 1.6968e-4;  // EuRoC ADIS16448 values
  double accel_noise_density_mps2_sqrthz = 2.0e-3;
  // Bias random walk densities; per step the bias moves by density * sqrt(dt) * N(0, 1).
  double gyro_random_walk_radps2_sqrthz = 0.0;
  double accel_random_walk_mps3_sqrthz = 0.0;
  Eigen::Vector3d gyro_bias_radps = Eigen::Vector3d(0.0012, -0.0021, 0.0008);
  Eigen::Vector3d accel_bias_mps2 = Eigen::Vector3d(0.02, -0.015, 0.03);
  // IMU intrinsics: measured = M * true + bias + noise (M = diag(scale) (I + misalignment), the
  // Kalibr scale-misalignment convention; identity = a calibrated IMU).
  Eigen::Matrix3d gyro_matrix = Eigen::Matrix3d::Identity();
  Eigen::Matrix3d accel_matrix = Eigen::Matrix3d::Identity();
  double gyro_saturation_radps = 0.0;  // per-axis clip; 0 = off
  double accel_saturation_mps2 = 0.0;  // per-axis clip; 0 = off
  std::vector<ImuGapSpec> gaps;
};

// A step in the time offset (dropped frames, a clock reset): from IMU time at_s (seconds after
// the first IMU sample) on, the offset is step_s larger.
struct OffsetStepSpec {
  double at_s = 0.0;
  double step_s = 0.0;
};

struct CameraSimConfig {
  double rate_hz = 20.0;
  // The camera covers [IMU start + margin, IMU end - margin] on the IMU clock; the margin is
  // raised to |time_offset_s| + 0.1 s when smaller, so shifted poses stay inside IMU time.
  double margin_s = 0.5;
  // Truth extrinsic T_imu_cam (default: EuRoC cam0 T_BS).
  Eigen::Matrix3d R_imu_cam = (Eigen::Matrix3d() << 0.0148655429818, -0.999880929698, 0.00414029679422, 0.999557249008,
                               0.0149672133247, 0.025715529948, -0.0257744366974, 0.00375618835797, 0.999660727178)
                                  .finished();
  Eigen::Vector3d p_imu_cam_m = Eigen::Vector3d(-0.0216401454975, -0.064676986768, 0.00981073058949);
  // A pose stamped t_cam describes the IMU instant t_cam + clock_offset_s + time_offset_s.
  double time_offset_s = 0.0;
  double clock_offset_s = 0.0;  // coarse clock-base shift, rounded to whole ns
  // Clocks that drift: t_imu = t_cam + clock_offset_s + time_offset_s + clock_drift_ppm 1e-6
  // (t_cam - t_ref) + the steps so far, t_ref the stamp of the middle camera frame.
  double clock_drift_ppm = 0.0;
  std::vector<OffsetStepSpec> offset_steps;
  double rotation_noise_deg = 0.02;  // per-axis sigma of the right-multiplied Exp(noise)
  double position_noise_m = 0.001;   // per-axis sigma, metric, added before the scale division
  // Correlation time of the position noise: 0 white; > 0 a first-order Gauss-Markov process
  // n_k = rho n_(k-1) + sqrt(1 - rho^2) sigma w_k, rho = exp(-dt / tau), of the same sigma
  // (structure from motion: errors that follow the frames for a while).
  double position_noise_correlation_s = 0.0;
  double outlier_fraction = 0.0;     // fraction of poses with a jump
  double outlier_rotation_deg = 10.0;
  double outlier_position_m = 0.5;
  double drop_fraction = 0.0;  // fraction of frames dropped at random
};

// The trajectory's own world frame: p_traj_units = (R_traj_world p_world_m + p_traj_world_m) / scale.
struct TrajectoryWorldConfig {
  Eigen::Vector3d rotation_rad = Eigen::Vector3d::Zero();  // R_traj_world = Exp(rotation_rad)
  Eigen::Vector3d p_traj_world_m = Eigen::Vector3d::Zero();
  double scale = 1.0;  // metric = scale * trajectory units
};

struct SimConfig {
  uint64_t seed = 1;
  double duration_s = 60.0;
  double gravity_mps2 = 9.81;
  MotionConfig motion;
  ImuSimConfig imu;
  CameraSimConfig camera;
  TrajectoryWorldConfig trajectory_world;
};

// Names accepted by preset(), in a fixed order.
const std::vector<std::string>& preset_names();

// A complete config for a named preset; throws camimu::UsageError on an unknown name.
SimConfig preset(const std::string& name);

// single-axis: re-aim the rotation offset, rate and terms along motion.axis (norms kept).
void align_rotation_to_axis(MotionConfig& motion);

// Checks ranges; throws camimu::InputError(source, 0, field, message).
void validate(const SimConfig& config, const std::string& source = "sim config");

// Reads a simulate config. Starts from preset(preset_override or the file's `preset:`), then
// applies every key in the file. Unknown keys -> InputError(path, line, key, "unknown key");
// missing required keys (duration_s, preset unless overridden) are reported together.
SimConfig load_sim_config(const std::string& yaml_path);
SimConfig load_sim_config(const std::string& yaml_path, const std::string& preset_override);

}  // namespace camimu::sim
