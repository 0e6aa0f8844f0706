// Camera trajectory: body pose at the shifted IMU instant times T_imu_cam, expressed in the
// trajectory world frame and divided by scale, plus pose noise, outliers and dropped frames.
#include <algorithm>
#include <cmath>

#include "camimu/core/units.hpp"
#include "camimu/lie/so3.hpp"
#include "camimu/sim/body_state.hpp"
#include "camimu/sim/generate.hpp"

namespace camimu::sim {

int64_t clock_offset_ns(const SimConfig& c) {
  return static_cast<int64_t>(std::llround(c.camera.clock_offset_s * 1e9));
}

namespace {
// The camera frames: the first stamp and their count (see generate_trajectory). The margin also
// covers the drift's and the steps' largest shift, so every frame stays inside IMU time.
struct CameraFrames {
  int64_t start_ns = 0, count = 0;
  double margin_s = 0.0;
};

CameraFrames camera_frames(const SimConfig& c) {
  const auto& cc = c.camera;
  double steps_s = 0.0;
  for (const auto& s : cc.offset_steps) steps_s += std::abs(s.step_s);
  CameraFrames f;
  f.margin_s = std::max(
      cc.margin_s, std::abs(cc.time_offset_s) + 0.1 + steps_s + std::abs(cc.clock_drift_ppm) * 1e-6 * c.duration_s);
  const int64_t margin_ns = static_cast<int64_t>(std::llround(f.margin_s * 1e9));
  f.count = static_cast<int64_t>(std::floor((c.duration_s - 2.0 * f.margin_s) * cc.rate_hz + 1e-9)) + 1;
  f.start_ns =
      c.imu.start_ns + margin_ns - clock_offset_ns(c) - static_cast<int64_t>(std::llround(cc.time_offset_s * 1e9));
  return f;
}
}  // namespace

int64_t camera_reference_stamp_ns(const SimConfig& c) {
  const CameraFrames f = camera_frames(c);
  return f.start_ns +
         static_cast<int64_t>(std::llround(0.5 * static_cast<double>(f.count - 1) * 1e9 / c.camera.rate_hz));
}

// A camera stamp t_cam describes the IMU instant t_cam + clock_offset + time_offset + drift (t_cam
// - t_ref) + the offset steps whose IMU time has passed.
double imu_time_of_camera_stamp_s(const SimConfig& c, int64_t t_cam_ns) {
  const int64_t imu_clock_ns = t_cam_ns + clock_offset_ns(c);
  double t = static_cast<double>(imu_clock_ns - c.imu.start_ns) * 1e-9 + c.camera.time_offset_s;
  if (c.camera.clock_drift_ppm != 0.0)
    t += c.camera.clock_drift_ppm * 1e-6 * 1e-9 * static_cast<double>(t_cam_ns - camera_reference_stamp_ns(c));
  const double nominal = t;
  for (const auto& s : c.camera.offset_steps)
    if (nominal >= s.at_s) t += s.step_s;
  return t;
}

namespace detail {
namespace {

Eigen::Vector3d random_unit(std::mt19937_64& rng, std::normal_distribution<double>& n01) {
  Eigen::Vector3d v = normal3(rng, n01);
  while (v.norm() < 1e-9) v = normal3(rng, n01);
  return v.normalized();
}
}  // namespace

// Frames are spaced uniformly on the camera clock:
//   t_cam_k = imu.start_ns + margin_ns - clock_offset_ns - round(time_offset_s * 1e9) + round(k * 1e9 / rate)
// so the IMU instants they describe cover [IMU start + margin, IMU end - margin].
//   T_world_cam = T_world_imu(t_imu) * T_imu_cam
//   R_traj_cam  = R_traj_world R_world_cam Exp(n_r),  n_r ~ N(0, sigma_r^2 I)
//   p_traj_cam  = (R_traj_world p_world_cam + p_traj_world_m + n_p) / scale,  n_p ~ N(0, sigma_p^2 I)
Trajectory generate_trajectory(const SimConfig& c, Truth& truth) {
  const auto& cc = c.camera;
  const CameraFrames cf = camera_frames(c);
  const int64_t frames = cf.count;
  const int64_t cam_start_ns = cf.start_ns;

  const Eigen::Matrix3d R_traj_world = lie::exp(c.trajectory_world.rotation_rad);
  const Eigen::Vector3d& p_traj_world_m = c.trajectory_world.p_traj_world_m;
  const double scale = c.trajectory_world.scale;
  const double sigma_r_rad = cc.rotation_noise_deg * kDegToRad;

  std::mt19937_64 noise_rng = make_rng(c.seed, Stream::pose_noise);
  std::mt19937_64 outlier_rng = make_rng(c.seed, Stream::outliers);
  std::mt19937_64 drop_rng = make_rng(c.seed, Stream::drops);
  std::normal_distribution<double> n01(0.0, 1.0), o01(0.0, 1.0);
  std::uniform_real_distribution<double> u01(0.0, 1.0), ou01(0.0, 1.0);

  // The position noise: white, or first-order Gauss-Markov of the same sigma (the same draws).
  const double rho = cc.position_noise_correlation_s > 0 ? std::exp(-1.0 / (cc.rate_hz * cc.position_noise_correlation_s)) : 0.0;
  Eigen::Vector3d position_noise = Eigen::Vector3d::Zero();
  bool first_noise = true;

  Trajectory out;
  out.path = "simulated";
  out.poses.reserve(static_cast<size_t>(frames));
  size_t dropped = 0;
  for (int64_t k = 0; k < frames; ++k) {
    const int64_t t_cam_ns =
        cam_start_ns + static_cast<int64_t>(std::llround(static_cast<double>(k) * 1e9 / cc.rate_hz));
    const BodyState s = body_state(c, imu_time_of_camera_stamp_s(c, t_cam_ns));
    const Eigen::Matrix3d R_world_cam = s.R_world_imu * cc.R_imu_cam;
    const Eigen::Vector3d p_world_cam_m = s.R_world_imu * cc.p_imu_cam_m + s.p_world_imu_m;

    Eigen::Matrix3d R_traj_cam = R_traj_world * R_world_cam * lie::exp(sigma_r_rad * normal3(noise_rng, n01));
    const Eigen::Vector3d w = cc.position_noise_m * normal3(noise_rng, n01);
    position_noise = first_noise ? w : Eigen::Vector3d(rho * position_noise + std::sqrt(1.0 - rho * rho) * w);
    first_noise = false;
    Eigen::Vector3d p_traj_cam_m = R_traj_world * p_world_cam_m + p_traj_world_m + position_noise;

    const bool outlier = u01(outlier_rng) < cc.outlier_fraction;
    const Eigen::Vector3d jump_axis = random_unit(outlier_rng, o01);
    const Eigen::Vector3d jump_dir = random_unit(outlier_rng, o01);
    const bool drop = ou01(drop_rng) < cc.drop_fraction;
    if (drop) {
      ++dropped;
      continue;
    }
    if (outlier) {
      R_traj_cam = R_traj_cam * lie::exp(cc.outlier_rotation_deg * kDegToRad * jump_axis);
      p_traj_cam_m += cc.outlier_position_m * jump_dir;
      truth.outlier_indices.push_back(out.poses.size());
    }
    StampedPose pose;
    pose.t_ns = t_cam_ns;
    pose.q_world_cam = Eigen::Quaterniond(R_traj_cam).normalized();
    pose.p_world_cam = p_traj_cam_m / scale;
    out.poses.push_back(pose);
  }

  truth.q_imu_cam = Eigen::Quaterniond(cc.R_imu_cam).normalized();
  truth.p_imu_cam_m = cc.p_imu_cam_m;
  truth.time_offset_s = cc.time_offset_s;
  truth.clock_offset_s = static_cast<double>(clock_offset_ns(c)) * 1e-9;
  truth.clock_drift_ppm = cc.clock_drift_ppm;
  truth.time_reference_ns = camera_reference_stamp_ns(c);
  truth.gravity_world_mps2 = R_traj_world * gravity_world_mps2(c);
  truth.scale = scale;
  truth.q_traj_world = Eigen::Quaterniond(R_traj_world).normalized();
  truth.p_traj_world_m = p_traj_world_m;
  truth.dropped_frames = dropped;
  return out;
}

}  // namespace detail
}  // namespace camimu::sim
