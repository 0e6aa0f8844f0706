// Analytic evaluation of the sum-of-sinusoids motion model (sim_config.hpp).
#include "camimu/sim/body_state.hpp"

#include <cmath>

#include "camimu/core/units.hpp"
#include "camimu/lie/so3.hpp"

namespace camimu::sim {
namespace {

// x(t) = sum_k A_k sin(w_k t + ph_k), w_k = 2 pi f_k, and its first two time derivatives:
//   x'(t) = sum_k A_k w_k cos(w_k t + ph_k),  x''(t) = -sum_k A_k w_k^2 sin(w_k t + ph_k).
struct Derivatives {
  Eigen::Vector3d x = Eigen::Vector3d::Zero();
  Eigen::Vector3d dx = Eigen::Vector3d::Zero();
  Eigen::Vector3d ddx = Eigen::Vector3d::Zero();
};

Derivatives sum_of_sinusoids(const std::vector<Sinusoid>& terms, double t_s) {
  Derivatives d;
  for (const auto& s : terms) {
    const double w = 2.0 * kPi * s.frequency_hz;
    const double arg = w * t_s + s.phase_rad;
    const double sn = std::sin(arg), cs = std::cos(arg);
    d.x += s.amplitude * sn;
    d.dx += s.amplitude * (w * cs);
    d.ddx -= s.amplitude * (w * w * sn);
  }
  return d;
}

}  // namespace

Eigen::Vector3d gravity_world_mps2(const SimConfig& config) { return Eigen::Vector3d(0.0, 0.0, -config.gravity_mps2); }

BodyState body_state(const SimConfig& config, double t_s) {
  const MotionConfig& m = config.motion;
  BodyState s;

  // phi(t) = phi_0 + w_c t + sum A sin(.);  R = Exp(phi);  omega_body = J_r(phi) phi_dot
  // (d/dt Exp(phi) = Exp(phi) [J_r(phi) phi_dot]^ ).
  const Derivatives rot = sum_of_sinusoids(m.rotation_terms_rad, t_s);
  const Eigen::Vector3d phi = m.rotation_offset_rad + m.rotation_rate_radps * t_s + rot.x;
  const Eigen::Vector3d phi_dot = m.rotation_rate_radps + rot.dx;
  s.R_world_imu = lie::exp(phi);
  s.omega_imu_radps = lie::right_jacobian(phi) * phi_dot;

  // p(t) = p_0 + sum B sin(.);  v = p';  a = p''.
  const Derivatives pos = sum_of_sinusoids(m.position_terms_m, t_s);
  s.p_world_imu_m = m.position_offset_m + pos.x;
  s.v_world_mps = pos.dx;
  s.a_world_mps2 = pos.ddx;

  // Specific force in the body frame: f = R^T (a_world - g_world).
  s.specific_force_imu_mps2 = s.R_world_imu.transpose() * (s.a_world_mps2 - gravity_world_mps2(config));
  return s;
}

}  // namespace camimu::sim
