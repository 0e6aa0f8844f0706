#include "camimu/pipeline/clock_drift.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "camimu/calib/offset_windows.hpp"
#include "camimu/core/log.hpp"
#include "camimu/core/robust_stats.hpp"

namespace camimu {
namespace {

std::string fmt(double v, int precision = 3) {
  std::ostringstream s;
  s.precision(precision);
  s << v;
  return s.str();
}

}  // namespace

std::optional<double> fit_clock_drift(const std::vector<ImuSample>& imu, const std::vector<StampedPose>& poses,
                                      const IntervalSet& intervals, const Step1State& state,
                                      const CalibrateConfig& config, CalibrationResult& r) {
  auto& a = r.alignment;
  a.drift_mode = config.clock_drift;
  if (intervals.pose_i.empty() || imu.size() < 3) return std::nullopt;
  const double clock_s = r.clock_offset_s;
  // The reference: the middle of the calibrated span, or the one the applied drift used.
  const double first_s = 1e-9 * static_cast<double>(poses[intervals.pose_i.front()].t_ns);
  const double last_s = 1e-9 * static_cast<double>(poses[intervals.pose_j.back()].t_ns);
  const double t_ref_s =
      config.applied_clock_drift ? config.applied_clock_drift->second + clock_s : 0.5 * (first_s + last_s);
  r.time_reference_s = t_ref_s - clock_s;
  const OffsetScanOptions so =
      offset_scan_options(config.solver, 1e-9 * static_cast<double>(median_imu_period_ns(imu)));
  const std::vector<OffsetWindow> windows = fit_offset_windows(
      imu, poses, intervals.pose_i, intervals.pose_j, state.q_imu_cam, state.gyro_bias_radps, state.time_offset_s, so);
  a.windows.clear();
  for (const OffsetWindow& w : windows) a.windows.push_back({w.t_s - clock_s, w.offset_s, w.sigma_s});
  const OffsetLine line = fit_offset_line(windows, t_ref_s);
  if (!line.valid) {
    a.drift_note = "too few windows along the recording to fit a drift (" + std::to_string(windows.size()) + ")";
    return std::nullopt;
  }
  a.drift_estimate_ppm = 1e6 * line.drift;
  a.drift_sigma_ppm = 1e6 * line.drift_sigma;
  a.step_found = line.step_found;
  a.step_t_s = line.step_found ? line.step_at_s - clock_s : 0.0;
  a.step_s = line.step_found ? line.step_s : 0.0;
  if (line.step_found) {
    r.warnings.push_back(
        "the time offset steps by " + fmt(1e3 * line.step_s) + " ms near t_cam = " + fmt(line.step_at_s - clock_s, 12) +
        " s (" + fmt(line.step_at_s - first_s) +
        " s after the first pose; windows along the recording, F = " + fmt(line.step_f) + " against " +
        fmt(line.step_f_critical) + "): dropped frames or a clock reset? time_alignment.windows lists the offsets");
  }
  if (config.applied_clock_drift) return std::nullopt;  // this pass is on re-stamped poses
  const double half_span_s = 0.5 * (last_s - first_s);
  const double effect_s = std::abs(line.drift) * half_span_s;
  const double offset_sigma_s = r.sigma.time_offset_s.value_or(0.0);
  const bool significant = line.significant;
  const bool matters = effect_s > offset_sigma_s;
  std::string why;
  if (config.clock_drift == "fixed") {
    why = "held at 0 (time_offset.drift: fixed)";
  } else if (config.clock_drift == "auto" && line.step_found) {
    why = "held at 0: a step breaks the line";
  } else if (config.clock_drift == "auto" && !significant) {
    why = std::abs(line.drift) > line.significance_limit * line.drift_sigma
              ? "held at 0: not significant without one of the windows"
              : "held at 0: within " + fmt(line.significance_limit) + " sigma of 0" +
                    (line.widened ? " (Student's t, the sigma widened by the windows' scatter)" : "");
  } else if (config.clock_drift == "auto" && !matters) {
    why = "held at 0: it moves the offset by " + fmt(1e3 * effect_s) + " ms at the span's ends, less than its sigma " +
          fmt(1e3 * offset_sigma_s) + " ms";
  }
  a.drift_note = "windows give " + fmt(a.drift_estimate_ppm) + " +- " + fmt(a.drift_sigma_ppm) + " ppm; " +
                 (why.empty() ? std::string("estimated") : why);
  log::info("clock drift: " + a.drift_note);
  if (config.clock_drift == "fixed" && significant && matters)
    r.warnings.push_back("the windows along the recording give a clock drift of " + fmt(a.drift_estimate_ppm) + " +- " +
                         fmt(a.drift_sigma_ppm) +
                         " ppm, held at 0 (time_offset.drift: fixed): time_offset_s is off by " + "about " +
                         fmt(1e3 * effect_s) + " ms at the ends of the recording; --clock-drift auto estimates it");
  if (!why.empty() || !config.diagnose_readings) return std::nullopt;
  return line.drift;
}

Trajectory restamp_for_drift(const Trajectory& trajectory, double drift, double time_reference_s) {
  Trajectory out = trajectory;
  const int64_t t_ref_ns = static_cast<int64_t>(std::llround(time_reference_s * 1e9));
  for (auto& p : out.poses)
    p.t_ns += static_cast<int64_t>(std::llround(drift * static_cast<double>(p.t_ns - t_ref_ns)));
  return out;
}

}  // namespace camimu
