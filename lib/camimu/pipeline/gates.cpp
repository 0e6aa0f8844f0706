#include "camimu/pipeline/gates.hpp"

#include <cmath>

#include <fmt/format.h>

#include "camimu/core/units.hpp"
#include "camimu/lie/so3.hpp"

namespace camimu {
namespace {
std::string fail(const std::string& gate, double value, double limit, const std::string& unit) {
  return fmt::format("gate {0} failed: {1:.4g} {3} > {2:.4g} {3} (by {4:.4g} {3})", gate, value, limit, unit,
                     value - limit);
}
// The largest axis of a per-axis sigma, when determined.
std::optional<double> largest(const std::optional<Eigen::Vector3d>& v) {
  return v ? std::optional<double>(v->maxCoeff()) : std::nullopt;
}
}  // namespace

const std::array<GateOption, 4> kGateOptions = {{
    {"max_rotation_residual_deg", &QualityGates::max_rotation_residual_deg, "Gate: rms rotation residual", "deg",
     "max_rotation_residual_deg (rms after)",
     [](const CalibrationResult& r) -> std::optional<double> { return r.rotation_residuals.after.rms; }, ""},
    {"max_sigma_rotation_deg", &QualityGates::max_sigma_rotation_deg, "Gate: largest rotation sigma", "deg",
     "max_sigma_rotation_deg", [](const CalibrationResult& r) { return largest(r.sigma.rotation_deg); },
     "the rotation sigma is not determined"},
    {"max_sigma_time_offset_s", &QualityGates::max_sigma_time_offset_s, "Gate: time-offset sigma", "s",
     "max_sigma_time_offset_s", [](const CalibrationResult& r) { return r.sigma.time_offset_s; },
     "the time-offset sigma is not determined"},
    {"max_sigma_translation_m", &QualityGates::max_sigma_translation_m, "Gate: largest translation sigma", "m",
     "max_sigma_translation_m", [](const CalibrationResult& r) { return largest(r.sigma.translation_m); },
     "the translation sigma is not determined"},
}};

std::string gate_flag(const GateOption& g) {
  std::string flag = std::string("--") + g.key;
  for (char& ch : flag)
    if (ch == '_') ch = '-';
  return flag;
}

std::vector<std::string> check_gates(const CalibrationResult& r, const QualityGates& g) {
  std::vector<std::string> out;
  for (const GateOption& o : kGateOptions) {
    const std::optional<double>& limit = g.*o.limit;
    if (!limit) continue;
    const std::optional<double> value = o.value(r);
    if (!value) out.push_back(std::string("gate ") + o.key + " failed: " + o.undetermined);
    else if (*value > *limit) out.push_back(fail(o.label, *value, *limit, o.unit));
  }
  if (g.expect_T_imu_cam) {
    const Eigen::Matrix3d R_exp = g.expect_T_imu_cam->topLeftCorner<3, 3>();
    const double err_deg =
        lie::log(R_exp.transpose() * r.q_imu_cam.normalized().toRotationMatrix()).norm() * 180.0 / kPi;
    if (err_deg > g.tolerance_deg) out.push_back(fail("expect.T_imu_cam rotation", err_deg, g.tolerance_deg, "deg"));
    if (r.p_imu_cam_m) {
      const double err_m = (*r.p_imu_cam_m - g.expect_T_imu_cam->topRightCorner<3, 1>()).norm();
      if (err_m > g.tolerance_m) out.push_back(fail("expect.T_imu_cam translation", err_m, g.tolerance_m, "m"));
    }
  }
  if (g.expect_time_offset_s) {
    const double err = std::abs(r.time_offset_s + r.clock_offset_s - *g.expect_time_offset_s);
    if (err > g.tolerance_s) out.push_back(fail("expect.time_offset_s", err, g.tolerance_s, "s"));
  }
  return out;
}

}  // namespace camimu
