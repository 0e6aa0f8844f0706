// Named motion presets. Frequencies are 0.1-0.2 Hz times square roots of distinct primes, so no
// two are commensurate and the motion never repeats exactly.
#include <cmath>

#include "camimu/core/errors.hpp"
#include "camimu/sim/sim_config.hpp"

namespace camimu::sim {
namespace {

using Eigen::Vector3d;

Sinusoid term(const Vector3d& amplitude, double frequency_hz, double phase_rad) {
  Sinusoid s;
  s.amplitude = amplitude;
  s.frequency_hz = frequency_hz;
  s.phase_rad = phase_rad;
  return s;
}

double f(double base_hz, double prime) { return base_hz * std::sqrt(prime); }

// Handheld 3-D translation, 0.5-1 m per axis, accelerations up to ~3 m/s^2.
std::vector<Sinusoid> handheld_translation_m() {
  return {term(Vector3d(0.8, 0, 0), f(0.1, 3), 0.0), term(Vector3d(0.2, 0, 0), f(0.1, 17), 1.3),
          term(Vector3d(0, 0.7, 0), f(0.1, 5), 0.5), term(Vector3d(0, 0.15, 0), f(0.1, 19), 2.1),
          term(Vector3d(0, 0, 0.4), f(0.1, 7), 1.0), term(Vector3d(0, 0, 0.1), f(0.1, 23), 0.2)};
}

// Yaw oscillation about world z, peak rate ~2 rad/s.
std::vector<Sinusoid> yaw_terms_rad() {
  return {term(Vector3d(0, 0, 1.2), f(0.1, 3), 0.4), term(Vector3d(0, 0, 0.4), f(0.1, 13), 1.7)};
}

SimConfig full() {
  SimConfig c;
  c.motion.preset = "full";
  // 0.5-0.9 rad per axis plus a faster 0.25-0.3 rad term: rates up to ~2.5-3 rad/s.
  c.motion.rotation_offset_rad = Vector3d(0.1, -0.2, 0.5);
  c.motion.rotation_terms_rad = {
      term(Vector3d(0.6, 0, 0), f(0.2, 2), 0.3),   term(Vector3d(0, 0.5, 0), f(0.2, 3), 1.1),
      term(Vector3d(0, 0, 0.9), f(0.2, 5), 2.0),   term(Vector3d(0.25, 0, 0), f(0.2, 11), 0.7),
      term(Vector3d(0, 0.25, 0), f(0.2, 13), 1.9), term(Vector3d(0, 0, 0.3), f(0.2, 7), 0.4)};
  c.motion.position_offset_m = Vector3d(0.0, 0.0, 1.2);
  c.motion.position_terms_m = handheld_translation_m();
  return c;
}

SimConfig planar() {
  SimConfig c;
  c.motion.preset = "planar";
  c.motion.rotation_terms_rad = yaw_terms_rad();
  c.motion.position_offset_m = Vector3d(0.0, 0.0, 0.3);
  c.motion.position_terms_m = {term(Vector3d(2.0, 0, 0), f(0.05, 5), 0.0), term(Vector3d(0.5, 0, 0), f(0.1, 7), 0.9),
                               term(Vector3d(0, 1.5, 0), f(0.05, 7), 1.2), term(Vector3d(0, 0.4, 0), f(0.1, 11), 0.3)};
  return c;
}

SimConfig yaw_only() {
  SimConfig c;
  c.motion.preset = "yaw-only";
  c.motion.rotation_terms_rad = yaw_terms_rad();
  c.motion.position_offset_m = Vector3d(0.0, 0.0, 1.2);
  c.motion.position_terms_m = handheld_translation_m();
  return c;
}

SimConfig single_axis() {
  SimConfig c;
  c.motion.preset = "single-axis";
  c.motion.axis = Vector3d(1.0, 0.0, 1.0).normalized();  // tilted 45 deg from gravity
  c.motion.rotation_terms_rad = {term(Vector3d(0.8, 0, 0), f(0.2, 3), 0.2), term(Vector3d(0.3, 0, 0), f(0.2, 11), 1.4)};
  c.motion.position_offset_m = Vector3d(0.0, 0.0, 1.2);
  c.motion.position_terms_m = handheld_translation_m();
  align_rotation_to_axis(c.motion);
  return c;
}

SimConfig constant_rate() {
  SimConfig c;
  c.motion.preset = "constant-rate";
  // phi(t) = w t: J_r(phi) phi_dot = phi_dot because phi is parallel to phi_dot, so omega = w.
  c.motion.rotation_rate_radps = Vector3d(0.3, -0.4, 0.8);
  c.motion.position_offset_m = Vector3d(0.0, 0.0, 1.2);
  return c;
}

SimConfig still() {
  SimConfig c;
  c.motion.preset = "still";
  c.motion.rotation_offset_rad = Vector3d(0.05, -0.03, 0.2);  // a fixed, slightly tilted attitude
  c.motion.position_offset_m = Vector3d(0.0, 0.0, 1.0);
  return c;
}

}  // namespace

const std::vector<std::string>& preset_names() {
  static const std::vector<std::string> names = {"full", "planar", "yaw-only", "single-axis", "constant-rate", "still"};
  return names;
}

SimConfig preset(const std::string& name) {
  if (name == "full") return full();
  if (name == "planar") return planar();
  if (name == "yaw-only") return yaw_only();
  if (name == "single-axis") return single_axis();
  if (name == "constant-rate") return constant_rate();
  if (name == "still") return still();
  std::string known;
  for (const auto& n : preset_names()) known += (known.empty() ? "" : ", ") + n;
  throw UsageError("unknown simulate preset '" + name + "' (known: " + known + ")");
}

// Each vector v becomes sign(v . axis) |v| axis, so phi(t) stays parallel to the axis.
void align_rotation_to_axis(MotionConfig& motion) {
  if (motion.axis.norm() <= 0.0) return;
  const Eigen::Vector3d n = motion.axis.normalized();
  auto aim = [&n](Eigen::Vector3d& v) {
    const double sign = v.dot(n) < 0.0 ? -1.0 : 1.0;
    v = sign * v.norm() * n;
  };
  aim(motion.rotation_offset_rad);
  aim(motion.rotation_rate_radps);
  for (auto& t : motion.rotation_terms_rad) aim(t.amplitude);
}

}  // namespace camimu::sim
