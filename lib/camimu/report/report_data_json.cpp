// report.html's embedded plot data (report_data_json.hpp).
#include "camimu/report/report_data_json.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "camimu/core/version.hpp"
#include "camimu/report/json_string.hpp"

namespace camimu {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Minimal JSON writer: commas and nesting handled here, strings escaped (including '<', '>' and
// '&' so the text can sit inside a <script> element), non-finite numbers written as null.
class Json {
 public:
  Json& begin_object() {
    prefix();
    out_ += '{';
    first_.push_back(true);
    return *this;
  }
  Json& end_object() {
    out_ += '}';
    first_.pop_back();
    return *this;
  }
  Json& begin_array() {
    prefix();
    out_ += '[';
    first_.push_back(true);
    return *this;
  }
  Json& end_array() {
    out_ += ']';
    first_.pop_back();
    return *this;
  }
  Json& key(const std::string& k) {
    prefix();
    quote(k);
    out_ += ':';
    after_key_ = true;
    return *this;
  }
  Json& str(const std::string& s) {
    prefix();
    quote(s);
    return *this;
  }
  Json& boolean(bool b) {
    prefix();
    out_ += b ? "true" : "false";
    return *this;
  }
  Json& null() {
    prefix();
    out_ += "null";
    return *this;
  }
  Json& num(double v, int digits = 10) {
    prefix();
    if (!std::isfinite(v)) {
      out_ += "null";
      return *this;
    }
    // std::to_chars with a precision prints exactly what "%.*g" prints, without printf's cost
    // (the plot data are ~10^5 numbers).
    char buf[40];
    const std::to_chars_result res = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, digits);
    out_.append(buf, res.ptr);
    return *this;
  }
  Json& integer(long long v) {
    prefix();
    out_ += std::to_string(v);
    return *this;
  }
  Json& numbers(const std::vector<double>& v, int digits) {
    begin_array();
    for (double d : v) num(d, digits);
    return end_array();
  }
  Json& vec3(const Eigen::Vector3d& v, int digits = 10) {
    begin_array();
    for (int i = 0; i < 3; ++i) num(v[i], digits);
    return end_array();
  }
  const std::string& text() const { return out_; }

 private:
  void prefix() {
    if (after_key_) {
      after_key_ = false;
      return;
    }
    if (!first_.empty()) {
      if (!first_.back()) out_ += ',';
      first_.back() = false;
    }
  }
  void quote(const std::string& s) { append_json_string(out_, s, true); }
  std::string out_;
  std::vector<bool> first_;
  bool after_key_ = false;
};

// Plot data.
void put_decimated(Json& j, const Decimated& d, const std::vector<std::string>& names) {
  j.key("t").numbers(d.x, 8);
  for (size_t i = 0; i < names.size(); ++i) j.key(names[i]).numbers(d.series[i], 5);
}

// Log-spaced histogram of before/after rotation residual norms; outliers counted separately.
void put_histogram(Json& j, const std::vector<IntervalResidual>& rows) {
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
    const int b = static_cast<int>(std::floor((std::log10(v) - l0) / w));
    return std::clamp(b, 0, bins - 1);
  };
  std::vector<double> before(bins, 0), after(bins, 0), outliers(bins, 0), centers(bins), edges(bins + 1);
  for (int b = 0; b <= bins; ++b) edges[b] = std::pow(10.0, l0 + w * b);
  for (int b = 0; b < bins; ++b) centers[b] = std::pow(10.0, l0 + w * (b + 0.5));
  for (const auto& q : rows) {
    before[bin_of(q.rotation_before_deg.norm())] += 1;
    after[bin_of(q.rotation_after_deg.norm())] += 1;
    if (q.outlier) outliers[bin_of(q.rotation_after_deg.norm())] += 1;
  }
  std::vector<double> idx(bins);
  for (int b = 0; b < bins; ++b) idx[b] = b;
  j.key("hist").begin_object();
  j.key("i").numbers(idx, 4);
  j.key("centers").numbers(centers, 4);
  j.key("edges").numbers(edges, 4);
  j.key("before").numbers(before, 10);
  j.key("after").numbers(after, 10);
  j.key("outliers").numbers(outliers, 10);
  j.end_object();
}

// (1), (3) angular rates, one row per camera interval.
void put_rates(Json& j, const RateSeries& s, const HtmlReportOptions& o) {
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
  j.key("rates").begin_object();
  j.key("n").integer(static_cast<long long>(n));
  put_decimated(j, decimate_min_max(s.t_s, cols, o.max_buckets),
                {"gyro_raw", "cam_raw", "gyro", "cam", "gx", "gy", "gz", "cx", "cy", "cz"});
  j.end_object();
}

