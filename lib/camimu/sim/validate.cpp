// Range checks of a SimConfig, before any sample is generated.
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <string>

#include "camimu/core/errors.hpp"
#include "camimu/sim/sim_config.hpp"

namespace camimu::sim {
namespace {
void require(bool ok, const std::string& source, const std::string& field, const std::string& message) {
  if (!ok) throw InputError(source, 0, field, message);
}
bool finite(const Eigen::Vector3d& v) { return v.allFinite(); }
}  // namespace

void validate(const SimConfig& c, const std::string& src) {
  require(std::isfinite(c.duration_s) && c.duration_s > 0.0, src, "duration_s", "must be > 0");
  require(std::isfinite(c.gravity_mps2) && c.gravity_mps2 > 0.0, src, "gravity_mps2", "must be > 0");
  require(std::isfinite(c.imu.rate_hz) && c.imu.rate_hz > 0.0 && c.imu.rate_hz <= 1e6, src, "imu.rate_hz",
          "must be in (0, 1e6]");
  require(std::isfinite(c.camera.rate_hz) && c.camera.rate_hz > 0.0 && c.camera.rate_hz <= 10.0 * c.imu.rate_hz, src,
          "camera.rate_hz", "must be in (0, 10 x imu.rate_hz] (motion capture may run faster than the IMU)");
  require(c.imu.gyro_noise_density_radps_sqrthz >= 0.0, src, "imu.gyro_noise_density_radps_sqrthz", "must be >= 0");
  require(c.imu.accel_noise_density_mps2_sqrthz >= 0.0, src, "imu.accel_noise_density_mps2_sqrthz", "must be >= 0");
  require(c.imu.gyro_random_walk_radps2_sqrthz >= 0.0, src, "imu.gyro_random_walk_radps2_sqrthz", "must be >= 0");
  require(c.imu.accel_random_walk_mps3_sqrthz >= 0.0, src, "imu.accel_random_walk_mps3_sqrthz", "must be >= 0");
  require(c.imu.gyro_saturation_radps >= 0.0, src, "imu.gyro_saturation_radps", "must be >= 0 (0 = off)");
  require(c.imu.accel_saturation_mps2 >= 0.0, src, "imu.accel_saturation_mps2", "must be >= 0 (0 = off)");
  require(finite(c.imu.gyro_bias_radps), src, "imu.gyro_bias_radps", "must be finite");
  require(finite(c.imu.accel_bias_mps2), src, "imu.accel_bias_mps2", "must be finite");
  // IMU intrinsics: within 20 % of identity (consumer IMUs: a few % scale, < 1 deg misalignment);
  // anything further is a unit or axis error, not an intrinsic.
  for (const auto& [M, key] : {std::pair<const Eigen::Matrix3d&, const char*>{c.imu.gyro_matrix, "imu.gyro_matrix"},
                               std::pair<const Eigen::Matrix3d&, const char*>{c.imu.accel_matrix, "imu.accel_matrix"}})
    require(M.allFinite() && (M - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() <= 0.2, src, key,
            "must be finite and within 0.2 of identity in every entry");
  for (const auto& g : c.imu.gaps) {
    require(g.start_s >= 0.0 && g.duration_s > 0.0 && g.start_s + g.duration_s <= c.duration_s, src, "imu.gaps",
            "each gap needs start_s >= 0, duration_s > 0 and to end within duration_s");
  }
  const double rot_err = (c.camera.R_imu_cam.transpose() * c.camera.R_imu_cam - Eigen::Matrix3d::Identity()).norm();
  require(rot_err < 1e-6 && c.camera.R_imu_cam.determinant() > 0.0, src, "camera.T_imu_cam",
          "rotation block is not a rotation matrix (|R^T R - I| = " + std::to_string(rot_err) + ")");
  require(finite(c.camera.p_imu_cam_m), src, "camera.T_imu_cam", "translation must be finite");
  require(std::isfinite(c.camera.time_offset_s) && std::abs(c.camera.time_offset_s) < 10.0, src, "camera.time_offset_s",
          "must be finite and below 10 s in magnitude (use clock_offset_s for clock bases)");
  require(std::isfinite(c.camera.clock_offset_s) && std::abs(c.camera.clock_offset_s) < 4e9, src,
          "camera.clock_offset_s", "must be finite and below 4e9 s in magnitude");
  require(c.camera.margin_s >= 0.0, src, "camera.margin_s", "must be >= 0");
  require(c.camera.rotation_noise_deg >= 0.0, src, "camera.rotation_noise_deg", "must be >= 0");
  require(c.camera.position_noise_m >= 0.0, src, "camera.position_noise_m", "must be >= 0");
  require(c.camera.position_noise_correlation_s >= 0.0, src, "camera.position_noise_correlation_s", "must be >= 0");
  require(c.camera.outlier_fraction >= 0.0 && c.camera.outlier_fraction < 1.0, src, "camera.outlier_fraction",
          "must be in [0, 1)");
  require(c.camera.drop_fraction >= 0.0 && c.camera.drop_fraction < 1.0, src, "camera.drop_fraction",
          "must be in [0, 1)");
  require(std::isfinite(c.camera.clock_drift_ppm) && std::abs(c.camera.clock_drift_ppm) < 1e4, src,
          "camera.clock_drift_ppm", "must be finite and below 10000 ppm in magnitude");
  double steps_s = 0.0;
  for (const auto& s : c.camera.offset_steps) {
    require(std::isfinite(s.at_s) && std::isfinite(s.step_s) && std::abs(s.step_s) < 1.0, src, "camera.offset_steps",
            "at_s and step_s must be finite, |step_s| below 1 s");
    steps_s += std::abs(s.step_s);
  }
  const double margin_s = std::max(c.camera.margin_s, std::abs(c.camera.time_offset_s) + 0.1 + steps_s +
                                                          std::abs(c.camera.clock_drift_ppm) * 1e-6 * c.duration_s);
  require(c.duration_s > 2.0 * margin_s + 1.0 / c.camera.rate_hz, src, "duration_s",
          "too short for the camera margin (" + std::to_string(margin_s) + " s on each side)");
  require(std::isfinite(c.trajectory_world.scale) && c.trajectory_world.scale > 0.0, src, "trajectory_world.scale",
          "must be > 0");
  require(finite(c.trajectory_world.rotation_rad), src, "trajectory_world.rotation_rad", "must be finite");
  require(finite(c.trajectory_world.p_traj_world_m), src, "trajectory_world.p_traj_world_m", "must be finite");
  for (const auto& t : c.motion.rotation_terms_rad)
    require(finite(t.amplitude) && std::isfinite(t.frequency_hz) && t.frequency_hz >= 0.0, src, "motion.rotation_terms",
            "amplitude and frequency_hz >= 0 must be finite");
  for (const auto& t : c.motion.position_terms_m)
    require(finite(t.amplitude) && std::isfinite(t.frequency_hz) && t.frequency_hz >= 0.0, src, "motion.position_terms",
            "amplitude and frequency_hz >= 0 must be finite");
}

}  // namespace camimu::sim
