#include "camimu/sync/time_alignment.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "camimu/core/errors.hpp"
#include "camimu/core/log.hpp"
#include "camimu/lie/so3.hpp"

namespace camimu {
namespace {

struct CameraRates {
  std::vector<double> t_s;     // midpoint stamps, seconds relative to t0
  std::vector<double> rate;    // |omega| rad/s
  std::vector<double> half_window_s;
};

// Cumulative integral of the gyro vector (trapezoid), so that a window mean is O(1) after lookup.
struct GyroIntegral {
  std::vector<double> t_s;
  std::vector<Eigen::Vector3d> cum;
  Eigen::Vector3d at(double t, size_t& hint) const {
    if (t <= t_s.front()) return cum.front();
    if (t >= t_s.back()) return cum.back();
    while (hint + 1 < t_s.size() && t_s[hint + 1] <= t) ++hint;
    while (hint > 0 && t_s[hint] > t) --hint;
    const double u = (t - t_s[hint]) / (t_s[hint + 1] - t_s[hint]);
    return (1.0 - u) * cum[hint] + u * cum[hint + 1];
  }
};

double pearson(const std::vector<double>& a, const std::vector<double>& b) {
  const size_t n = a.size();
  if (n < 3) return 0.0;
  double ma = 0, mb = 0;
  for (size_t i = 0; i < n; ++i) {
    ma += a[i];
    mb += b[i];
  }
  ma /= n;
  mb /= n;
  double sab = 0, saa = 0, sbb = 0;
  for (size_t i = 0; i < n; ++i) {
    const double da = a[i] - ma, db = b[i] - mb;
    sab += da * db;
    saa += da * da;
    sbb += db * db;
  }
  if (saa <= 0 || sbb <= 0) return 0.0;
  return sab / std::sqrt(saa * sbb);
}

// Correlation of camera rates against the gyro box-filtered at t + offset (relative seconds).
double score(const CameraRates& cam, const GyroIntegral& gyro, double offset_s, std::vector<double>& a,
             std::vector<double>& b) {
  a.clear();
  b.clear();
  size_t hint = 0;
  const double t_lo = gyro.t_s.front(), t_hi = gyro.t_s.back();
  for (size_t k = 0; k < cam.t_s.size(); ++k) {
    const double t = cam.t_s[k] + offset_s;
    const double h = cam.half_window_s[k];
    if (t - h < t_lo || t + h > t_hi) continue;
    const Eigen::Vector3d lo = gyro.at(t - h, hint);
    const Eigen::Vector3d hi = gyro.at(t + h, hint);
    a.push_back(cam.rate[k]);
    b.push_back(((hi - lo) / (2.0 * h)).norm());
  }
  // Require a reasonable overlap so edge offsets with a handful of pairs do not win.
  if (a.size() < std::max<size_t>(10, cam.t_s.size() / 4)) return -2.0;
  return pearson(a, b);
}

struct Search {
  std::vector<double> offsets, values;
  size_t best = 0;
};

Search grid_search(const CameraRates& cam, const GyroIntegral& gyro, double lo, double hi, double step) {
  Search s;
  std::vector<double> a, b;
  a.reserve(cam.t_s.size());
  b.reserve(cam.t_s.size());
  const long n = static_cast<long>(std::floor((hi - lo) / step)) + 1;
  for (long i = 0; i < n; ++i) {
    const double d = lo + step * static_cast<double>(i);
    s.offsets.push_back(d);
    s.values.push_back(score(cam, gyro, d, a, b));
    if (s.values.back() > s.values[s.best]) s.best = s.values.size() - 1;
  }
  return s;
}

}  // namespace

TimeAlignment align_time(const std::vector<ImuSample>& imu, const std::vector<StampedPose>& poses,
                         const TimeAlignmentOptions& options) {
  if (imu.size() < 10) throw CalibrationError("time alignment needs at least 10 IMU samples");
  if (poses.size() < 10) throw CalibrationError("time alignment needs at least 10 camera poses");
  TimeAlignment out;
  // Work in seconds relative to the first IMU sample (doubles are exact enough over hours).
  const int64_t t0_imu = imu.front().t_ns;
  const int64_t t0_cam = poses.front().t_ns;

  GyroIntegral gyro;
  gyro.t_s.reserve(imu.size());
  gyro.cum.reserve(imu.size());
  gyro.t_s.push_back(0.0);
  gyro.cum.push_back(Eigen::Vector3d::Zero());
  for (size_t k = 1; k < imu.size(); ++k) {
    const double dt = 1e-9 * static_cast<double>(imu[k].t_ns - imu[k - 1].t_ns);
    gyro.t_s.push_back(1e-9 * static_cast<double>(imu[k].t_ns - t0_imu));
    gyro.cum.push_back(gyro.cum.back() + 0.5 * dt * (imu[k].gyro_radps + imu[k - 1].gyro_radps));
  }

  // Camera rates, stamps relative to the camera's own first stamp.
  CameraRates cam;
  for (size_t k = 0; k + 1 < poses.size(); ++k) {
    const double dt = 1e-9 * static_cast<double>(poses[k + 1].t_ns - poses[k].t_ns);
    if (dt <= 0) continue;
    const double angle = lie::log_q(poses[k].q_world_cam.conjugate() * poses[k + 1].q_world_cam).norm();
    cam.t_s.push_back(1e-9 * static_cast<double>(poses[k].t_ns - t0_cam) + 0.5 * dt);
    cam.rate.push_back(angle / dt);
    cam.half_window_s.push_back(0.5 * dt);
  }

  std::vector<double> steps;
  for (size_t k = 1; k < std::min<size_t>(imu.size(), 2001); ++k)
    steps.push_back(1e-9 * static_cast<double>(imu[k].t_ns - imu[k - 1].t_ns));
  std::nth_element(steps.begin(), steps.begin() + steps.size() / 2, steps.end());
  const double imu_period_s = steps[steps.size() / 2];
  const double step = options.grid_step_s > 0 ? options.grid_step_s : imu_period_s;

  // Base offset (relative-seconds frame): the camera's relative time + base = IMU's relative time.
  // With the same clock, base = t0_cam - t0_imu.
  double base_s = 1e-9 * static_cast<double>(t0_cam - t0_imu);
  const double cam_span_s = cam.t_s.back();
  const double imu_span_s = gyro.t_s.back();
  const double overlap_s = std::min(base_s + cam_span_s, imu_span_s) - std::max(base_s, 0.0);
  auto ranges = [&]() {
    std::ostringstream m;
    m.setf(std::ios::fixed);
    m.precision(3);
    m << "camera stamps [" << 1e-9 * static_cast<double>(t0_cam) << ", " << 1e-9 * static_cast<double>(poses.back().t_ns)
      << "] s and IMU stamps [" << 1e-9 * static_cast<double>(t0_imu) << ", " << 1e-9 * static_cast<double>(imu.back().t_ns)
      << "] s overlap by " << std::max(0.0, overlap_s) << " s";
    return m.str();
  };
  // Streams that overlap, but by too little to calibrate, are an input problem; only streams that
  // do not overlap at all are taken to be on different clock bases.
  constexpr double kMinOverlapS = 3.0;
  if (overlap_s > 0 && overlap_s < kMinOverlapS && overlap_s < 0.5 * std::min(cam_span_s, imu_span_s))
    throw InputError(ranges() + "; at least " + std::to_string(static_cast<int>(kMinOverlapS)) +
                     " s of common time are needed");
  if (overlap_s <= 0) {
    std::ostringstream msg;
    msg << ranges();
    if (!options.detect_clock_offset) throw InputError(msg.str() + "; the streams do not share a clock");
    log::info(msg.str() + ": searching the whole span for a clock-base shift");
    // Coarse search over every shift that keeps at least a quarter of the camera inside the IMU.
    const double lo = -0.75 * cam_span_s;
    const double hi = imu_span_s - 0.25 * cam_span_s;
    const double coarse_step = std::max(step, (hi - lo) / 20000.0);
    Search coarse = grid_search(cam, gyro, lo, hi, coarse_step);
    if (coarse.values[coarse.best] < 0.3)
      throw CalibrationError(msg.str() + ", and no clock-base shift makes the angular rates agree");
    // Total shift in absolute terms: t_imu = t_cam + total.
    const double total_s = coarse.offsets[coarse.best] + 1e-9 * static_cast<double>(t0_imu - t0_cam);
    out.clock_offset_s = std::round(total_s);
    base_s = out.clock_offset_s + 1e-9 * static_cast<double>(t0_cam - t0_imu);
  }

  // Fine search around the base, then parabola refinement.
  const double w = options.search_window_s;
  // Coarse pass at 4 grid steps over the whole window (the box-filtered rate norms are smooth at
  // that scale), then the fine grid over +-8 steps around the coarse peak.
  const Search coarse = grid_search(cam, gyro, base_s - w, base_s + w, 4 * step);
  if (coarse.values[coarse.best] <= -2.0)
    throw CalibrationError("camera and IMU stamps do not overlap enough to align them");
  const double centre = coarse.offsets[coarse.best];
  const Search fine = grid_search(cam, gyro, std::max(base_s - w, centre - 8 * step),
                                  std::min(base_s + w, centre + 8 * step), step);
  const size_t b = fine.best;
  double delta = 0.0;
  if (b > 0 && b + 1 < fine.values.size()) {
    const double ym = fine.values[b - 1], y0 = fine.values[b], yp = fine.values[b + 1];
    const double den = ym - 2 * y0 + yp;
    if (den < 0) delta = std::clamp(0.5 * (ym - yp) / den, -0.5, 0.5);
  }
  if (coarse.best == 0 || coarse.best + 1 == coarse.values.size())
    out.warnings.push_back("time-offset correlation peak lies at the edge of the search window (+-" +
                           std::to_string(w) + " s); widen it with time_offset.search_window_s");
  out.time_offset_s = fine.offsets[b] + delta * step - base_s;
  out.peak_correlation = fine.values[b];
  // Second peak: best coarse value outside the main lobe (where the curve first drops by half).
  const size_t cb = coarse.best;
  size_t lo_i = cb, hi_i = cb;
  const double half = 0.5 * coarse.values[cb];
  while (lo_i > 0 && coarse.values[lo_i] > half) --lo_i;
  while (hi_i + 1 < coarse.values.size() && coarse.values[hi_i] > half) ++hi_i;
  double second = -1.0;
  for (size_t i = 0; i < coarse.values.size(); ++i)
    if (i < lo_i || i > hi_i) second = std::max(second, coarse.values[i]);
  out.second_peak_correlation = second;
  out.weak_peak = out.peak_correlation < 0.5 || second > 0.9 * out.peak_correlation;
  if (out.weak_peak) {
    std::ostringstream m;
    m << "weak or ambiguous time-offset correlation peak (" << out.peak_correlation << ", second "
      << second << "); the time offset may be wrong";
    out.warnings.push_back(m.str());
  }
  for (size_t i = 0; i < coarse.offsets.size(); ++i) {
    out.curve_offsets_s.push_back(coarse.offsets[i] - base_s);
    out.curve_correlation.push_back(std::max(-1.0, coarse.values[i]));
  }
  return out;
}

}  // namespace camimu
