// Helpers shared by the end-to-end tests (tests/pipeline, tests/app): accuracy metrics between an
// estimate and its truth, a config whose solver noise matches a simulation, and small process and
// file utilities for running the built camimu binary.
#pragma once
#include <sys/wait.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include "camimu/analysis/calibration_result.hpp"
#include "camimu/core/log.hpp"
#include "camimu/lie/so3.hpp"
#include "camimu/pipeline/config.hpp"
#include "camimu/sim/sim_config.hpp"
#include "support/paths.hpp"

namespace camimu::test {

constexpr double kRadToDeg = 180.0 / M_PI;

// EuRoC cam0 T_BS (= camimu's T_imu_cam).
inline Eigen::Matrix3d euroc_R_imu_cam0() {
  return (Eigen::Matrix3d() << 0.0148655429818, -0.999880929698, 0.00414029679422, 0.999557249008, 0.0149672133247,
          0.025715529948, -0.0257744366974, 0.00375618835797, 0.999660727178)
      .finished();
}
inline Eigen::Vector3d euroc_p_imu_cam0_m() {
  return Eigen::Vector3d(-0.0216401454975, -0.064676986768, 0.00981073058949);
}

// Log(R_true^T R_est): the error as a right perturbation (IMU-frame axes, like sigma.rotation_deg), deg.
inline Eigen::Vector3d rotation_error_axes_deg(const Eigen::Quaterniond& q_true, const Eigen::Quaterniond& q_est) {
  return lie::log_q((q_true.normalized().conjugate() * q_est.normalized()).normalized()) * kRadToDeg;
}
inline double rotation_error_deg(const Eigen::Quaterniond& q_true, const Eigen::Quaterniond& q_est) {
  return rotation_error_axes_deg(q_true, q_est).norm();
}
inline double rotation_error_deg(const Eigen::Matrix3d& R_true, const Eigen::Quaterniond& q_est) {
  Eigen::Quaterniond q(R_true);
  return rotation_error_deg(q.normalized(), q_est);
}

// True when |err[k]| <= n * sigma[k] on every axis.
inline bool within_sigma(const Eigen::Vector3d& err, const Eigen::Vector3d& sigma, double n) {
  for (int k = 0; k < 3; ++k)
    if (std::abs(err[k]) > n * sigma[k]) return false;
  return true;
}

// A calibrate config for in-memory data simulated with `sim`: solver noise equal to the sim's.
// Zero noise sources (noise-free sims) are replaced by tiny positive sigmas, since the solver
// weights need a positive value; only the ratios between them matter when the data are exact.
inline CalibrateConfig config_for_sim(const sim::SimConfig& sim) {
  CalibrateConfig c;
  c.source = "test";
  auto pos = [](double v, double floor_value) { return v > 0 ? v : floor_value; };
  c.solver.imu_noise.gyro_noise_density_radps_sqrthz = pos(sim.imu.gyro_noise_density_radps_sqrthz, 1e-7);
  c.solver.imu_noise.accel_noise_density_mps2_sqrthz = pos(sim.imu.accel_noise_density_mps2_sqrthz, 1e-6);
  c.solver.rotation_noise_deg = pos(sim.camera.rotation_noise_deg, 1e-5);
  c.solver.position_noise_m = pos(sim.camera.position_noise_m, 1e-6);
  c.solver.gravity_norm_mps2 = sim.gravity_mps2;
  return c;
}

// Runs a shell command; returns its exit code (WEXITSTATUS), -1 when it did not exit normally.
// stdout and stderr are captured into files when paths are given.
inline int run_command(const std::string& cmd, const std::string& stdout_path = "/dev/null",
                       const std::string& stderr_path = "/dev/null") {
  const std::string full = cmd + " >" + stdout_path + " 2>" + stderr_path;
  const int status = std::system(full.c_str());
  if (status == -1 || !WIFEXITED(status)) return -1;
  return WEXITSTATUS(status);
}

inline std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

inline void write_text(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

inline bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// Writes `text` as calibrate.yaml in a new temporary directory; returns its path.
inline std::string write_config(const std::string& tag, const std::string& text) {
  const std::string path = make_temp_dir(tag) + "/calibrate.yaml";
  write_text(path, text);
  return path;
}

// Quiets the log to errors for a scope.
struct Quiet {
  Quiet() { log::set_level(log::Level::error); }
  ~Quiet() { log::set_level(log::Level::warn); }
};

// Quotes a path for /bin/sh.
inline std::string sh_quote(const std::string& s) {
  std::string out = "'";
  for (char ch : s) {
    if (ch == '\'') out += "'\\''";
    else out += ch;
  }
  return out + "'";
}

}  // namespace camimu::test
