// report.html's plot sections (html_plot_sections.hpp).
#include "camimu/report/html_plot_sections.hpp"

#include <cmath>
#include <string>

#include "camimu/report/html_text.hpp"

namespace camimu::html {
namespace {

std::string plot_div(const char* id, const std::string& caption) {
  return "<p class=\"cap\">" + caption + "</p><div class=\"plot\" id=\"" + id + "\"></div>\n";
}

}  // namespace

std::string plot_sections(const PlotPlan& plan, const CalibrationResult& r) {
  const auto opt = [&](const char* key) {
    const auto it = r.options.find(key);
    return it == r.options.end() ? std::string("?") : esc(it->second.to_string());
  };
  std::string h;
  h += "<section><h2>1. Angular-rate norm before and after time alignment</h2>";
  if (plan.rates) {
    h += plot_div("p-rate-raw",
                  "Before: |gyro| averaged over each camera interval at the raw camera stamps (no time offset) "
                  "and |camera rate|. A time offset shows as a horizontal shift between the curves.");
    h += plot_div("p-rate-aligned",
                  "After: the same on the aligned IMU clock (t_imu = t_cam + clock_offset_s + time_offset_s), "
                  "gyro bias-corrected. The curves should lie on top of each other.");
  } else {
    h += "<p class=\"note\">no rate data</p>";
  }
  h += "</section>\n<section><h2>2. Time-offset cross-correlation</h2>";
  if (plan.corr)
    h += plot_div("p-corr",
                  "Correlation of |gyro| and |camera rate| over the searched offsets. Red: chosen (coarse) peak; "
                  "green dashed: final time_offset_s after the solve. A single sharp peak well above the rest "
                  "means a reliable offset.");
  else h += "<p class=\"note\">no correlation curve</p>";
  h += "</section>\n<section><h2>3. Gyro vs camera angular rate per IMU axis (after calibration)</h2>";
  if (plan.rates)
    h += plot_div("p-axis-x", "x axis: gyro (bias-corrected) and camera rate rotated into the IMU frame (R_imu_cam).") +
         plot_div("p-axis-y", "y axis") + plot_div("p-axis-z", "z axis");
  else h += "<p class=\"note\">no rate data</p>";
  h += "</section>\n<section><h2>4. Rotation residuals</h2>";
  if (plan.rot)
    h += plot_div("p-rot",
                  "Rotation residual norm per camera interval (log scale): before (initial guess, wide pale "
                  "line, drawn first) and after (solution, on top). Red dashed: the robust loss's threshold, "
                  "the norm at which an interval's whitened residual |sqrt(information) r| reaches loss_scale = " +
                      opt("loss_scale") + " sigma (loss " + opt("loss") +
                      "). Red dots: outliers, the intervals above it; the loss down-weights them, none is "
                      "removed. With noisy poses (phones, VIO) the top of one smooth distribution crosses "
                      "the threshold: outliers then mean heavy tails, not bad data.") +
         plot_div("p-hist", "Histogram of the residual norms (log-spaced bins); red: after, outliers.");
  else h += "<p class=\"note\">no residuals</p>";
  h += "</section>\n<section><h2>5. Step-2 position and velocity residuals</h2>";
  if (plan.step2)
    h += plot_div("p-pos", "Position residual per interval at the solution (norm and IMU-frame components).") +
         plot_div("p-vel", "Velocity residual per interval at the solution.");
  else h += "<p class=\"note\">not estimated (rotation-only run or no step-2 intervals)</p>";
  h += "</section>\n<section><h2>6. Specific force: trajectory vs accelerometer per IMU axis</h2>";
  if (plan.specific_force)
    h += plot_div("p-sf-x",
                  "x axis: the specific force the trajectory predicts, R_imu_world (a_world_imu - g_world) with "
                  "a the second difference of the scaled IMU positions (lever arm applied) over +-" +
                      fmt(r.specific_force.smoothing_half_width_s, "{:.3g}") +
                      " s, against the accelerometer (intrinsics and bias corrected) averaged under the same "
                      "weight. A wrong lever arm shows where the rotation is fast, a wrong scale as a "
                      "gain between the curves, a time offset as a shift.") +
         plot_div("p-sf-y", "y axis") + plot_div("p-sf-z", "z axis");
  else h += "<p class=\"note\">not estimated (rotation-only run)</p>";
  h += "</section>\n<section><h2>7. Time offset along the recording</h2>";
  if (plan.windows) {
    const auto& a = r.alignment;
    std::string cap =
        "time_offset_s fitted over windows along the recording (dots, +-1 sigma bars; before any drift "
        "correction) and the time model: ";
    cap += r.clock_drift_ppm != 0 ? "the drift line, clock_drift_ppm = " + fmt(r.clock_drift_ppm, "{:.4g}") +
                                        " about time_reference_s (green)"
                                  : "the constant offset, the drift held at 0 (green)";
    if (std::isfinite(a.drift_estimate_ppm) && r.clock_drift_ppm == 0)
      cap += "; dashed: the windows' own line, " + fmt(a.drift_estimate_ppm, "{:.3g}") + " +- " +
             fmt(a.drift_sigma_ppm, "{:.2g}") + " ppm, not applied";
    if (a.step_found)
      cap += ". Red: the step the windows' test found, " + fmt(1e3 * a.step_s, "{:.3g}") + " ms (warned)";
    cap += ". Note: " + esc(a.drift_note) + ".";
    h += plot_div("p-windows", cap);
  } else {
    h += "<p class=\"note\">no windows (too short a recording)</p>";
  }
  h += "</section>\n";
  return h;
}

}  // namespace camimu::html
