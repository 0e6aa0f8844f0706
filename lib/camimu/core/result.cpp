#include "camimu/core/result.hpp"

#include <fmt/format.h>

namespace camimu {

const char* status_name(Status s) {
  switch (s) {
    case Status::ok: return "ok";
    case Status::degenerate: return "degenerate";
    case Status::failed: return "failed";
  }
  return "unknown";
}

const char* estimate_name(Estimate e) { return e == Estimate::full ? "full" : "rotation-only"; }

const char* scale_mode_name(ScaleMode m) { return m == ScaleMode::free ? "free" : "fixed"; }

const char* drift_mode_name(DriftMode m) {
  switch (m) {
    case DriftMode::automatic: return "auto";
    case DriftMode::estimate: return "estimate";
    case DriftMode::fixed: return "fixed";
  }
  return "unknown";
}

std::optional<DriftMode> parse_drift_mode(const std::string& name) {
  for (const DriftMode m : {DriftMode::automatic, DriftMode::estimate, DriftMode::fixed})
    if (name == drift_mode_name(m)) return m;
  return std::nullopt;
}

std::string OptionValue::to_string() const {
  if (kind == Kind::flag) return flag ? "true" : "false";
  if (kind == Kind::text) return text;
  return fmt::format("{:.{}g}", number, kDigits);
}

ParameterGroup parameter_group(const std::string& name) {
  const std::string g = name.substr(0, name.find('.'));
  if (g == "rotation") return ParameterGroup::rotation;
  if (g == "gyro_bias") return ParameterGroup::gyro_bias;
  if (g == "time_offset_s") return ParameterGroup::time_offset;
  if (g == "translation_m") return ParameterGroup::translation;
  if (g == "accel_bias_mps2") return ParameterGroup::accel_bias;
  if (g == "gravity") return ParameterGroup::gravity;
  if (g == "log_scale" || g == "scale") return ParameterGroup::scale;
  if (g == "accel_scale") return ParameterGroup::accel_scale;
  if (g == "clock_drift_ppm") return ParameterGroup::clock_drift;
  if (g == "accel_misalignment" || g == "gyro_matrix") return ParameterGroup::imu_matrix;
  return ParameterGroup::other;
}

}  // namespace camimu
