// report.html's observability section (html_observability.hpp).
#include "camimu/report/html_observability.hpp"

#include <string>

#include "camimu/report/html_text.hpp"

namespace camimu::html {
namespace {

std::string verdict_class(Verdict v) {
  switch (v) {
    case Verdict::observable: return "ok";
    case Verdict::weak: return "weak";
    case Verdict::unobservable: return "bad";
    case Verdict::fixed:
    case Verdict::not_estimated: break;
  }
  return "muted";
}

}  // namespace

std::string observability_section(const CalibrationResult& r) {
  const auto& o = r.observability;
  std::string h = "<section id=\"observability\"><h2>8. Observability and excitation</h2>";
  if (!o.analysed) return h + "<p class=\"note\">not analysed</p></section>\n";
  h += "<p class=\"note\">score: information along the parameter relative to the best-determined direction "
       "(1 = best); weak below " +
       fmt(o.thresholds_weak) + ", unobservable below " + fmt(o.thresholds_unobservable) +
       ".</p><table class=\"grid\"><tr><th>parameter</th><th>verdict</th><th>score</th><th>note</th></tr>\n";
  for (const auto& p : o.parameters)
    h += "<tr><td>" + code(p.name) + "</td><td><span class=\"badge " + verdict_class(p.verdict) + "\">" +
         esc(verdict_name(p.verdict)) + "</span></td><td>" + fmt(p.score, "{:.3g}") + "</td><td>" + esc(p.note) +
         "</td></tr>\n";
  h += "</table>";
  if (!o.weakest_directions.empty()) {
    h += "<h3>Weakest directions</h3><table class=\"grid\"><tr><th>lambda / lambda_max</th><th>direction</th></tr>";
    for (const auto& w : o.weakest_directions)
      h += "<tr><td>" + fmt(w.relative_eigenvalue, "{:.3g}") + "</td><td>" + esc(w.description) + "</td></tr>";
    h += "</table>";
  }
  h += "<h3>Advice</h3>";
  list_or_none(h, o.advice);
  h += "<table class=\"grid\"><tr><th>per IMU axis</th><th>x</th><th>y</th><th>z</th></tr>";
  auto axis_row = [&](const char* name, const Eigen::Vector3d& v) {
    h += "<tr><th>" + std::string(name) + "</th><td>" + fmt(v.x(), "{:.4g}") + "</td><td>" + fmt(v.y(), "{:.4g}") +
         "</td><td>" + fmt(v.z(), "{:.4g}") + "</td></tr>";
  };
  axis_row("rotation excitation [deg]", o.rotation_excitation_deg);
  axis_row("angular rate rms [rad/s]", o.angular_rate_rms_radps);
  axis_row("angular acceleration rms [rad/s^2]", o.angular_accel_rms_radps2);
  h += "</table>";
  if (o.single_axis_analysed) {
    h += "<p class=\"note\">Single-axis check: rotation across the dominant axis [" +
         fmt(o.rotation_axis_imu.x(), "{:.3g}") + ", " + fmt(o.rotation_axis_imu.y(), "{:.3g}") + ", " +
         fmt(o.rotation_axis_imu.z(), "{:.3g}") + "] (IMU frame) " + fmt(o.off_axis_rate_snr, "{:.3g}") +
         "x the gyro noise";
    if (o.cross_axis_accel_snr)
      h += ", acceleration across it " + fmt(*o.cross_axis_accel_snr, "{:.3g}") + "x the accelerometer noise";
    h += ". Both below " + fmt(o.thresholds_single_axis_snr, "{:.3g}") +
         ": R_imu_cam, gravity and the lever arm about that axis are not determined (docs/observability.md).</p>";
  }
  h += "<div class=\"plot small\" id=\"p-excitation\"></div></section>\n";
  return h;
}

}  // namespace camimu::html
