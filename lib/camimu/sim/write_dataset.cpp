// Writes imu.csv, trajectory.tum, truth.yaml and calibrate.yaml for a simulated dataset.
#include "camimu/sim/write_dataset.hpp"

#include <algorithm>
#include <filesystem>

#include "camimu/core/errors.hpp"
#include "camimu/sim/text_writer.hpp"

namespace camimu::sim {
namespace {

namespace fs = std::filesystem;
using detail::TextWriter;

// Floors so that a noise-free simulation still gives the calibrator finite weights.
constexpr double kMinRotationNoiseDeg = 0.01;
constexpr double kMinPositionNoiseM = 0.001;
constexpr double kMinGyroDensity = 1e-5;
constexpr double kMinAccelDensity = 1e-4;

void vec(TextWriter& w, const Eigen::VectorXd& v) {
  w.ch('[');
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    if (i) w.str(", ");
    w.yaml_num(v[i]);
  }
  w.ch(']');
}

void mat4(TextWriter& w, const Eigen::Matrix4d& T) {
  w.ch('[');
  for (int r = 0; r < 4; ++r) {
    if (r) w.str(", ");
    vec(w, T.row(r).transpose());
  }
  w.ch(']');
}

void write_imu(const SimDataset& d, const std::string& path) {
  TextWriter w(path);
  w.str(
      "#timestamp [ns],w_RS_S_x [rad s^-1],w_RS_S_y [rad s^-1],w_RS_S_z [rad s^-1],"
      "a_RS_S_x [m s^-2],a_RS_S_y [m s^-2],a_RS_S_z [m s^-2]\n");
  for (const auto& s : d.imu.samples) {
    w.integer(s.t_ns);
    for (int i = 0; i < 3; ++i) w.ch(',').num(s.gyro_radps[i]);
    for (int i = 0; i < 3; ++i) w.ch(',').num(s.accel_mps2[i]);
    w.ch('\n');
  }
  w.commit();
}

void write_trajectory(const SimDataset& d, const std::string& path) {
  TextWriter w(path);
  w.str(
      "# camimu simulate: T_world_cam (camera pose in the trajectory world frame), positions in trajectory\n"
      "# units (metric = scale * units), Hamilton quaternion. Columns: t[s] tx ty tz qx qy qz qw\n");
  for (const auto& p : d.trajectory.poses) {
    w.seconds_from_ns(p.t_ns);
    for (int i = 0; i < 3; ++i) w.ch(' ').num(p.p_world_cam[i]);
    const auto& q = p.q_world_cam;
    w.ch(' ').num(q.x()).ch(' ').num(q.y()).ch(' ').num(q.z()).ch(' ').num(q.w()).ch('\n');
  }
  w.commit();
}

void write_truth(const SimDataset& d, const SimConfig& c, const std::string& path) {
  const Truth& t = d.truth;
  Eigen::Matrix4d T_imu_cam = Eigen::Matrix4d::Identity();
  T_imu_cam.topLeftCorner<3, 3>() = t.q_imu_cam.toRotationMatrix();
  T_imu_cam.topRightCorner<3, 1>() = t.p_imu_cam_m;
  Eigen::Matrix4d T_cam_imu = Eigen::Matrix4d::Identity();
  T_cam_imu.topLeftCorner<3, 3>() = T_imu_cam.topLeftCorner<3, 3>().transpose();
  T_cam_imu.topRightCorner<3, 1>() = -T_cam_imu.topLeftCorner<3, 3>() * t.p_imu_cam_m;

  TextWriter w(path);
  w.str(
      "# camimu simulate: ground truth of this synthetic dataset, with calibration.yaml's keys.\n"
      "# T_a_b maps frame-b coordinates into frame a: p_imu = T_imu_cam * p_cam. Hamilton quaternions.\n"
      "# A camera pose stamped t_cam describes the IMU instant t_cam + clock_offset_s + time_offset_s\n"
      "# + clock_drift_ppm 1e-6 (t_cam - time_reference_s) (+ any camera.offset_steps of the config).\n"
      "# metric = scale * trajectory units. gravity_world_mps2 is gravity in the trajectory world frame.\n"
      "# gyro_bias_radps / accel_bias_mps2: the mean bias over the run (constant unless random walk).\n");
  w.str("status: ok\nT_imu_cam: ");
  mat4(w, T_imu_cam);
  w.str("\nT_cam_imu: ");
  mat4(w, T_cam_imu);
  w.str("\nq_imu_cam_xyzw: ");
  vec(w, t.q_imu_cam.coeffs());
  w.str("\np_imu_cam_m: ");
  vec(w, t.p_imu_cam_m);
  w.str("\ntime_offset_s: ").yaml_num(t.time_offset_s);
  w.str("\nclock_offset_s: ").yaml_num(t.clock_offset_s);
  w.str("\nclock_drift_ppm: ").yaml_num(t.clock_drift_ppm);
  w.str("\ntime_reference_s: ").yaml_num(1e-9 * static_cast<double>(t.time_reference_ns));
  w.str("\ngyro_bias_radps: ");
  vec(w, t.gyro_bias_radps);
  w.str("\naccel_bias_mps2: ");
  vec(w, t.accel_bias_mps2);
  w.str("\ngravity_world_mps2: ");
  vec(w, t.gravity_world_mps2);
  w.str("\nscale: ").yaml_num(t.scale);
  // measured = matrix * true + bias (calibration.yaml's imu_intrinsics convention).
  w.str("\nimu_intrinsics:");
  for (const auto& [key, M] : {std::pair<const char*, const Eigen::Matrix3d&>{"accel_matrix", c.imu.accel_matrix},
                               std::pair<const char*, const Eigen::Matrix3d&>{"gyro_matrix", c.imu.gyro_matrix}}) {
    w.str("\n  ").str(key).str(": [");
    for (int r = 0; r < 3; ++r) {
      if (r) w.str(", ");
      vec(w, Eigen::Vector3d(M.row(r).transpose()));
    }
    w.str("]");
  }
  w.str("\nsimulation:\n  preset: ").str(c.motion.preset);
  w.str("\n  seed: ").integer(static_cast<int64_t>(c.seed));
  w.str("\n  duration_s: ").yaml_num(c.duration_s);
  w.str("\n  imu_samples: ").integer(static_cast<int64_t>(d.imu.samples.size()));
  w.str("\n  imu_rate_hz: ").yaml_num(c.imu.rate_hz);
  w.str("\n  dropped_imu_samples: ").integer(static_cast<int64_t>(t.dropped_imu_samples));
  w.str("\n  poses: ").integer(static_cast<int64_t>(d.trajectory.poses.size()));
  w.str("\n  camera_rate_hz: ").yaml_num(c.camera.rate_hz);
  w.str("\n  dropped_frames: ").integer(static_cast<int64_t>(t.dropped_frames));
  w.str("\n  outlier_poses: ").integer(static_cast<int64_t>(t.outlier_indices.size()));
  w.str("\n  q_traj_world_xyzw: ");
  vec(w, t.q_traj_world.coeffs());
  w.str("\n  p_traj_world_m: ");
  vec(w, t.p_traj_world_m);
  w.str("\n  gravity_mps2: ").yaml_num(c.gravity_mps2);
  w.ch('\n');
  w.commit();
}

void write_calibrate_config(const SimConfig& c, const std::string& path) {
  TextWriter w(path);
  w.str(
      "# camimu simulate: run `camimu calibrate --config <this file> --output-dir DIR`.\n"
      "# Paths are relative to this file's folder. Noise values are the simulated ones, floored at\n"
      "# small positive values so a noise-free simulation still gives finite weights.\n");
  w.str("imu:\n  path: imu.csv\n  format: euroc\n  gyro_noise_density_radps_sqrthz: ")
      .yaml_num(std::max(c.imu.gyro_noise_density_radps_sqrthz, kMinGyroDensity));
  w.str("\n  accel_noise_density_mps2_sqrthz: ")
      .yaml_num(std::max(c.imu.accel_noise_density_mps2_sqrthz, kMinAccelDensity));
  w.str("\ntrajectory:\n  path: trajectory.tum\n  format: tum\n  rotation_noise_deg: ")
      .yaml_num(std::max(c.camera.rotation_noise_deg, kMinRotationNoiseDeg));
  w.str("\n  position_noise_m: ").yaml_num(std::max(c.camera.position_noise_m, kMinPositionNoiseM));
  w.str("\nscale: ").str(c.trajectory_world.scale == 1.0 ? "fixed" : "free").ch('\n');
  w.commit();
}

}  // namespace

void write_dataset(const SimDataset& d, const SimConfig& c, const std::string& out_dir) {
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec || !fs::is_directory(out_dir))
    throw InputError(out_dir, 0, "", "cannot create output directory" + (ec ? ": " + ec.message() : std::string()));
  const fs::path dir(out_dir);
  write_imu(d, (dir / kImuFile).string());
  write_trajectory(d, (dir / kTrajectoryFile).string());
  write_truth(d, c, (dir / kTruthFile).string());
  write_calibrate_config(c, (dir / kCalibrateConfigFile).string());
}

}  // namespace camimu::sim