// (2) correlation curve.
void put_correlation(Json& j, const CalibrationResult::TimeAlignmentInfo& a) {
  j.key("corr").begin_object();
  j.key("x").numbers(a.curve_offsets_s, 8);
  j.key("y").numbers(a.curve_correlation, 6);
  j.key("second_peak").num(a.second_peak_correlation, 6);
  j.key("weak").boolean(a.weak_peak);
  j.key("window_s").num(a.search_window_s, 8);
  j.end_object();
}

// (4) rotation residuals over time, the outliers among them, and their histogram.
void put_rotation_residuals(Json& j, const std::vector<IntervalResidual>& rows, const HtmlReportOptions& o) {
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
  j.key("rot").begin_object();
  j.key("n").integer(static_cast<long long>(rows.size()));
  put_decimated(j, decimate_min_max(t, cols, o.max_buckets), {"before", "after", "threshold"});
  j.key("outliers").begin_object();
  j.key("count").integer(static_cast<long long>(outliers));
  j.key("t").numbers(ot, 8);
  j.key("v").numbers(ov, 5);
  j.end_object();
  j.end_object();
  put_histogram(j, rows);
}

// (5) step-2 position and velocity residuals (norm and components), the rows that have them.
void put_step2_residuals(Json& j, const std::vector<IntervalResidual>& rows, const HtmlReportOptions& o) {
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
  j.key("step2").begin_object();
  j.key("n").integer(static_cast<long long>(t.size()));
  put_decimated(j, decimate_min_max(t, cols, o.max_buckets), {"p", "px", "py", "pz", "v", "vx", "vy", "vz"});
  j.end_object();
}

// (6) specific force, trajectory against accelerometer, per IMU axis.
void put_specific_force(Json& j, const SpecificForceSeries& f, const HtmlReportOptions& o) {
  std::vector<std::vector<double>> cols(6);
  for (size_t i = 0; i < f.t_s.size(); ++i)
    for (int a = 0; a < 3; ++a) {
      cols[a].push_back(f.trajectory_mps2[i][a]);
      cols[3 + a].push_back(f.accelerometer_mps2[i][a]);
    }
  j.key("sf").begin_object();
  j.key("n").integer(static_cast<long long>(f.t_s.size()));
  put_decimated(j, decimate_min_max(f.t_s, cols, o.max_buckets), {"tx", "ty", "tz", "ax", "ay", "az"});
  j.end_object();
}

// (7) the offset over windows [ms] against seconds after the first pose, the time model's line
// time_offset_s + clock_drift_ppm 1e-6 (t - time_reference_s) at the windows, and, when the drift
// is held, the windows' own line: their drift estimate through the weighted mean
//   o_ref = sum_k w_k (o_k - drift (t_k - t_ref)) / sum_k w_k,  w_k = 1 / sigma_k^2.
void put_windows(Json& j, const CalibrationResult& r) {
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
  j.key("windows").begin_object();
  j.key("t").numbers(t, 8);
  j.key("offset_ms").numbers(ms, 6);
  j.key("sigma_ms").numbers(sigma, 4);
  j.key("model_ms").numbers(model, 6);
  j.key("own_line_ms").numbers(own, 6);
  j.key("drift_ppm").num(r.clock_drift_ppm, 6);
  if (a.step_found) {
    j.key("step").begin_object();
    j.key("t").num(a.step_t_s - t0, 8);
    j.key("ms").num(1e3 * a.step_s, 4);
    j.end_object();
  }
  j.end_object();
}

// (8) excitation bars.
void put_excitation(Json& j, const ObservabilityReport& ob) {
  j.key("excitation").begin_object();
  j.key("rotation_deg").vec3(ob.rotation_excitation_deg, 6);
  j.key("rate_rms_radps").vec3(ob.angular_rate_rms_radps, 6);
  j.key("accel_rms_radps2").vec3(ob.angular_accel_rms_radps2, 6);
  j.end_object();
}

}  // namespace

std::string report_data_json(const CalibrationResult& r, const HtmlReportOptions& o, const PlotPlan& plan) {
  Json j;
  j.begin_object();
  j.key("camimu_version").str(kVersion);
  j.key("status").str(status_name(r.status));
  j.key("expected_plots").integer(plan.count());
  j.key("time_offset_s").num(r.time_offset_s, 12);
  j.key("coarse_time_offset_s").num(r.alignment.coarse_time_offset_s, 12);
  j.key("peak_correlation").num(r.alignment.peak_correlation, 8);
  if (plan.rates) put_rates(j, r.rates, o);
  if (plan.corr) put_correlation(j, r.alignment);
  if (plan.rot) put_rotation_residuals(j, r.interval_residuals, o);
  if (plan.step2) put_step2_residuals(j, r.interval_residuals, o);
  if (plan.excitation) put_excitation(j, r.observability);
  if (plan.specific_force) put_specific_force(j, r.specific_force, o);
  if (plan.windows) put_windows(j, r);
  j.end_object();
  return j.text();
}

}  // namespace camimu
