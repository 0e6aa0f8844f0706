// The batch summary tables (batch_summary.hpp).
#include "camimu/pipeline/batch_summary.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

#include <fmt/format.h>

#include "camimu/core/exit_code.hpp"

namespace camimu {

int combined_exit_code(const std::vector<BatchJobOutcome>& outcomes) {
  int code = 0;
  for (const auto& o : outcomes) code = std::max(code, o.exit_code);
  return code;
}

namespace {

const std::vector<std::string>& summary_columns() {
  static const std::vector<std::string> cols = {"name",
                                                "status",
                                                "exit_code",
                                                "rotation_error_deg",
                                                "translation_error_m",
                                                "time_offset_error_s",
                                                "q_imu_cam_xyzw",
                                                "p_imu_cam_m",
                                                "time_offset_s",
                                                "sigma_rotation_max_deg",
                                                "sigma_translation_max_m",
                                                "sigma_time_offset_s",
                                                "rotation_residual_rms_after_deg",
                                                "position_residual_rms_after_m",
                                                "wall_time_s",
                                                "message"};
  return cols;
}

std::string num(std::optional<double> v, int precision) {
  if (!v || !std::isfinite(*v)) return "";
  return fmt::format("{:.{}g}", *v, precision);
}

std::vector<std::string> row_fields(const BatchJobOutcome& o, int precision) {
  std::string q, p;
  if (o.has_result) {
    for (int k = 0; k < 4; ++k) q += (k ? " " : "") + num(o.q_imu_cam_xyzw[k], precision);
    if (o.p_imu_cam_m)
      for (int k = 0; k < 3; ++k) p += (k ? " " : "") + num((*o.p_imu_cam_m)[k], precision);
  }
  auto r = [&](std::optional<double> v) { return o.has_result ? num(v, precision) : std::string(); };
  return {o.name,
          job_status_name(o.status),
          std::to_string(o.exit_code),
          r(o.rotation_error_deg),
          r(o.translation_error_m),
          r(o.time_offset_error_s),
          q,
          p,
          r(o.time_offset_s),
          r(o.sigma_rotation_max_deg),
          r(o.sigma_translation_max_m),
          r(o.sigma_time_offset_s),
          r(o.rotation_residual_rms_after_deg),
          r(o.position_residual_rms_after_m),
          fmt::format("{:.2f}", o.wall_time_s),
          o.message};
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::string md_field(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '|') out += "\\|";
    else if (c == '\n' || c == '\r') out += ' ';
    else out += c;
  }
  return out;
}

}  // namespace

std::string batch_summary_csv(const std::vector<BatchJobOutcome>& outcomes) {
  std::string s;
  const auto& cols = summary_columns();
  for (size_t i = 0; i < cols.size(); ++i) s += (i ? "," : "") + cols[i];
  s += "\n";
  for (const auto& o : outcomes) {
    const auto f = row_fields(o, 10);
    for (size_t i = 0; i < f.size(); ++i) s += (i ? "," : "") + csv_field(f[i]);
    s += "\n";
  }
  return s;
}

std::string batch_summary_markdown(const std::vector<BatchJobOutcome>& outcomes) {
  std::string s;
  const auto& cols = summary_columns();
  s += "|";
  for (const auto& c : cols) s += " " + c + " |";
  s += "\n|";
  for (size_t i = 0; i < cols.size(); ++i) s += i == 2 || (i >= 3 && i + 1 < cols.size()) ? "---:|" : "---|";
  s += "\n";
  for (const auto& o : outcomes) {
    s += "|";
    for (const auto& f : row_fields(o, 5)) s += " " + md_field(f) + " |";
    s += "\n";
  }
  // Each job counted once: run with exit 0, run and failed, or skipped (resume; its previous exit
  // code still counts in the combined one).
  size_t ok = 0, failed = 0, skipped = 0;
  for (const auto& o : outcomes) {
    if (o.status == JobStatus::skipped_resume) ++skipped;
    else if (o.exit_code == kExitOk) ++ok;
    else ++failed;
  }
  s += "\n" + std::to_string(outcomes.size()) + " jobs: " + std::to_string(ok) + " exit 0, " + std::to_string(failed) +
       " failed, " + std::to_string(skipped) + " skipped (resume). Combined exit code " +
       std::to_string(combined_exit_code(outcomes)) +
       " (the highest job exit code, skipped jobs' previous ones included; 0 when all are 0).\n";
  return s;
}

std::string batch_summary_basename(const Shard& shard) {
  if (!shard.given) return "summary";
  return "summary.shard-" + std::to_string(shard.k) + "-of-" + std::to_string(shard.n);
}

}  // namespace camimu
