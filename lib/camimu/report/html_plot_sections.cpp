// report.html's plot sections (html_plot_sections.hpp).
#include "camimu/report/html_plot_sections.hpp"

#include <string>

namespace camimu::html {
namespace {

std::string plot_div(const char* id, const std::string& caption) {
  return "<p class=\"cap\">" + caption + "</p><div class=\"plot\" id=\"" + id + "\"></div>\n";
}

}  // namespace

std::string plot_sections(const PlotPlan& plan) {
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
                  "Rotation residual norm per camera interval (log scale), before (initial guess) and after "
                  "(solution). Red dots: intervals flagged as outliers at the solution.") +
         plot_div("p-hist", "Histogram of the residual norms (log-spaced bins); red: after, outliers.");
  else h += "<p class=\"note\">no residuals</p>";
  h += "</section>\n<section><h2>5. Step-2 position and velocity residuals</h2>";
  if (plan.step2)
    h += plot_div("p-pos", "Position residual per interval at the solution (norm and IMU-frame components).") +
         plot_div("p-vel", "Velocity residual per interval at the solution.");
  else h += "<p class=\"note\">not estimated (rotation-only run or no step-2 intervals)</p>";
  h += "</section>\n";
  return h;
}

}  // namespace camimu::html
