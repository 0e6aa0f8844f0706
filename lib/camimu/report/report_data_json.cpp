// report.html's embedded plot data (report_data_json.hpp).
#include "camimu/report/report_data_json.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "camimu/core/version.hpp"
#include "camimu/report/document.hpp"

namespace camimu {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The data are one document tree (report/document.hpp), written as JSON for a <script> element.
using doc::Builder;

// key: [v...], each at `digits` significant digits.
void numbers(Builder& b, const std::string& key, const std::vector<double>& v, int digits) {
  b << YAML::Key << key << YAML::Value << doc::Reals{v, digits};
}

// Plot data.
void put_decimated(Builder& b, const Decimated& d, const std::vector<std::string>& names) {
  numbers(b, "t", d.x, 8);
  for (size_t i = 0; i < names.size(); ++i) {
    numbers(b, names[i], d.series[i], 5);
  }
}

// Log-spaced histogram of before/after rotation residual norms; outliers counted separately.
void put_histogram(Builder& b, const std::vector<IntervalResidual>& rows) {
  std::vector<double> all;
  for (const auto& q : rows) {
    all.push_back(q.rotation_before_deg.norm());
    all.push_back(q.rotation_after_deg.norm());
  }
  double lo = std::numeric_limits<double>::infinity(), hi = 0;
  for (double v : all)
    if (std::isfinite(v) && v > 0) {
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  if (!std::isfinite(lo) || hi <= 0) {
    lo = 1e-3;
    hi = 1;
  }
  lo = std::max(lo, hi * 1e-6);
  if (hi <= lo) hi = lo * 10;
  const int bins = 40;
  const double l0 = std::log10(lo), l1 = std::log10(hi);
  const double w = (l1 - l0) / bins;
  auto bin_of = [&](double v) {
    if (!(v > 0)) return 0;
    const int k = static_cast<int>(std::floor((std::log10(v) - l0) / w));
    return std::clamp(k, 0, bins - 1);
  };
  std::vector<double> before(bins, 0), after(bins, 0), outliers(bins, 0), centers(bins), edges(bins + 1);
  for (int k = 0; k <= bins; ++k) edges[k] = std::pow(10.0, l0 + w * k);
  for (int k = 0; k < bins; ++k) centers[k] = std::pow(10.0, l0 + w * (k + 0.5));
  for (const auto& q : rows) {
    before[bin_of(q.rotation_before_deg.norm())] += 1;
    after[bin_of(q.rotation_after_deg.norm())] += 1;
    if (q.outlier) outliers[bin_of(q.rotation_after_deg.norm())] += 1;
  }
  std::vector<double> idx(bins);
  for (int k = 0; k < bins; ++k) idx[k] = k;
  b << YAML::Key << "hist" << YAML::Value << YAML::BeginMap;
  numbers(b, "i", idx, 4);
  numbers(b, "centers", centers, 4);
  numbers(b, "edges", edges, 4);
  numbers(b, "before", before, 10);
  numbers(b, "after", after, 10);
  numbers(b, "outliers", outliers, 10);
  b << YAML::EndMap;
}

// (1), (3) angular rates, one row per camera interval.
void put_rates(Builder& b, const RateSeries& s, const HtmlReportOptions& o) {
  const size_t n = s.t_s.size();
  std::vector<std::vector<double>> cols(10, std::vector<double>(n, kNaN));
  auto at = [&](const auto& v, size_t i) { return i < v.size(); };
  for (size_t i = 0; i < n; ++i) {
    if (at(s.gyro_norm_at_raw_stamps_radps, i)) cols[0][i] = s.gyro_norm_at_raw_stamps_radps[i];
    if (at(s.camera_norm_unaligned_radps, i)) cols[1][i] = s.camera_norm_unaligned_radps[i];
    if (at(s.gyro_radps, i)) {
      cols[2][i] = s.gyro_radps[i].norm();
      for (int a = 0; a < 3; ++a) cols[4 + a][i] = s.gyro_radps[i][a];
    }
    if (at(s.camera_radps, i)) {
      cols[3][i] = s.camera_radps[i].norm();
      for (int a = 0; a < 3; ++a) cols[7 + a][i] = s.camera_radps[i][a];
    }
  }
  b << YAML::Key << "rates" << YAML::Value << YAML::BeginMap;
  b << YAML::Key << "n" << YAML::Value << n;
  put_decimated(b, decimate_min_max(s.t_s, cols, o.max_buckets),
                {"gyro_raw", "cam_raw", "gyro", "cam", "gx", "gy", "gz", "cx", "cy", "cz"});
  b << YAML::EndMap;
}

// (2) correlation curve.
void put_correlation(Builder& b, const CalibrationResult::TimeAlignmentInfo& a) {
  b << YAML::Key << "corr" << YAML::Value << YAML::BeginMap;
  numbers(b, "x", a.curve_offsets_s, 8);
  numbers(b, "y", a.curve_correlation, 6);
  b << YAML::Key << "second_peak" << YAML::Value << doc::Real{a.second_peak_correlation, 6};
  b << YAML::Key << "weak" << YAML::Value << a.weak_peak;
  b << YAML::Key << "window_s" << YAML::Value << doc::Real{a.search_window_s, 8};
  b << YAML::EndMap;
}

// (4) rotation residuals over time, the outliers among them, and their histogram.
void put_rotation_residuals(Builder& b, const std::vector<IntervalResidual>& rows, const HtmlReportOptions& o) {
  std::vector<double> t;
  std::vector<std::vector<double>> cols(3);
  std::vector<double> ot, ov;
  size_t outliers = 0;
  for (const auto& q : rows) {
    t.push_back(q.t_s);
    cols[0].push_back(q.rotation_before_deg.norm());
    cols[1].push_back(q.rotation_after_deg.norm());
    cols[2].push_back(q.rotation_threshold_deg);
    if (q.outlier) {
      ++outliers;
      if (ot.size() < o.max_outlier_markers) {
        ot.push_back(q.t_s);
        ov.push_back(q.rotation_after_deg.norm());
      }
    }
  }
  b << YAML::Key << "rot" << YAML::Value << YAML::BeginMap;
  b << YAML::Key << "n" << YAML::Value << rows.size();
  put_decimated(b, decimate_min_max(t, cols, o.max_buckets), {"before", "after", "threshold"});
  b << YAML::Key << "outliers" << YAML::Value << YAML::BeginMap;
  b << YAML::Key << "count" << YAML::Value << outliers;
  numbers(b, "t", ot, 8);
  numbers(b, "v", ov, 5);
  b << YAML::EndMap;
  b << YAML::EndMap;
  put_histogram(b, rows);
}

// (5) step-2 position and velocity residuals (norm and components), the rows that have them.
void put_step2_residuals(Builder& b, const std::vector<IntervalResidual>& rows, const HtmlReportOptions& o) {
  std::vector<double> t;
  std::vector<std::vector<double>> cols(8);
  for (const auto& q : rows) {
    if (!q.has_translation) continue;
    t.push_back(q.t_s);
    cols[0].push_back(q.position_after_m.norm());
    cols[4].push_back(q.velocity_after_mps.norm());
    for (int a = 0; a < 3; ++a) {
      cols[1 + a].push_back(q.position_after_m[a]);
      cols[5 + a].push_back(q.velocity_after_mps[a]);
    }
  }
  b << YAML::Key << "step2" << YAML::Value << YAML::BeginMap;
  b << YAML::Key << "n" << YAML::Value << t.size();
  put_decimated(b, decimate_min_max(t, cols, o.max_buckets), {"p", "px", "py", "pz", "v", "vx", "vy", "vz"});
  b << YAML::EndMap;
}

// (6) specific force, trajectory against accelerometer, per IMU axis.
void put_specific_force(Builder& b, const SpecificForceSeries& f, const HtmlReportOptions& o) {
  std::vector<std::vector<double>> cols(6);
  for (size_t i = 0; i < f.t_s.size(); ++i)
    for (int a = 0; a < 3; ++a) {
      cols[a].push_back(f.trajectory_mps2[i][a]);
      cols[3 + a].push_back(f.accelerometer_mps2[i][a]);
    }
  b << YAML::Key << "sf" << YAML::Value << YAML::BeginMap;
  b << YAML::Key << "n" << YAML::Value << f.t_s.size();
  put_decimated(b, decimate_min_max(f.t_s, cols, o.max_buckets), {"tx", "ty", "tz", "ax", "ay", "az"});
  b << YAML::EndMap;
}

// (7) the offset over windows [ms] against seconds after the first pose, the time model's line
// time_offset_s + clock_drift_ppm 1e-6 (t - time_reference_s) at the windows, and, when the drift
// is held, the windows' own line: their drift estimate through the weighted mean
//   o_ref = sum_k w_k (o_k - drift (t_k - t_ref)) / sum_k w_k,  w_k = 1 / sigma_k^2.
void put_windows(Builder& b, const CalibrationResult& r) {
  const auto& a = r.alignment;
  const double t0 = 1e-9 * static_cast<double>(r.trajectory.first_ns);
  const double model_drift = 1e-6 * r.clock_drift_ppm, own_drift = 1e-6 * a.drift_estimate_ppm;
  double sw = 0, swo = 0;
  for (const auto& w : a.windows)
    if (w.sigma_s > 0 && std::isfinite(w.sigma_s)) {
      sw += 1 / (w.sigma_s * w.sigma_s);
      swo += (w.offset_s - own_drift * (w.t_s - r.time_reference_s)) / (w.sigma_s * w.sigma_s);
    }
  const bool own_line = r.clock_drift_ppm == 0 && std::isfinite(own_drift) && sw > 0;
  std::vector<double> t, ms, sigma, model, own;
  for (const auto& w : a.windows) {
    t.push_back(w.t_s - t0);
    ms.push_back(1e3 * w.offset_s);
    sigma.push_back(1e3 * w.sigma_s);
    model.push_back(1e3 * (r.time_offset_s + model_drift * (w.t_s - r.time_reference_s)));
    own.push_back(own_line ? 1e3 * (swo / sw + own_drift * (w.t_s - r.time_reference_s)) : kNaN);
  }
  b << YAML::Key << "windows" << YAML::Value << YAML::BeginMap;
  numbers(b, "t", t, 8);
  numbers(b, "offset_ms", ms, 6);
  numbers(b, "sigma_ms", sigma, 4);
  numbers(b, "model_ms", model, 6);
  numbers(b, "own_line_ms", own, 6);
  b << YAML::Key << "drift_ppm" << YAML::Value << doc::Real{r.clock_drift_ppm, 6};
  if (a.step_found) {
    b << YAML::Key << "step" << YAML::Value << YAML::BeginMap;
    b << YAML::Key << "t" << YAML::Value << doc::Real{a.step_t_s - t0, 8};
    b << YAML::Key << "ms" << YAML::Value << doc::Real{1e3 * a.step_s, 4};
    b << YAML::EndMap;
  }
  b << YAML::EndMap;
}

// (8) excitation bars.
void put_excitation(Builder& b, const ObservabilityReport& ob) {
  b << YAML::Key << "excitation" << YAML::Value << YAML::BeginMap;
  auto v3 = [](const Eigen::Vector3d& v) { return std::vector<double>(v.data(), v.data() + 3); };
  numbers(b, "rotation_deg", v3(ob.rotation_excitation_deg), 6);
  numbers(b, "rate_rms_radps", v3(ob.angular_rate_rms_radps), 6);
  numbers(b, "accel_rms_radps2", v3(ob.angular_accel_rms_radps2), 6);
  b << YAML::EndMap;
}

}  // namespace

std::string report_data_json(const CalibrationResult& r, const HtmlReportOptions& o, const PlotPlan& plan) {
  Builder b;
  b << YAML::BeginMap;
  b << YAML::Key << "camimu_version" << YAML::Value << kVersion;
  b << YAML::Key << "status" << YAML::Value << status_name(r.status);
  b << YAML::Key << "expected_plots" << YAML::Value << plan.count();
  b << YAML::Key << "time_offset_s" << YAML::Value << doc::Real{r.time_offset_s, 12};
  b << YAML::Key << "coarse_time_offset_s" << YAML::Value << doc::Real{r.alignment.coarse_time_offset_s, 12};
  b << YAML::Key << "peak_correlation" << YAML::Value << doc::Real{r.alignment.peak_correlation, 8};
  if (plan.rates) put_rates(b, r.rates, o);
  if (plan.corr) put_correlation(b, r.alignment);
  if (plan.rot) put_rotation_residuals(b, r.interval_residuals, o);
  if (plan.step2) put_step2_residuals(b, r.interval_residuals, o);
  if (plan.excitation) put_excitation(b, r.observability);
  if (plan.specific_force) put_specific_force(b, r.specific_force, o);
  if (plan.windows) put_windows(b, r);
  b << YAML::EndMap;
  return doc::to_json(b.root(), 10, doc::JsonLayout::script);
}

}  // namespace camimu
