// report.html: self-contained (uPlot inlined, no network references), valid embedded JSON,
// escaping, min/max decimation bounds the size; and a headless-Chromium render of the bundled
// sample's report in which every plot must draw without a JavaScript error (skipped when Chromium
// is not installed).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

#include "camimu/pipeline/aligned_outputs.hpp"
#include "camimu/pipeline/calibrate.hpp"
#include "camimu/pipeline/config.hpp"
#include "camimu/report/calibration_yaml.hpp"
#include "camimu/report/html_report.hpp"
#include "camimu/sim/simulate.hpp"
#include "camimu/report/uplot_assets.hpp"
#include "support/paths.hpp"

namespace camimu {
namespace {

namespace fs = std::filesystem;

// A result with every section filled; n intervals of smooth motion at 20 Hz.
CalibrationResult synthetic_result(size_t n) {
  CalibrationResult r;
  r.status = Status::ok;
  r.p_imu_cam_m = Eigen::Vector3d(0.01, -0.02, 0.03);
  r.time_offset_s = 0.0123;
  r.accel_bias_mps2 = Eigen::Vector3d(0.01, 0.02, 0.03);
  r.gravity_world_mps2 = Eigen::Vector3d(0, 0, -9.81);
  r.sigma.rotation_deg = Eigen::Vector3d(0.01, 0.01, 0.02);
  r.rotation_residuals.unit = "deg";
  r.rotation_residuals.before = {n, 1.0, 0.9, 0.8, 2.0, 3.0};
  r.rotation_residuals.after = {n, 0.05, 0.04, 0.03, 0.1, 0.5};
  r.position_residuals = ResidualSummary{};
  r.velocity_residuals = ResidualSummary{};
  for (size_t i = 0; i < n; ++i) {
    const double t = 0.05 * static_cast<double>(i);
    const Eigen::Vector3d w(std::sin(t), std::cos(0.7 * t), 0.3 * std::sin(1.3 * t));
    r.rates.t_s.push_back(t);
    r.rates.gyro_radps.push_back(w);
    r.rates.camera_radps.push_back(w * 1.01);
    r.rates.camera_norm_unaligned_radps.push_back(w.norm());
    r.rates.gyro_norm_at_raw_stamps_radps.push_back(i % 97 == 0 ? std::nan("") : 1.02 * w.norm());
    IntervalResidual q;
    q.t_s = t;
    q.rotation_before_deg = Eigen::Vector3d(0.5 + 0.1 * std::sin(t), 0.2, 0.1);
    q.rotation_after_deg = Eigen::Vector3d(0.01 + 0.005 * std::cos(t), 0.01, 0.0);
    q.outlier = i % 500 == 7;
    q.has_translation = true;
    q.position_after_m = Eigen::Vector3d(0.001 * std::sin(t), 0.002, -0.001);
    q.velocity_after_mps = Eigen::Vector3d(0.01, -0.01 * std::cos(t), 0.0);
    r.interval_residuals.push_back(q);
  }
  for (int k = -100; k <= 100; ++k) {
    r.alignment.curve_offsets_s.push_back(0.005 * k);
    r.alignment.curve_correlation.push_back(std::exp(-0.5 * std::pow((0.005 * k - 0.012) / 0.05, 2)));
  }
  r.alignment.coarse_time_offset_s = 0.01;
  r.alignment.peak_correlation = 0.98;
  r.observability.analysed = true;
  r.observability.parameters.push_back({"rotation", Verdict::observable, 1.0, ""});
  r.observability.parameters.push_back({"time_offset_s", Verdict::weak, 0.01, "little motion \"quoted\" <b>"});
  r.observability.rotation_excitation_deg = Eigen::Vector3d(100, 200, 50);
  r.observability.advice.push_back("rotate more about z & y");
  r.warnings.push_back("a warning with </script><b>markup</b> & \"quotes\"\n and a newline");
  r.imu.path = "/data/imu0.csv";
  r.imu.sha256 = std::string(64, 'a');
  return r;
}

std::string json_blob(const std::string& html) {
  const std::string open = "<script type=\"application/json\" id=\"camimu-data\">";
  const size_t a = html.find(open);
  if (a == std::string::npos) return "";
  const size_t b = html.find("</script>", a);
  if (b == std::string::npos) return "";
  return html.substr(a + open.size(), b - a - open.size());
}

TEST(ReportHtml, EmbedsUplotAndMakesNoNetworkReferences) {
  const std::string html = report_html(synthetic_result(300));
  ASSERT_NE(report_assets::kUplotJsChunks[0], nullptr);
  EXPECT_NE(html.find("var uPlot=function"), std::string::npos);
  EXPECT_NE(html.find(report_assets::kUplotJsChunks[0]), std::string::npos);
  EXPECT_NE(html.find(".uplot"), std::string::npos);  // the stylesheet
  EXPECT_NE(html.find("Content-Security-Policy"), std::string::npos);
  // No external resource of any kind.
  const std::regex external(R"((src|href)\s*=\s*["']?\s*(https?:|//|file:))", std::regex::icase);
  EXPECT_FALSE(std::regex_search(html, external));
  EXPECT_EQ(html.find("<link"), std::string::npos);
  EXPECT_EQ(html.find("@import"), std::string::npos);
  EXPECT_EQ(html.find("url(http"), std::string::npos);
  EXPECT_EQ(html.find("<script src"), std::string::npos);
  EXPECT_EQ(html.find("<img"), std::string::npos);
  EXPECT_EQ(html.find("fetch("), std::string::npos);
  EXPECT_EQ(html.find("XMLHttpRequest"), std::string::npos);
  // The only URL text is uPlot's licence banner comment.
  size_t urls = 0;
  for (size_t p = html.find("://"); p != std::string::npos; p = html.find("://", p + 3)) {
    ++urls;
    EXPECT_EQ(html.compare(p - 5, 30, "https://github.com/leeoniya/uP"), 0) << html.substr(p - 40, 80);
  }
  EXPECT_LE(urls, 1u);
}

TEST(ReportHtml, HeaderShowsResultAndConventions) {
  const std::string html = report_html(synthetic_result(100));
  for (const char* s : {"T_imu_cam", "q_imu_cam_xyzw", "p_imu_cam_m", "time_offset_s", "t_imu = t_cam + time_offset_s",
                        "clock_offset_s", "gyro_bias_radps", "accel_bias_mps2", "gravity_world_mps2", "scale",
                        "variance_factor", "Residual statistics", "Inputs", "Solver", "Warnings", "sha256",
                        "Observability", "rotate more about z &amp; y", "0.012300000"})
    EXPECT_NE(html.find(s), std::string::npos) << s;
  EXPECT_EQ(html.find("</script><b>markup"), std::string::npos);  // escaped in HTML and JSON
  EXPECT_NE(html.find("&lt;/script&gt;&lt;b&gt;markup"), std::string::npos);
  EXPECT_NE(html.find("data-expected=\"11\""), std::string::npos);  // 5 rate + corr + 2 rot + 2 step2 + bars
}

TEST(ReportHtml, EmbeddedJsonIsValid) {
  const std::string json = json_blob(report_html(synthetic_result(500)));
  ASSERT_FALSE(json.empty());
  EXPECT_TRUE(nlohmann::json::accept(json)) << json.substr(0, 400);
  EXPECT_EQ(json.find("nan"), std::string::npos);
  EXPECT_EQ(json.find("inf"), std::string::npos);
  EXPECT_NE(json.find("null"), std::string::npos);  // the NaN rate samples
  EXPECT_EQ(json.find('<'), std::string::npos);
  for (const char* k : {"\"rates\"", "\"corr\"", "\"rot\"", "\"hist\"", "\"step2\"", "\"excitation\"", "\"outliers\""})
    EXPECT_NE(json.find(k), std::string::npos) << k;

  CalibrationResult empty;  // a failed run: no data, still a valid page
  const std::string html = report_html(empty);
  EXPECT_TRUE(nlohmann::json::accept(json_blob(html)));
  EXPECT_NE(html.find("data-expected=\"0\""), std::string::npos);
  EXPECT_NE(html.find("not estimated"), std::string::npos);
}

TEST(ReportHtml, DecimationKeepsEnvelopeAndBoundsLength) {
  std::vector<double> x, y;
  for (int i = 0; i < 100000; ++i) {
    x.push_back(i * 0.01);
    y.push_back(std::sin(i * 0.37) + (i == 4321 ? 50.0 : 0.0) - (i == 77777 ? 30.0 : 0.0));
  }
  const Decimated d = decimate_min_max(x, {y}, 1000);
  ASSERT_EQ(d.series.size(), 1u);
  EXPECT_LE(d.x.size(), 2000u);
  EXPECT_EQ(d.x.size(), d.series[0].size());
  EXPECT_DOUBLE_EQ(*std::max_element(d.series[0].begin(), d.series[0].end()), 50.0 + std::sin(4321 * 0.37));
  EXPECT_DOUBLE_EQ(*std::min_element(d.series[0].begin(), d.series[0].end()), -30.0 + std::sin(77777 * 0.37));
  EXPECT_TRUE(std::is_sorted(d.x.begin(), d.x.end()));
  EXPECT_DOUBLE_EQ(d.x.front(), x.front());
  EXPECT_DOUBLE_EQ(d.x.back(), x.back());

  const Decimated same = decimate_min_max({0, 1, 2}, {{1, 2, 3}}, 1000);  // short: unchanged
  EXPECT_EQ(same.x, (std::vector<double>{0, 1, 2}));

  // A long run (200k intervals, ~2.8 h at 20 Hz) stays small; a short one is kept at full resolution.
  const size_t small = report_html(synthetic_result(2000)).size();
  const size_t big = report_html(synthetic_result(200000)).size();
  EXPECT_LT(big, 3u * 1024 * 1024);
  EXPECT_LT(big, small * 3);
  std::printf("report size: 2000 intervals %zu bytes, 200000 intervals %zu bytes\n", small, big);
}

// The time offset over windows (issue 28.3): the windows with their sigmas, the time model's line
// (the applied drift about time_reference_s) and the step the windows' test warned of, in ms
// against seconds after the first pose; and the specific-force plots (issue 29) per IMU axis.
CalibrationResult result_with_windows_and_specific_force() {
  CalibrationResult r = synthetic_result(400);
  r.trajectory.first_ns = 1'000'000'000'000LL;  // 1000 s
  r.time_offset_s = 0.010;
  r.clock_drift_ppm = 200.0;
  r.time_reference_s = 1150.0;
  for (int k = 0; k < 12; ++k) {
    const double t = 1012.5 + 25.0 * k;
    r.alignment.windows.push_back({t, 0.010 + 200e-6 * (t - 1150.0) + (k >= 6 ? 0.005 : 0.0), 0.0004});
  }
  r.alignment.drift_estimate_ppm = 200.0;
  r.alignment.drift_sigma_ppm = 3.0;
  r.alignment.drift_note = "windows give 200 +- 3 ppm; estimated";
  r.alignment.step_found = true;
  r.alignment.step_t_s = 1150.0;
  r.alignment.step_s = 0.005;
  for (size_t i = 0; i < 300; ++i) {
    const double t = 0.1 * static_cast<double>(i);
    r.specific_force.t_s.push_back(t);
    r.specific_force.accelerometer_mps2.push_back(Eigen::Vector3d(std::sin(t), std::cos(t), 9.81));
    r.specific_force.trajectory_mps2.push_back(Eigen::Vector3d(std::sin(t) + 0.01, std::cos(t), 9.8));
  }
  r.specific_force.smoothing_half_width_s = 0.2;
  for (auto& q : r.interval_residuals) q.rotation_threshold_deg = 0.03;
  r.options["loss_scale"] = 3.0;
  r.options["loss"] = "huber";
  return r;
}

// A number array of the embedded JSON under "key": [...] (the first such key after `after`).
std::vector<double> json_numbers(const std::string& json, const std::string& key, const std::string& after = "") {
  const size_t from = after.empty() ? 0 : json.find("\"" + after + "\"");
  const size_t a = json.find("\"" + key + "\":[", from == std::string::npos ? 0 : from);
  std::vector<double> out;
  if (a == std::string::npos) return out;
  const size_t b = json.find(']', a);
  std::stringstream ss(json.substr(a + key.size() + 4, b - a - key.size() - 4));
  std::string item;
  while (std::getline(ss, item, ',')) out.push_back(item == "null" ? std::nan("") : std::stod(item));
  return out;
}

TEST(ReportHtml, OffsetWindowsPlotShowsWindowsLineAndStep) {
  const CalibrationResult r = result_with_windows_and_specific_force();
  const std::string html = report_html(r);
  const std::string json = json_blob(html);
  ASSERT_TRUE(nlohmann::json::accept(json));
  EXPECT_NE(html.find("id=\"p-windows\""), std::string::npos);
  EXPECT_NE(html.find("data-expected=\"15\""), std::string::npos);  // 11 + windows + 3 specific force
  const std::vector<double> t = json_numbers(json, "t", "windows"), ms = json_numbers(json, "offset_ms", "windows");
  const std::vector<double> sigma = json_numbers(json, "sigma_ms"), model = json_numbers(json, "model_ms");
  ASSERT_EQ(t.size(), 12u);
  ASSERT_EQ(ms.size(), 12u);
  ASSERT_EQ(sigma.size(), 12u);
  ASSERT_EQ(model.size(), 12u);
  for (size_t k = 0; k < 12; ++k) {
    EXPECT_NEAR(t[k], 12.5 + 25.0 * static_cast<double>(k), 1e-6);  // seconds after the first pose
    EXPECT_NEAR(sigma[k], 0.4, 1e-9);
    // The line: time_offset_s + drift (t - time_reference_s), ms.
    EXPECT_NEAR(model[k], 10.0 + 0.2 * (t[k] + 1000.0 - 1150.0), 1e-6);
    EXPECT_NEAR(ms[k] - model[k], k >= 6 ? 5.0 : 0.0, 1e-6);
  }
  EXPECT_NE(json.find("\"step\":{\"t\":150,\"ms\":5}"), std::string::npos) << json.substr(json.find("\"windows\""));
  // The drift applied: no separate "own line" (all null).
  for (double v : json_numbers(json, "own_line_ms")) EXPECT_TRUE(std::isnan(v));
  EXPECT_NE(html.find("clock_drift_ppm = 200"), std::string::npos);
  EXPECT_NE(html.find("Red: the step the windows' test found, 5 ms (warned)"), std::string::npos);

  // Drift held: the model is the constant offset, the windows' own line is dashed beside it.
  CalibrationResult held = r;
  held.clock_drift_ppm = 0;
  held.alignment.step_found = false;
  const std::string hj = json_blob(report_html(held));
  for (double v : json_numbers(hj, "model_ms")) EXPECT_NEAR(v, 10.0, 1e-9);
  const std::vector<double> own = json_numbers(hj, "own_line_ms");
  ASSERT_EQ(own.size(), 12u);
  EXPECT_NEAR(own[11] - own[0], 0.2 * 25.0 * 11, 1e-6);  // 200 ppm over 275 s
  EXPECT_EQ(hj.find("\"step\""), std::string::npos);
}

TEST(ReportHtml, SpecificForceAndRobustThresholdAreInThePage) {
  const CalibrationResult r = result_with_windows_and_specific_force();
  const std::string html = report_html(r);
  const std::string json = json_blob(html);
  for (const char* id : {"p-sf-x", "p-sf-y", "p-sf-z"}) EXPECT_NE(html.find(id), std::string::npos) << id;
  EXPECT_EQ(json_numbers(json, "ax", "sf").size(), 300u);
  EXPECT_EQ(json_numbers(json, "tz", "sf").size(), 300u);
  EXPECT_NEAR(json_numbers(json, "tz", "sf")[0], 9.8, 1e-9);
  // The robust loss's threshold per interval, and what the outlier flag means.
  const std::vector<double> thr = json_numbers(json, "threshold", "rot");
  ASSERT_EQ(thr.size(), 400u);
  EXPECT_NEAR(thr[0], 0.03, 1e-12);
  EXPECT_NE(html.find("loss_scale = 3 sigma (loss huber)"), std::string::npos);
  EXPECT_NE(html.find("the loss down-weights them, none is removed"), std::string::npos);
  // "after" is drawn on top of a wide "before" (report.js: series order and widths).
  const size_t before = html.find("line(\"before (initial guess)\", C.beforeWide, {width: 4})");
  const size_t after = html.find("line(\"after (solution)\", C.after)");
  EXPECT_NE(before, std::string::npos);
  EXPECT_NE(after, std::string::npos);
  EXPECT_LT(before, after);
}

// rejected_pose_t_s lists the first 100 stamps: a cut list says so (comment and key).
TEST(ReportYaml, RejectedPoseStampsSayWhenCut) {
  CalibrationResult r = synthetic_result(10);
  for (int k = 0; k < 157; ++k) r.alignment.rejected_pose_t_s.push_back(0.5 * k);
  r.alignment.rejected_poses = 157;
  const std::string y = calibration_yaml(r);
  EXPECT_NE(y.find("the first 100 of 157"), std::string::npos);
  EXPECT_NE(y.find("rejected_pose_t_s_listed_of: [100, 157]"), std::string::npos);
  EXPECT_NE(report_html(r).find("the first 10 of 157 here"), std::string::npos);
  r.alignment.rejected_pose_t_s.resize(20);
  r.alignment.rejected_poses = 20;
  const std::string short_list = calibration_yaml(r);
  EXPECT_EQ(short_list.find("the first"), std::string::npos);
  EXPECT_NE(short_list.find("rejected_pose_t_s_listed_of: [20, 20]"), std::string::npos);
}

// The specific force the trajectory predicts at the true calibration matches the accelerometer on
// a simulation (pipeline/aligned_outputs.hpp), to the pose noise; without noise a lever arm 1 cm
// off, a scale 2 % off or an offset 5 ms off stands out against what is left at the truth (the
// slerp between 20 Hz poses and the sum over 200 Hz samples standing in for the hat's integral).
struct SpecificForceCheck {
  sim::SimConfig config;
  sim::SimDataset data;
  CalibrationResult truth;
};

SpecificForceCheck specific_force_check(double position_noise_m, double rotation_noise_deg,
                                        double outlier_fraction = 0) {
  SpecificForceCheck c;
  c.config = sim::preset("full");
  c.config.duration_s = 30;
  c.config.camera.time_offset_s = 0.012;
  c.config.camera.clock_offset_s = 5.0;
  c.config.camera.position_noise_m = position_noise_m;
  c.config.camera.rotation_noise_deg = rotation_noise_deg;
  if (position_noise_m == 0) c.config.imu.accel_noise_density_mps2_sqrthz = 0;  // the noise-free check
  c.config.camera.outlier_fraction = outlier_fraction;
  c.config.trajectory_world.scale = 2.0;
  c.config.trajectory_world.rotation_rad = Eigen::Vector3d(0.3, -0.2, 1.0);
  c.data = sim::simulate(c.config);
  const sim::Truth& t = c.data.truth;
  CalibrationResult& r = c.truth;
  r.q_imu_cam = t.q_imu_cam;
  r.p_imu_cam_m = t.p_imu_cam_m;
  r.time_offset_s = t.time_offset_s;
  r.clock_offset_s = t.clock_offset_s;
  r.time_reference_s = 1e-9 * static_cast<double>(t.time_reference_ns);
  r.accel_bias_mps2 = t.accel_bias_mps2;
  r.gravity_world_mps2 = t.gravity_world_mps2;
  r.scale = t.scale;
  r.step2.interval_s = 0.2;
  return c;
}

// rms over the rows of |trajectory - accelerometer| (and of |accelerometer| in `signal`).
double specific_force_rms_difference(const SpecificForceCheck& c, const CalibrationResult& x,
                                     double* signal = nullptr) {
  CalibrationResult y = x;
  fill_specific_force(c.data.imu, c.data.trajectory, y);
  EXPECT_GT(y.specific_force.t_s.size(), 200u);
  double diff = 0, sig = 0;
  for (size_t i = 0; i < y.specific_force.t_s.size(); ++i) {
    diff += (y.specific_force.trajectory_mps2[i] - y.specific_force.accelerometer_mps2[i]).squaredNorm();
    sig += y.specific_force.accelerometer_mps2[i].squaredNorm();
  }
  const double n = std::max<double>(1, static_cast<double>(y.specific_force.t_s.size()));
  if (signal) *signal = std::sqrt(sig / n);
  return std::sqrt(diff / n);
}

TEST(ReportSeries, SpecificForceAgreesAtTheTruth) {
  const SpecificForceCheck noisy = specific_force_check(0.001, 0.02);  // the simulator's defaults
  double signal = 0;
  const double at_truth = specific_force_rms_difference(noisy, noisy.truth, &signal);
  EXPECT_NEAR(signal, 9.81, 2.0);
  // Noise: the second difference of positions with per-axis noise sigma_p over h = 0.2 s has
  // sqrt(6) sigma_p / h^2 per axis (sqrt(18) sigma_p / h^2 as a norm, 0.106 m/s^2 at 1 mm); the
  // accelerometer's white noise averaged under the hat is ~0.005 m/s^2. Twice that bounds it.
  const double h = noisy.truth.step2.interval_s;
  EXPECT_LT(at_truth, 2 * std::sqrt(18.0) * noisy.config.camera.position_noise_m / (h * h));

  const SpecificForceCheck clean = specific_force_check(0.0, 0.0);
  const double clean_truth = specific_force_rms_difference(clean, clean.truth);
  CalibrationResult lever = clean.truth;
  *lever.p_imu_cam_m += Eigen::Vector3d(0.01, 0, 0);
  CalibrationResult scale = clean.truth;
  scale.scale *= 1.02;
  CalibrationResult late = clean.truth;
  late.time_offset_s += 0.005;
  const double off_lever = specific_force_rms_difference(clean, lever);
  const double off_scale = specific_force_rms_difference(clean, scale);
  const double off_time = specific_force_rms_difference(clean, late);
  std::printf(
      "specific force rms |trajectory - accelerometer| [m/s^2]: 1 mm noise at the truth %.4f; noise-free: truth "
      "%.5f, lever +1 cm %.5f, scale +2 %% %.5f, offset +5 ms %.5f\n",
      at_truth, clean_truth, off_lever, off_scale, off_time);
  EXPECT_GT(off_lever, 3 * clean_truth);
  EXPECT_GT(off_scale, 3 * clean_truth);
  EXPECT_GT(off_time, 3 * clean_truth);
  // Glitch poses (2 %, each 10 deg and 0.5 m off) are left out as the run left them out
  // (alignment.rejected_pose_t_s): then the bound above holds; with them in it does not.
  const SpecificForceCheck glitchy = specific_force_check(0.001, 0.02, 0.02);
  ASSERT_FALSE(glitchy.data.truth.outlier_indices.empty());
  const auto& poses = glitchy.data.trajectory.poses;
  CalibrationResult rejected = glitchy.truth;
  for (size_t k : glitchy.data.truth.outlier_indices)
    rejected.alignment.rejected_pose_t_s.push_back(1e-9 * static_cast<double>(poses[k].t_ns - poses.front().t_ns));
  std::sort(rejected.alignment.rejected_pose_t_s.begin(), rejected.alignment.rejected_pose_t_s.end());
  const double with_glitches = specific_force_rms_difference(glitchy, glitchy.truth);
  const double without_glitches = specific_force_rms_difference(glitchy, rejected);
  std::printf("with %zu glitch poses: %.4f in, %.4f left out\n", glitchy.data.truth.outlier_indices.size(),
              with_glitches, without_glitches);
  EXPECT_LT(without_glitches, 2 * std::sqrt(18.0) * noisy.config.camera.position_noise_m / (h * h));
  EXPECT_GT(with_glitches, 2 * without_glitches);
  // A second of dropped poses: no row spans it (the orientation across it is unknown), the rest agree.
  SpecificForceCheck gap = clean;
  auto& gp = gap.data.trajectory.poses;
  const int64_t gap_from_ns = gp[200].t_ns, gap_to_ns = gp[220].t_ns;
  gp.erase(gp.begin() + 200, gp.begin() + 220);
  const double with_gap = specific_force_rms_difference(gap, gap.truth);
  std::printf("a second of dropped poses: %.5f\n", with_gap);
  EXPECT_LT(with_gap, 1.5 * clean_truth);
  CalibrationResult gap_rows = gap.truth;
  fill_specific_force(gap.data.imu, gap.data.trajectory, gap_rows);
  const double t_first_s = 1e-9 * static_cast<double>(gap.data.imu.samples.front().t_ns);
  for (double t : gap_rows.specific_force.t_s) {
    const double t_cam_s = t + t_first_s - gap.truth.clock_offset_s - gap.truth.time_offset_s;
    EXPECT_FALSE(t_cam_s > 1e-9 * static_cast<double>(gap_from_ns) && t_cam_s < 1e-9 * static_cast<double>(gap_to_ns))
        << t;
  }
  // A rotation-only result has no such series.
  CalibrationResult rot_only = clean.truth;
  rot_only.p_imu_cam_m.reset();
  fill_specific_force(clean.data.imu, clean.data.trajectory, rot_only);
  EXPECT_TRUE(rot_only.specific_force.t_s.empty());
}

bool have_chromium() {
  return std::system(
             "command -v chromium >/dev/null 2>&1 || command -v chromium-browser >/dev/null 2>&1 || "
             "command -v google-chrome >/dev/null 2>&1") == 0;
}

std::string run(const std::string& cmd, int& status) {
  std::string out;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) {
    status = -1;
    return out;
  }
  std::array<char, 4096> buf{};
  while (fgets(buf.data(), static_cast<int>(buf.size()), p)) out += buf.data();
  status = pclose(p);
  return out;
}

// The bundled sample's report rendered in headless Chromium: every plot drew (its canvas shows a
// series colour) and the page raised no JavaScript error.
TEST(ReportHtmlBrowser, SampleReportDrawsEveryPlot) {
  if (!have_chromium()) GTEST_SKIP() << "chromium not installed (apt-get install -y chromium)";
  CalibrateConfig config = load_calibrate_config(test::data_dir() + "/calibrate.yaml");
  const CalibrationResult r = calibrate(config);
  ASSERT_FALSE(r.rates.t_s.empty());
  const std::string dir = test::make_temp_dir("report_browser");
  const std::string html_path = dir + "/report.html", png_path = dir + "/report.png";
  {
    std::ofstream f(html_path, std::ios::binary);
    f << report_html(r);
  }
  int status = 0;
  const std::string out =
      run("sh '" + test::source_dir() + "/tests/report/render_report.sh' '" + html_path + "' '" + png_path + "' 2>&1",
          status);
  std::printf("%s", out.c_str());
  std::printf("report: %s\nscreenshot artifact: %s\n", html_path.c_str(), png_path.c_str());
  std::smatch m;
  ASSERT_TRUE(std::regex_search(out, m, std::regex(R"(plots=(\d+) nonempty=(\d+) errors=(\d+) expected=(\d+))")))
      << out;
  const int plots = std::stoi(m[1]), nonempty = std::stoi(m[2]), errors = std::stoi(m[3]), expected = std::stoi(m[4]);
  EXPECT_EQ(errors, 0) << out;
  EXPECT_GE(plots, 9) << out;  // 5 rate plots, correlation, 2 rotation residual plots, excitation (+2 step 2)
  // The plot groups of issues 28 and 29 drew too: the offset over windows, the specific force per
  // axis (the sample is a full run), and the rotation residuals with the threshold.
  ASSERT_FALSE(r.alignment.windows.empty());
  ASSERT_FALSE(r.specific_force.t_s.empty());
  ASSERT_TRUE(std::regex_search(out, m, std::regex(R"(drawn=(\S*))"))) << out;
  const std::string drawn = "," + m[1].str() + ",";
  for (const char* name :
       {"offset_windows", "specific_force_x", "specific_force_y", "specific_force_z", "rot_residual"})
    EXPECT_NE(drawn.find(std::string(",") + name + ","), std::string::npos) << name << " in " << out;
  EXPECT_EQ(plots, expected) << out;
  EXPECT_EQ(nonempty, plots) << out;
  EXPECT_EQ(WEXITSTATUS(status), 0) << out;
  EXPECT_TRUE(fs::exists(png_path) && fs::file_size(png_path) > 10000) << png_path;
}

}  // namespace
}  // namespace camimu
