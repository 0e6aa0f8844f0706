#include "camimu/analysis/final_sigma_verdict.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "camimu/analysis/observability.hpp"
#include "camimu/core/units.hpp"

namespace camimu {
namespace {

// Index of the axis in "group.x" (x, y, z), or -1.
int axis_of(const std::string& name) {
  const char c = name.empty() ? ' ' : name.back();
  return c == 'x' ? 0 : c == 'y' ? 1 : c == 'z' ? 2 : -1;
}

// A dimension's sigma in its tangent unit (rad, rad/s, s, m, m/s^2, rad, log scale), from a
// Sigma as calibration.yaml writes it; nullopt when not there.
std::optional<double> tangent_sigma(const CalibrationResult::Sigma& s, double scale, const std::string& name) {
  const int k = axis_of(name);
  auto axis = [&](const std::optional<Eigen::Vector3d>& v, double unit) -> std::optional<double> {
    if (!v || k < 0) return std::nullopt;
    return (*v)(k) / unit;
  };
  switch (parameter_group(name)) {
    case ParameterGroup::rotation: return axis(s.rotation_deg, kRadToDeg);
    case ParameterGroup::gyro_bias: return axis(s.gyro_bias_radps, 1.0);
    case ParameterGroup::translation: return axis(s.translation_m, 1.0);
    case ParameterGroup::accel_bias: return axis(s.accel_bias_mps2, 1.0);
    case ParameterGroup::time_offset: return s.time_offset_s;
    case ParameterGroup::gravity:  // one number for both tangent dimensions: their worst
      if (!s.gravity_direction_deg) return std::nullopt;
      return *s.gravity_direction_deg / kRadToDeg;
    case ParameterGroup::scale:
      if (!s.scale || !(scale > 0)) return std::nullopt;
      return *s.scale / scale;
    case ParameterGroup::accel_scale: return axis(s.accel_scale, 1.0);
    case ParameterGroup::clock_drift:
      if (!s.clock_drift_ppm) return std::nullopt;
      return *s.clock_drift_ppm;
    case ParameterGroup::imu_matrix: {
      const std::string entry = name.substr(name.find('.') + 1);
      if (name.rfind("gyro_matrix.", 0) == 0) {
        if (!s.gyro_correction || entry.size() != 2) return std::nullopt;
        return (*s.gyro_correction)(entry[0] - 'x', entry[1] - 'x');
      }
      if (!s.accel_misalignment) return std::nullopt;
      return (*s.accel_misalignment)(entry == "yx" ? 0 : entry == "zx" ? 1 : 2);
    }
    case ParameterGroup::other: break;
  }
  return std::nullopt;
}

// Two significant digits, whole numbers from 10 up (no exponents in a message).
std::string two_digits(double v) { return std::abs(v) >= 10 ? fmt::format("{:.0f}", v) : fmt::format("{:.2g}", v); }

// A tangent-unit value in the unit a user reads: deg, mm, ms, % of the scale, ...
std::string readable(ParameterGroup g, double v) {
  switch (g) {
    case ParameterGroup::rotation:
    case ParameterGroup::gravity: return two_digits(v * kRadToDeg) + " deg";
    case ParameterGroup::translation: return two_digits(v * 1e3) + " mm";
    case ParameterGroup::time_offset: return two_digits(v * 1e3) + " ms";
    case ParameterGroup::scale: return two_digits(v * 1e2) + " % of the scale";
    case ParameterGroup::gyro_bias: return two_digits(v) + " rad/s";
    case ParameterGroup::accel_bias: return two_digits(v) + " m/s^2";
    case ParameterGroup::accel_scale: return two_digits(v * 1e2) + " % of the accelerometer's scale";
    case ParameterGroup::imu_matrix: return two_digits(v * 1e2) + " % (an IMU matrix entry)";
    case ParameterGroup::clock_drift: return two_digits(v) + " ppm";
    case ParameterGroup::other: break;
  }
  return two_digits(v);
}

// What widened the sigma beyond the information's (the parts above a tenth of the final sigma).
std::string widening_text(const CalibrationResult& r, const std::string& name, double final_sigma) {
  const ParameterGroup g = parameter_group(name);
  std::vector<std::string> parts;
  // apply_correlation_times: one tau for gravity, per name otherwise.
  const auto it = r.sigma.correlation_time.find(g == ParameterGroup::gravity ? "gravity" : name);
  if (it != r.sigma.correlation_time.end() && it->second > 1.1)
    parts.push_back("the residuals' correlation time (x" + two_digits(std::sqrt(it->second)) + ")");
  const int k = axis_of(name);
  const double length = g == ParameterGroup::scale && r.scale > 0    ? r.step2.length_sensitivity_scale / r.scale
                        : g == ParameterGroup::translation && k >= 0 ? r.step2.length_sensitivity_m(k)
                                                                     : 0.0;
  if (length > 0.1 * final_sigma)
    parts.push_back("step 2's length check (the neighbouring row lengths differ by " + readable(g, length) +
                    " beyond their sigmas)");
  for (const IntervalCandidate& c : r.step2.candidates) {
    if (c.poses_per_interval != r.step2.poses_per_interval) continue;
    const double eiv = g == ParameterGroup::scale         ? c.bias_scale_rel
                       : g == ParameterGroup::translation ? c.bias_p_m / std::sqrt(3.0)
                                                          : 0.0;
    if (eiv > 0.1 * final_sigma) parts.push_back("the errors-in-variables bias (" + readable(g, eiv) + ")");
  }
  // add_held_accel_scale, add_held_gyro_scale: a held scale's cost, in the same tangent units.
  auto held = [&](const std::map<std::string, double>& w, const char* what) {
    const auto it = w.find(name);
    if (it != w.end() && it->second > 0.1 * final_sigma)
      parts.push_back(std::string(what) + " (it may move this by " + readable(g, it->second) + ")");
  };
  const std::array<bool, 3>& axes = r.imu_intrinsics.accel_scale_estimated;
  held(r.imu_intrinsics.held_scale_sensitivity, axes[0] || axes[1] || axes[2]
                                                    ? "the accelerometer's axes held to one scale factor"
                                                    : "the accelerometer scale held at 1");
  held(r.imu_intrinsics.gyro_scale_held_sensitivity, "the gyro scale held at 1");
  std::string out;
  for (size_t i = 0; i < parts.size(); ++i) out += (i ? (i + 1 == parts.size() ? " and " : ", ") : "") + parts[i];
  return out;
}

std::string advice_for(ParameterGroup g) {
  switch (g) {
    case ParameterGroup::scale:
      return "accelerate the camera more against its position noise (faster back-and-forth translation along several "
             "axes), record longer, or give a metric trajectory (--scale fixed)";
    case ParameterGroup::translation:
      return "rotate faster about at least two non-parallel axes, or give the lever arm from CAD "
             "(extrinsic.initial_T_imu_cam) and fix it";
    case ParameterGroup::rotation: return "rotate the sensor about at least two different axes with varying rate";
    case ParameterGroup::time_offset: return "vary the angular rate (shake about several axes)";
    case ParameterGroup::gyro_bias: return "record rotation about all axes with varying rate";
    case ParameterGroup::accel_bias: return "tilt the sensor (roll and pitch), or fix the accelerometer bias";
    case ParameterGroup::accel_scale:
      return "turn the sensor so that gravity falls along each of its axes in turn, or leave the accelerometer "
             "calibrated (--imu-intrinsics none)";
    case ParameterGroup::gravity: return "tilt the sensor about two horizontal axes";
    case ParameterGroup::imu_matrix:
      return "rotate fast about every axis and turn the sensor so that gravity falls along each of its axes, or "
             "estimate fewer intrinsics (--imu-intrinsics auto or none)";
    case ParameterGroup::clock_drift:
      return "record longer with a varying angular rate throughout, or hold the drift (--clock-drift fixed)";
    case ParameterGroup::other: break;
  }
  return "record more varied motion";
}

}  // namespace

bool judge_final_sigmas(const CalibrationResult::Sigma& information, CalibrationResult& r) {
  bool became_unobservable = false;
  std::map<ParameterGroup, bool> advised;
  for (ParameterObservability& p : r.observability.parameters) {
    if (p.verdict != Verdict::observable && p.verdict != Verdict::weak) continue;
    const std::optional<double> final_sigma = tangent_sigma(r.sigma, r.scale, p.name);
    if (!final_sigma) continue;
    const double res = parameter_resolution(p.name);
    const Verdict v = *final_sigma > 100 * res  ? Verdict::unobservable
                      : *final_sigma > 10 * res ? Verdict::weak
                                                : Verdict::observable;
    if (v == p.verdict || (v == Verdict::observable)) continue;
    const ParameterGroup g = parameter_group(p.name);
    const std::optional<double> info_sigma = tangent_sigma(information, r.scale, p.name);
    const std::string widened = widening_text(r, p.name, *final_sigma);
    std::string note = "final 1-sigma " + readable(g, *final_sigma);
    if (info_sigma) note += " (the information's " + readable(g, *info_sigma);
    if (!widened.empty()) note += std::string(info_sigma ? ", " : " (") + "widened by " + widened;
    if (info_sigma || !widened.empty()) note += ")";
    note += v == Verdict::unobservable ? " is far above the " : " is large against the ";
    note += readable(g, res) + " that matters";
    p.note = p.note.empty() ? note : note + "; " + p.note;
    p.verdict = v;
    if (v != Verdict::unobservable) continue;
    became_unobservable = true;
    if (advised[g]) continue;
    advised[g] = true;
    const std::string what = g == ParameterGroup::scale ? "the trajectory scale (" + p.name + ")" : p.name;
    r.observability.advice.push_back(what + " is not determined: its " + note + " (limit 100 x that, " +
                                     readable(g, 100 * res) + "): " + advice_for(g) + ".");
  }
  // A weak free scale is advised too (the scale is the one weak estimate a user of a monocular
  // trajectory acts on: metric lengths carry its sigma): the final sigma and what to record.
  for (const ParameterObservability& p : r.observability.parameters) {
    if (p.verdict != Verdict::weak || parameter_group(p.name) != ParameterGroup::scale ||
        advised[ParameterGroup::scale])
      continue;
    const std::optional<double> final_sigma = tangent_sigma(r.sigma, r.scale, p.name);
    if (!final_sigma) continue;
    advised[ParameterGroup::scale] = true;
    r.observability.advice.push_back("the trajectory scale (" + p.name + ") is weakly determined: its final 1-sigma " +
                                     readable(ParameterGroup::scale, *final_sigma) + " (above 10 x the " +
                                     readable(ParameterGroup::scale, parameter_resolution(p.name)) +
                                     " that matters): " + advice_for(ParameterGroup::scale) + ".");
  }
  if (became_unobservable) r.status = Status::degenerate;  // as analysis/observability.hpp does; judged later
  return became_unobservable;
}

}  // namespace camimu
