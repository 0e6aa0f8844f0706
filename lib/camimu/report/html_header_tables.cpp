// report.html's header tables (html_header_tables.hpp).
#include "camimu/report/html_header_tables.hpp"

#include <string>

#include "camimu/analysis/gyro_only_check.hpp"
#include "camimu/report/calibration_yaml.hpp"
#include "camimu/report/html_text.hpp"

namespace camimu::html {
namespace {

std::string matrix_html(const Eigen::Matrix4d& T) {
  std::string h = "<table class=\"mat\">";
  for (int r = 0; r < 4; ++r) {
    h += "<tr>";
    for (int c = 0; c < 4; ++c) h += "<td>" + fmt(T(r, c), "{:.6f}") + "</td>";
    h += "</tr>";
  }
  return h + "</table>";
}

void stats_rows(std::string& h, const std::string& name, const ResidualSummary& s) {
  auto one = [&](const char* when, const ResidualStats& st, const Eigen::Vector3d& axis, bool after) {
    h += "<tr><th>" + esc(name) + "</th><td>" + when + "</td><td>" + std::to_string(st.count) + "</td><td>" +
         fmt(st.rms) + "</td><td>" + fmt(st.mean) + "</td><td>" + fmt(st.median) + "</td><td>" + fmt(st.p95) +
         "</td><td>" + fmt(st.max) + "</td><td>" + fmt3(axis, "{:.4g}") + "</td><td>" +
         (after ? std::to_string(s.outliers) : std::string()) + "</td></tr>\n";
  };
  one("before", s.before, s.rms_axis_before, false);
  one("after", s.after, s.rms_axis_after, true);
}

void result_table(std::string& h, const CalibrationResult& r) {
  const Eigen::Quaterniond q = r.q_imu_cam.normalized();
  const std::string cls = r.status == Status::ok ? "ok" : r.status == Status::degenerate ? "weak" : "bad";
  h += "<section><h2>Result</h2><table class=\"kv\">\n";
  row(h, "status", "<span class=\"badge " + cls + "\">" + esc(status_name(r.status)) + "</span>",
      "estimate " + std::string(estimate_name(r.estimate)) + ", scale " + scale_mode_name(r.scale_mode));
  // Named for what the poses are of (trajectory.frame): T_imu_cam, T_imu_body or T_imu_marker; the
  // output files keep the key T_imu_cam (calibration_yaml.hpp frame_note).
  const std::string f = result_frame(r);
  const bool cam = f == "cam";
  const std::string what = cam ? "camera" : f;
  const std::string key_note = cam ? "" : "; the output files' key is T_imu_cam";
  row(h, "T_imu_" + f, matrix_html(T_imu_cam_matrix(r)),
      "p_imu = T_imu_" + f + " * p_" + f + " (" + what + " pose in the IMU frame; Kalibr's T_cam_imu is its inverse" +
          key_note + ")" + std::string(r.p_imu_cam_m ? "" : "; translation not estimated (0)"));
  row(h, "q_imu_" + f + "_xyzw",
      code(fmt(q.x(), "{:.9f}") + ", " + fmt(q.y(), "{:.9f}") + ", " + fmt(q.z(), "{:.9f}") + ", " +
           fmt(q.w(), "{:.9f}")),
      "Hamilton, order x, y, z, w");
  row(h, "p_imu_" + f + "_m", code(opt3(r.p_imu_cam_m, "{:.6f}")), what + " origin in the IMU frame, metres");
  row(h, "time_offset_s", code(fmt(r.time_offset_s, "{:.9f}")) + " (" + fmt(r.time_offset_s * 1e3, "{:.4f}") + " ms)",
      "t_imu = t_cam + time_offset_s (with clock_offset_s: t_imu = t_cam + clock_offset_s + time_offset_s); "
      "same sign as Kalibr timeshift_cam_imu");
  row(h, "clock_offset_s", code(fmt(r.clock_offset_s, "{:.9g}")), "whole-seconds clock-base shift, 0 = same clock");
  row(h, "gyro_bias_radps", code(fmt3(r.gyro_bias_radps)), "IMU frame; gyro_true = gyro_measured - bias");
  row(h, "accel_bias_mps2", code(opt3(r.accel_bias_mps2)), "IMU frame");
  row(h, "gravity_world_mps2", code(opt3(r.gravity_world_mps2)),
      r.gravity_world_mps2 ? "trajectory world frame, |g| = " + fmt(r.gravity_world_mps2->norm()) : "");
  if (r.gravity_norm_linear_init_mps2)
    row(h, "gravity_norm_linear_init_mps2", code(fmt(*r.gravity_norm_linear_init_mps2)),
        "data check from the linear init");
  row(h, "scale", code(fmt(r.scale, "{:.9g}")),
      "metric = scale * trajectory units (" + std::string(scale_mode_name(r.scale_mode)) + ")");
  // calibration.yaml imu_intrinsics: accel_measured = accel_matrix * accel_true + bias, accel_matrix =
  // diag(1 / t_a) with t_a step 2's correction; no gyro intrinsics (gyro_matrix = I).
  const auto& in = r.imu_intrinsics;
  const Eigen::Vector3d accel_diag = in.accel_scale_correction.cwiseInverse();
  const Eigen::Matrix3d Mg = in.gyro_matrix(), Ma = in.accel_matrix();
  const Eigen::Vector3d accel_off(Ma(1, 0), Ma(2, 0), Ma(2, 1));
  const std::string matrices =
      "accel_matrix = diag(" + fmt3(accel_diag, "{:.5f}") + ")" +
      (accel_off.isZero(0.0) ? std::string() : ", off-diagonal (yx, zx, zy) " + fmt3(accel_off, "{:.5f}")) +
      (in.any_gyro() ? "; gyro_matrix rows " + fmt3(Mg.row(0).transpose(), "{:.5f}") + " " +
                           fmt3(Mg.row(1).transpose(), "{:.5f}") + " " + fmt3(Mg.row(2).transpose(), "{:.5f}")
                     : std::string());
  row(h, "imu_intrinsics", code(matrices),
      "model " + esc(in.model) + " (asked: " + esc(in.mode) + "); accel_measured = accel_matrix * accel_true + bias" +
          (in.note.empty() ? std::string() : "; " + esc(in.note)));
  h += "</table></section>\n";
}

void sigma_table(std::string& h, const CalibrationResult& r) {
  const auto& s = r.sigma;
  h += "<section><h2>1-sigma uncertainty</h2><table class=\"kv\">\n";
  row(h, "rotation_deg", code(opt3(s.rotation_deg)), "about the IMU-frame axes (right perturbation)");
  row(h, "translation_m", code(opt3(s.translation_m)));
  row(h, "time_offset_s", code(opt1(s.time_offset_s)));
  row(h, "gyro_bias_radps", code(opt3(s.gyro_bias_radps)));
  row(h, "accel_bias_mps2", code(opt3(s.accel_bias_mps2)));
  row(h, "scale", code(opt1(s.scale)));
  if (s.accel_scale) {  // sigma(1 / t) = sigma(t) / t^2 per axis; 0 on the axes held at identity
    const Eigen::Vector3d t = r.imu_intrinsics.accel_scale_correction;
    const Eigen::Vector3d diag_sigma = s.accel_scale->cwiseQuotient(t.cwiseProduct(t));
    row(h, "accel_matrix_diag", code(fmt3(diag_sigma, "{:.3g}")), "0 where held at identity");
  }
  row(h, "gravity_direction_deg", code(opt1(s.gravity_direction_deg)));
  row(h, "variance_factor", code(fmt(s.variance_factor)), "chi2/dof inflation applied to the sigmas (>= 1)");
  h += "</table></section>\n";
}

void residual_stats_table(std::string& h, const CalibrationResult& r) {
  h += "<section><h2>Residual statistics</h2><p class=\"note\">Norms per camera interval; before = at the "
       "initial guess, after = at the solution; outliers: whitened norm beyond the robust-loss scale.</p>"
       "<table class=\"grid\"><tr><th>residual</th><th></th><th>count</th><th>rms</th><th>mean</th>"
       "<th>median</th><th>p95</th><th>max</th><th>rms per axis</th><th>outliers</th></tr>\n";
  stats_rows(h,
             "rotation [" + (r.rotation_residuals.unit.empty() ? std::string("deg") : r.rotation_residuals.unit) + "]",
             r.rotation_residuals);
  if (r.position_residuals)
    stats_rows(
        h, "position [" + (r.position_residuals->unit.empty() ? std::string("m") : r.position_residuals->unit) + "]",
        *r.position_residuals);
  if (r.velocity_residuals)
    stats_rows(
        h, "velocity [" + (r.velocity_residuals->unit.empty() ? std::string("mps") : r.velocity_residuals->unit) + "]",
        *r.velocity_residuals);
  h += "</table></section>\n";
}

void inputs_table(std::string& h, const CalibrationResult& r) {
  h += "<section><h2>Inputs</h2><table class=\"grid\"><tr><th></th><th>path</th><th>format</th><th>count</th>"
       "<th>rate [Hz]</th><th>duration [s]</th><th>first / last [ns]</th><th>sha256</th></tr>\n";
  auto input = [&](const char* name, const InputSummary& in) {
    h += "<tr><th>" + std::string(name) + "</th><td>" + code(in.path) + "</td><td>" + esc(in.format) + "</td><td>" +
         std::to_string(in.count) + "</td><td>" + fmt(in.rate_hz, "{:.2f}") + "</td><td>" +
         fmt(in.duration_s, "{:.3f}") + "</td><td>" + std::to_string(in.first_ns) + "<br>" +
         std::to_string(in.last_ns) + "</td><td class=\"hash\">" + esc(in.sha256) + "</td></tr>\n";
  };
  input("imu", r.imu);
  input("trajectory", r.trajectory);
  h += "</table>";
  if (!r.imu.streams.empty()) {  // the IMU's file(s): timing per stream (core/types.hpp StreamStats)
    h += "<table class=\"grid\"><tr><th>IMU stream</th><th>path</th><th>samples</th><th>rate [Hz]</th>"
         "<th>jitter [ms]</th><th>longest step [s]</th><th>gaps</th><th>gyro samples without accel</th></tr>\n";
    for (const StreamStats& st : r.imu.streams)
      h += "<tr><th>" + esc(st.name) + "</th><td>" + code(st.path) + "</td><td>" + std::to_string(st.count) +
           "</td><td>" + fmt(st.rate_hz, "{:.2f}") + "</td><td>" + fmt(1e3 * st.jitter_s, "{:.3g}") + "</td><td>" +
           fmt(st.longest_step_s, "{:.4g}") + "</td><td>" + std::to_string(st.gaps) + "</td><td>" +
           (st.name == "gyro" ? std::to_string(st.dropped) : std::string("-")) + "</td></tr>\n";
    h += "</table>";
  }
  for (const InputSummary* in : {&r.imu, &r.trajectory}) {  // inputs read from a recording's topic
    const TopicSource& t = in->topic;
    if (t.topic.empty()) continue;
    h += "<p>" + code(in->path) + ": " + esc(t.container) + " topic " + code(t.topic) + " (" + esc(t.type) + ", " +
         std::to_string(t.messages) + " messages), " + esc(t.stamp) + " stamps, frame " + code(t.frame_id) +
         (t.child_frame_id.empty() ? std::string() : " &rarr; " + code(t.child_frame_id)) + ".</p>";
  }
  const bool cam_frame = result_frame(r) == "cam";
  if (!r.trajectory.pose_rotation.empty())
    h += "<p>trajectory read as rotation " + code(r.trajectory.pose_rotation) + ", position " +
         code(r.trajectory.pose_position) + ", converted to T_world_cam" +
         (cam_frame ? std::string() : " (poses of the " + esc(r.trajectory.pose_frame) + ", trajectory.frame)") +
         ".</p>";
  if (!r.options.empty()) {
    h += "<details><summary>effective options</summary><table class=\"kv\">\n";
    for (const auto& [k, v] : r.options) row(h, k, code(v.to_string()));
    h += "</table></details>";
  }
  h += "</section>\n";
}

void solver_table(std::string& h, const CalibrationResult& r) {
  const auto& sv = r.solver;
  h += "<section><h2>Solver</h2><table class=\"kv\">\n";
  row(h, "converged", sv.converged ? "yes" : "<span class=\"badge bad\">no</span>", sv.termination);
  row(h, "iterations", std::to_string(sv.iterations), std::to_string(sv.relinearisations) + " relinearisations");
  std::string stages;
  for (const auto& [name, t] : sv.stage_times_s) stages += (stages.empty() ? "" : ", ") + name + " " + fmt(t, "{:.3f}");
  if (sv.timings_recorded) row(h, "time_s", fmt(sv.time_s, "{:.3f}"), stages);
  else row(h, "time_s", "not recorded", "outputs.timings: false");
  row(h, "intervals", std::to_string(sv.intervals_used) + " used",
      std::to_string(sv.intervals_dropped_gap) + " dropped (IMU gap), " + std::to_string(sv.intervals_dropped_span) +
          " dropped (outside the IMU span)");
  const auto& a = r.alignment;
  row(h, "time alignment",
      "coarse " + code(fmt(a.coarse_time_offset_s, "{:.6f}")) + " s, peak correlation " +
          fmt(a.peak_correlation, "{:.4f}") + ", second peak " + fmt(a.second_peak_correlation, "{:.4f}"),
      std::string(a.weak_peak ? "WEAK / ambiguous peak; " : "") + "search window +-" + fmt(a.search_window_s) + " s");
  h += "</table></section>\n";
}

// The checks behind the status (docs/acceptance.md, docs/step2_intervals.md).
void checks_table(std::string& h, const CalibrationResult& r) {
  const auto& a = r.alignment;
  h += "<section><h2>Checks</h2><table class=\"kv\">\n";
  std::string rejected = std::to_string(a.rejected_poses);
  if (!a.rejected_pose_t_s.empty()) {
    rejected += " (at";
    for (size_t k = 0; k < a.rejected_pose_t_s.size() && k < 10; ++k)
      rejected += " " + fmt(a.rejected_pose_t_s[k], "{:.2f}");
    rejected += a.rejected_pose_t_s.size() > 10
                    ? " ... s; the first 10 of " + std::to_string(a.rejected_pose_t_s.size()) +
                          " here, calibration.yaml lists up to 100: rejected_pose_t_s_listed_of)"
                    : " s)";
  }
  row(h, "glitch poses left out", rejected,
      "jumps away from both neighbours beyond noise and motion, before the alignment");
  row(h, "pose noise",
      fmt(a.pose_rotation_noise_deg, "{:.4f}") + " deg, " + fmt(a.pose_position_noise, "{:.3g}") + " units",
      "per axis, from the trajectory's fourth differences");
  if (a.scan_half_width_s > 0)
    row(h, "offset scan", code(fmt(a.scan_time_offset_s, "{:.6f}")) + " s",
        "minimum of the robust step-1 cost over +-" + fmt(a.scan_half_width_s, "{:.3f}") + " s at " +
            fmt(a.scan_step_s * 1e3, "{:.2f}") + " ms; the local solve starts there");
  const auto& ac = r.acceptance;
  row(h, "rotation agreement",
      std::string(ac.agree ? "" : "<span class=\"badge bad\">fails</span> ") + fmt(100 * ac.excess_ratio, "{:.2f}") +
          " % beyond noise (limit " + fmt(100 * ac.limit, "{:.0f}") + " %)",
      "windows of " + fmt(ac.window_s, "{:.3f}") + " s: residual " + fmt(ac.median_residual_deg, "{:.4f}") +
          " deg, noise " + fmt(ac.noise_floor_deg, "{:.4f}") + " deg, camera rotation " +
          fmt(ac.median_rotation_deg, "{:.3f}") + " deg; gyro/camera norm ratio " + fmt(ac.norm_ratio, "{:.3f}") +
          (ac.diagnosis.empty() ? "" : "; " + esc(ac.diagnosis)));
  if (r.gyro_only.q_imu_cam)
    row(h, "gyro-only agreement",
        std::string(r.gyro_only.consistent ? "" : "<span class=\"badge bad\">conflict</span> ") + "rotation chi2 " +
            fmt(r.gyro_only.rotation_chi2, "{:.2f}") + " (limit " + fmt(kGyroOnlyMaxRotationChi2, "{:.2f}") +
            "), offset " + fmt(r.gyro_only.time_offset_z, "{:.2f}") + " sigma (limit " +
            fmt(kGyroOnlyMaxOffsetZ, "{:.0f}") + ")",
        "final solve vs step 1 alone: R moved " + fmt(r.gyro_only.rotation_change_deg, "{:.4f}") + " deg");
  if (r.step2.poses_per_interval > 0)
    row(h, "step-2 rows",
        fmt(r.step2.interval_s, "{:.3f}") + " s (" + std::to_string(r.step2.poses_per_interval) + " pose steps)",
        std::string(r.step2.configured ? "solver.step2_interval_s" : "chosen from the data") + ", " +
            std::to_string(r.step2.intervals) + " rows; linear start over " +
            fmt(r.step2.linear_init_window_s, "{:.1f}") + " s windows");
  if (r.step2.fit.computed) {
    const Step2Fit& f = r.step2.fit;
    row(h, "step-2 fit",
        std::string(f.within() ? "" : "<span class=\"badge bad\">misfit</span> ") + "ratio " + fmt(f.ratio, "{:.3g}") +
            " +- " + fmt(f.ratio_sigma, "{:.2g}") + " (bound " + fmt(f.bound, "{:.3g}") + ")",
        "translation residuals against the inputs' own noise: velocity-free values over " +
            (f.span == 1 ? std::string("the rows") : "composites of " + std::to_string(f.span) + " rows") + " " +
            fmt(f.measured_velocity_mps, "{:.3g}") + " vs " + fmt(f.expected_velocity_mps, "{:.3g}") + " m/s per axis" +
            (f.scale_misfit
                 ? "; they ask for the scale " + fmt(f.scale_fit, "{:.4g}") + " +- " + fmt(f.scale_fit_sigma, "{:.2g}")
                 : std::string()) +
            "; accelerometer " + fmt(f.accel_noise_density_mps2_sqrthz, "{:.3g}") + " m/s^2/sqrt(Hz) (" +
            esc(f.accel_noise_source) + ")");
  }
  if (!r.step2.neighbours.empty()) {
    std::string lengths;
    for (const NeighbourLength& nb : r.step2.neighbours)
      lengths += (lengths.empty() ? "" : ", ") + fmt(nb.length_s, "{:.3f}") + " s";
    const Eigen::Vector3d& s = r.step2.length_sensitivity_m;
    row(h, "step-2 length check",
        "lever arm spread beyond the sigmas [" + fmt(1e3 * s.x(), "{:.1f}") + ", " + fmt(1e3 * s.y(), "{:.1f}") + ", " +
            fmt(1e3 * s.z(), "{:.1f}") + "] mm" +
            (r.step2.length_sensitivity_scale > 0 ? ", scale " + fmt(r.step2.length_sensitivity_scale, "{:.3g}") : ""),
        "step 2 again over " + lengths + " rows; the spread joins the sigmas");
  }
  if (!r.sigma.correlation_time.empty()) {
    std::string taus;
    for (const auto& [name, tau] : r.sigma.correlation_time)
      if (tau > 1.0) taus += (taus.empty() ? "" : ", ") + name + " " + fmt(tau, "{:.2f}");
    row(h, "correlation times", taus.empty() ? "none above 1" : esc(taus),
        "each sigma is multiplied by sqrt(tau) for residuals correlated in time");
  }
  h += "</table></section>\n";
}

void warnings_list(std::string& h, const CalibrationResult& r) {
  h += "<section><h2>Warnings</h2>";
  list_or_none(h, r.warnings, "warn");
  h += "</section>\n";
}

}  // namespace

std::string header_tables(const CalibrationResult& r) {
  std::string h;
  result_table(h, r);
  sigma_table(h, r);
  residual_stats_table(h, r);
  inputs_table(h, r);
  solver_table(h, r);
  checks_table(h, r);
  warnings_list(h, r);
  return h;
}

}  // namespace camimu::html
