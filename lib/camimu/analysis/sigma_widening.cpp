#include "camimu/analysis/sigma_widening.hpp"
#include "camimu/core/units.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace camimu {

void apply_correlation_times(const std::map<std::string, double>& tau, CalibrationResult& r) {
  auto factor = [&](const std::string& name) {
    const auto it = tau.find(name);
    return it == tau.end() ? 1.0 : std::sqrt(std::max(1.0, it->second));
  };
  auto scale3 = [&](std::optional<Eigen::Vector3d>& v, const std::string& group) {
    if (!v) return;
    const char* axes[] = {".x", ".y", ".z"};
    for (int k = 0; k < 3; ++k) (*v)(k) *= factor(group + axes[k]);
  };
  CalibrationResult::Sigma& s = r.sigma;
  scale3(s.rotation_deg, "rotation");
  scale3(s.gyro_bias_radps, "gyro_bias");
  scale3(s.translation_m, "translation_m");
  scale3(s.accel_bias_mps2, "accel_bias_mps2");
  scale3(s.accel_scale, "accel_scale");
  if (s.accel_misalignment) {
    const char* entries[] = {"yx", "zx", "zy"};
    for (int k = 0; k < 3; ++k) (*s.accel_misalignment)(k) *= factor(std::string("accel_misalignment.") + entries[k]);
  }
  if (s.gyro_correction)
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        (*s.gyro_correction)(i, j) *= factor(std::string("gyro_matrix.") + "xyz"[i] + "xyz"[j]);
  if (s.time_offset_s) *s.time_offset_s *= factor("time_offset_s");
  if (s.gravity_direction_deg) *s.gravity_direction_deg *= factor("gravity");
  if (s.scale) *s.scale *= factor("log_scale");
  s.correlation_time = tau;
}

void add_errors_in_variables_bias(const Step2Interval& chosen, CalibrationResult& r) {
  // Each bias joins the lever arm's sigma per axis and the scale's (relative) in quadrature.
  auto join = [&](const Eigen::Vector3d& p_bias_m, double scale_bias_rel) {
    if (r.sigma.translation_m)
      for (int k = 0; k < 3; ++k) (*r.sigma.translation_m)(k) = std::hypot((*r.sigma.translation_m)(k), p_bias_m(k));
    if (r.sigma.scale) *r.sigma.scale = std::hypot(*r.sigma.scale, scale_bias_rel * r.scale);
  };
  if (chosen.rotation_noise.done) join(chosen.rotation_noise.p_bias_m, chosen.rotation_noise.scale_bias_rel);
  for (const IntervalCandidate& c : chosen.candidates)
    if (c.poses_per_interval == chosen.poses_per_interval)
      join(Eigen::Vector3d::Constant(c.bias_p_m / std::sqrt(3.0)), c.bias_scale_rel);
}

namespace {

double tau_of(const CalibrationResult& r, const std::string& name) {
  const auto it = r.sigma.correlation_time.find(name);
  return it == r.sigma.correlation_time.end() ? 1.0 : std::max(1.0, it->second);
}

// mean over the neighbours of max(0, d^2 - a^2 - b^2): the spread beyond both sigmas.
double excess(double d, double a, double b) { return std::max(0.0, d * d - a * a - b * b); }

}  // namespace

void add_length_sensitivity(const Step2Interval& chosen, CalibrationResult& r) {
  const std::vector<NeighbourLength>& nbs = chosen.neighbours;
  if (nbs.empty()) return;
  const double n = static_cast<double>(nbs.size());
  if (r.sigma.translation_m && r.p_imu_cam_m) {
    const char* axes[] = {"translation_m.x", "translation_m.y", "translation_m.z"};
    for (int k = 0; k < 3; ++k) {
      double sum = 0;
      const double sk = (*r.sigma.translation_m)(k), f = std::sqrt(tau_of(r, axes[k]));
      for (const NeighbourLength& nb : nbs)
        sum += excess((*r.p_imu_cam_m)(k)-nb.p_imu_cam_m(k), sk, f * nb.sigma_p_m(k));
      r.step2.length_sensitivity_m(k) = std::sqrt(sum / n);
      (*r.sigma.translation_m)(k) = std::hypot(sk, r.step2.length_sensitivity_m(k));
    }
  }
  if (r.sigma.scale) {
    double sum = 0;
    const double f = std::sqrt(tau_of(r, "log_scale"));
    for (const NeighbourLength& nb : nbs) sum += excess(r.scale - nb.scale, *r.sigma.scale, f * nb.sigma_scale);
    r.step2.length_sensitivity_scale = std::sqrt(sum / n);
    *r.sigma.scale = std::hypot(*r.sigma.scale, r.step2.length_sensitivity_scale);
  }
}

namespace {

// sigma_i <- hypot(sigma_i, w_i) for the parameters named in w (tangent units: rotation in rad,
// the scale as log scale).
void join_in_quadrature(const std::map<std::string, double>& w, CalibrationResult& r) {
  if (w.empty()) return;
  auto of = [&](const std::string& name) {
    const auto it = w.find(name);
    return it == w.end() ? 0.0 : it->second;
  };
  auto join3 = [&](std::optional<Eigen::Vector3d>& v, const std::string& group, double unit) {
    if (!v) return;
    const char* axes[] = {".x", ".y", ".z"};
    for (int k = 0; k < 3; ++k) (*v)(k) = std::hypot((*v)(k), unit * of(group + axes[k]));
  };
  CalibrationResult::Sigma& s = r.sigma;
  join3(s.rotation_deg, "rotation", kRadToDeg);  // the information's rotation tangent is in rad
  join3(s.translation_m, "translation_m", 1.0);
  join3(s.accel_bias_mps2, "accel_bias_mps2", 1.0);
  if (s.time_offset_s) *s.time_offset_s = std::hypot(*s.time_offset_s, of("time_offset_s"));
  if (s.scale) *s.scale = std::hypot(*s.scale, r.scale * of("log_scale"));
}

}  // namespace

void add_held_accel_scale(CalibrationResult& r) { join_in_quadrature(r.imu_intrinsics.held_scale_sensitivity, r); }

void add_held_gyro_scale(CalibrationResult& r) { join_in_quadrature(r.imu_intrinsics.gyro_scale_held_sensitivity, r); }

}  // namespace camimu
