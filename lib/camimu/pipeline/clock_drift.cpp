#include "camimu/pipeline/clock_drift.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "camimu/analysis/observability.hpp"
#include "camimu/calib/clock_drift_hold.hpp"
#include "camimu/calib/offset_windows.hpp"
#include "camimu/core/log.hpp"
#include "camimu/core/robust_stats.hpp"

namespace camimu {

void set_clock_drift_options(const std::vector<ImuSample>& imu, const std::vector<StampedPose>& poses,
                             double coarse_offset_s, const CalibrateConfig& config, SolverOptions& options) {
  options.estimate_clock_drift = config.clock_drift != DriftMode::fixed;
  options.initial_clock_drift_ppm = 0.0;
  if (poses.empty() || imu.empty()) return;
  const int64_t off_ns = static_cast<int64_t>(std::llround(coarse_offset_s * 1e9));
  const int64_t first = std::max(poses.front().t_ns, imu.front().t_ns - off_ns);
  const int64_t last = std::min(poses.back().t_ns, imu.back().t_ns - off_ns);
  options.time_reference_ns =
      first < last ? first + (last - first) / 2 : poses.front().t_ns + (poses.back().t_ns - poses.front().t_ns) / 2;
}

Step1Drift step1_drift(const Step1Result& s1) {
  Step1Drift d;
  d.drift_ppm = s1.state.clock_drift_ppm;
  d.sigma_ppm = step1_sigma(s1, "clock_drift_ppm");
  d.offset_sigma_s = step1_sigma(s1, "time_offset_s");
  d.effect_s = 1e-6 * std::abs(d.drift_ppm) * max_abs_tau_s(s1.intervals);
  return d;
}

namespace {

// Under auto, why the drift is held at 0 ("" = kept); `step_found` from the windows.
std::string auto_hold_reason(const Step1Drift& d, bool step_found) {
  if (step_found) return "held at 0: the windows along the recording show a step, which no drift describes";
  if (!(d.sigma_ppm > 0) || d.sigma_ppm > 10 * parameter_resolution("clock_drift_ppm"))
    return "held at 0: not determined by this recording (1-sigma above " +
           fmt::format("{:.3g}", 10 * parameter_resolution("clock_drift_ppm")) + " ppm)";
  if (std::abs(d.drift_ppm) <= 3 * d.sigma_ppm) return "held at 0: within 3 sigma of 0";
  if (d.effect_s <= d.offset_sigma_s)
    return "held at 0: it moves the offset by " + fmt::format("{:.3g}", 1e3 * d.effect_s) +
           " ms at the span's ends, less than its sigma " + fmt::format("{:.3g}", 1e3 * d.offset_sigma_s) + " ms";
  return "";
}

// The decision (true: estimated) and its note in r.alignment, from r.alignment's windows fields.
bool drift_decision(const CalibrateConfig& config, const Step1Drift& d, CalibrationResult& r) {
  auto& a = r.alignment;
  a.drift_mode = config.clock_drift;
  a.drift_applied = false;
  const std::string windows = std::isfinite(a.drift_estimate_ppm)
                                  ? "; the windows give " + fmt::format("{:.3g}", a.drift_estimate_ppm) + " +- " +
                                        fmt::format("{:.3g}", a.drift_sigma_ppm) + " ppm"
                                  : "; too few windows along the recording to fit a line";
  if (config.clock_drift == DriftMode::fixed) {
    a.drift_note = "held at 0 (time_offset.drift: fixed)" + windows;
    return false;
  }
  const std::string estimate =
      "step 1 gives " + fmt::format("{:.3g}", d.drift_ppm) + " +- " +
      (d.sigma_ppm > 0 ? fmt::format("{:.3g}", d.sigma_ppm) : std::string("(not determined)")) + " ppm";
  if (config.clock_drift == DriftMode::estimate) {
    a.drift_applied = true;
    a.drift_note = estimate + "; estimated (time_offset.drift: estimate)" + windows;
    return true;
  }
  // auto: the observability rule (1-sigma within 10 resolutions), 3 sigma, and an effect at the
  // span's ends beyond the offset's own sigma.
  const std::string why = auto_hold_reason(d, a.step_found);
  a.drift_applied = why.empty();
  a.drift_note = estimate + "; " + (why.empty() ? "estimated" : why) + windows;
  return why.empty();
}

// auto's decision is logged once its note is complete.
void log_drift_note(const CalibrateConfig& config, const CalibrationResult& r) {
  if (config.clock_drift == DriftMode::automatic) log::info("clock drift: " + r.alignment.drift_note);
}

}  // namespace

bool decide_clock_drift(const CalibrateConfig& config, Step1Result& s1, CalibrationResult& r) {
  const bool estimated = decide_clock_drift_before_windows(config, step1_drift(s1), s1, r);
  log_drift_note(config, r);
  return estimated;
}

bool decide_clock_drift_before_windows(const CalibrateConfig& config, const Step1Drift& d, Step1Result& s1,
                                       CalibrationResult& r) {
  const bool estimated = drift_decision(config, d, r);
  if (!estimated && config.clock_drift == DriftMode::automatic) hold_clock_drift_at_zero(s1);
  return estimated;
}

bool note_clock_drift_windows(const CalibrateConfig& config, const Step1Drift& d, const CalibrationResult& windows,
                              size_t warnings_at, CalibrationResult& r) {
  auto& a = r.alignment;
  const auto& w = windows.alignment;
  a.windows = w.windows;
  a.drift_estimate_ppm = w.drift_estimate_ppm;
  a.drift_sigma_ppm = w.drift_sigma_ppm;
  a.step_found = w.step_found;
  a.step_t_s = w.step_t_s;
  a.step_s = w.step_s;
  r.warnings.insert(r.warnings.begin() + static_cast<long>(std::min(warnings_at, r.warnings.size())),
                    windows.warnings.begin(), windows.warnings.end());
  const bool estimated = drift_decision(config, d, r);
  log_drift_note(config, r);
  return estimated;
}

void fit_clock_drift(const std::vector<ImuSample>& imu, const std::vector<StampedPose>& poses,
                     const IntervalSet& intervals, const Step1State& state, double offset_sigma_s,
                     const CalibrateConfig& config, CalibrationResult& r) {
  auto& a = r.alignment;
  if (intervals.pose_i.empty() || imu.size() < 3) return;
  const double clock_s = r.clock_offset_s;
  const double first_s = 1e-9 * static_cast<double>(poses[intervals.pose_i.front()].t_ns);
  const double last_s = 1e-9 * static_cast<double>(poses[intervals.pose_j.back()].t_ns);
  const double t_ref_s = r.time_reference_s + clock_s;
  const OffsetScanOptions so =
      offset_scan_options(config.solver, 1e-9 * static_cast<double>(median_imu_period_ns(imu)));
  // The windows measure the offset itself (a constant per window), drift or not; each scan starts
  // where step 1's drift puts the offset (a 50 ppm drift is 90 ms at the ends of an hour, which a
  // narrow scan walking from the middle's offset would take 70 steps to reach).
  const std::vector<OffsetWindow> windows =
      fit_offset_windows(imu, poses, intervals.pose_i, intervals.pose_j, state.q_imu_cam, state.gyro_bias_radps,
                         state.time_offset_s, so, state.clock_drift_ppm, t_ref_s);
  a.windows.clear();
  for (const OffsetWindow& w : windows) a.windows.push_back({w.t_s - clock_s, w.offset_s, w.sigma_s});
  const OffsetLine line = fit_offset_line(windows, t_ref_s);
  if (!line.valid) return;
  a.drift_estimate_ppm = 1e6 * line.drift;
  a.drift_sigma_ppm = 1e6 * line.drift_sigma;
  a.step_found = line.step_found;
  a.step_t_s = line.step_found ? line.step_at_s - clock_s : 0.0;
  a.step_s = line.step_found ? line.step_s : 0.0;
  if (line.step_found) {
    r.warnings.push_back(
        "the time offset steps by " + fmt::format("{:.3g}", 1e3 * line.step_s) + " ms near t_cam = " +
        fmt::format("{:.12g}", line.step_at_s - clock_s) + " s (" + fmt::format("{:.3g}", line.step_at_s - first_s) +
        " s after the first pose; windows along the recording, F = " + fmt::format("{:.3g}", line.step_f) +
        " against " + fmt::format("{:.3g}", line.step_f_critical) +
        "): dropped frames or a clock reset? time_alignment.windows lists the offsets");
  }
  const double effect_s = std::abs(line.drift) * 0.5 * (last_s - first_s);
  if (config.clock_drift == DriftMode::fixed && line.significant && effect_s > offset_sigma_s)
    r.warnings.push_back(
        "the windows along the recording give a clock drift of " + fmt::format("{:.3g}", a.drift_estimate_ppm) +
        " +- " + fmt::format("{:.3g}", a.drift_sigma_ppm) +
        " ppm, held at 0 (time_offset.drift: fixed): time_offset_s is off by about " +
        fmt::format("{:.3g}", 1e3 * effect_s) + " ms at the ends of the recording; --clock-drift auto estimates it");
}

}  // namespace camimu
