// Unit, gap and timing checks shared by the IMU readers (imu_checks.hpp).
#include "camimu/io/imu_checks.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "camimu/core/robust_stats.hpp"
#include "camimu/io/parse_util.hpp"

namespace camimu::io_detail {
namespace {
constexpr double kMaxPlausibleGyroRadps = 35.0;

}  // namespace

// Not logged here: the series carries its warnings to whoever prints them once (calibrate's
// result, inspect's summary); logging them too printed each twice (issue 29).
void add_imu_warning(ImuSeries& series, const std::string& message) { series.warnings.push_back(message); }

void check_imu_gaps(ImuSeries& s, const SampleLine& line_of, double max_gap_periods, int64_t median_step_ns) {
  if (median_step_ns <= 0) return;
  const double limit_ns = max_gap_periods * static_cast<double>(median_step_ns);
  int64_t longest_ns = 0;
  size_t longest_line = 0;
  for (size_t i = 1; i < s.samples.size(); ++i) {
    const int64_t step = s.samples[i].t_ns - s.samples[i - 1].t_ns;
    if (static_cast<double>(step) <= limit_ns) continue;
    const size_t line = line_of(i);
    s.gaps.push_back({s.samples[i - 1].t_ns, s.samples[i].t_ns, line});
    if (step > longest_ns) longest_ns = step, longest_line = line;
  }
  if (s.gaps.empty()) return;
  add_imu_warning(s, std::to_string(s.gaps.size()) + " gap(s) longer than " + fmt::format("{:g}", max_gap_periods) +
                         " x the median step of " + fmt::format("{:.6g}", median_step_ns * 1e-6) +
                         " ms; the longest is " + fmt::format("{:.6g}", longest_ns * 1e-9) + " s, before line " +
                         std::to_string(longest_line) + "; intervals overlapping a gap are not used");
}

namespace {
// Median of |v| over an evenly strided subsample (at most ~100000 values) of the samples.
template <typename Norm>
double strided_median_norm(const std::vector<ImuSample>& samples, const Norm& norm) {
  const size_t stride = std::max<size_t>(1, samples.size() / 100000);
  std::vector<double> norms;
  norms.reserve(samples.size() / stride + 1);
  for (size_t i = 0; i < samples.size(); i += stride) norms.push_back(norm(samples[i]));
  std::nth_element(norms.begin(), norms.begin() + static_cast<std::ptrdiff_t>(norms.size() / 2), norms.end());
  return norms[norms.size() / 2];
}
}  // namespace

void check_imu_units(ImuSeries& s, const SampleLine& line_of, const ImuFormat& format) {
  if (s.samples.empty()) return;
  const double median_mps2 = strided_median_norm(s.samples, [](const ImuSample& x) { return x.accel_mps2.norm(); });
  const double median_gyro = strided_median_norm(s.samples, [](const ImuSample& x) { return x.gyro_radps.norm(); });
  // Gyro and accelerometer swapped: the gyro reads gravity (median |gyro| in the band 7.8 .. 11.8
  // that the g check below uses for m/s^2) while the accelerometer reads less than any
  // accelerometer can under gravity (median |accel| below 0.8 m/s^2, the g band's floor). Then
  // the unit checks would mislead (an impact's 40 m/s^2 read as deg/s), so the swap is named
  // instead; `inspect` and calibrate's diagnosis rank that reading and give its column map.
  if (median_gyro >= 7.8 && median_gyro <= 11.8 && median_mps2 < 0.8) {
    add_imu_warning(s,
                    "median |gyro| is " + fmt::format("{:.4g}", median_gyro) + " and median |accel| " +
                        fmt::format("{:.4g}", median_mps2) +
                        ": the gyro reads gravity and the accelerometer does not: gyro and accelerometer "
                        "swapped? (columns, or the --gyro and --accel files; `camimu inspect` gives the column map)");
    return;
  }
  if (format.gyro_unit == GyroUnit::radps) {
    double max_radps = 0;
    size_t max_i = 0;
    for (size_t i = 0; i < s.samples.size(); ++i) {
      const double w = s.samples[i].gyro_radps.norm();
      if (w > max_radps) max_radps = w, max_i = i;
    }
    if (max_radps > kMaxPlausibleGyroRadps)
      add_imu_warning(s, "max |gyro| is " + fmt::format("{:.4g}", max_radps) + " rad/s (line " +
                             std::to_string(line_of(max_i)) +
                             "): looks like deg/s; set gyro_unit: degps (--gyro-unit degps)");
  }
  if (format.accel_unit == AccelUnit::mps2 && median_mps2 >= 0.8 && median_mps2 <= 1.2)
    add_imu_warning(s, "median |accel| is " + fmt::format("{:.4g}", median_mps2) +
                           " m/s^2: looks like g; set accel_unit: g (--accel-unit g)");
  const double median_raw_g = median_mps2 / format.standard_gravity_mps2;
  if (format.accel_unit == AccelUnit::g && median_raw_g >= 7.8 && median_raw_g <= 11.8)
    add_imu_warning(s, "median |accel| is " + fmt::format("{:.4g}", median_raw_g) +
                           " g: looks like m/s^2; set accel_unit: mps2 (--accel-unit mps2)");
}

// IMUs sample at 10 Hz .. 50 kHz (phones 50-500 Hz, MEMS and tactical units up to a few kHz):
// a median step outside 20 us .. 0.1 s is a time unit off by 10^3.
void check_imu_rate(ImuSeries& s, int64_t median_step_ns) {
  if (s.samples.size() < 3) return;
  const double step_s = 1e-9 * static_cast<double>(median_step_ns);
  if (step_s > 0 && (step_s < 2e-5 || step_s > 0.1))
    add_imu_warning(s, "the median step between IMU samples is " + fmt::format("{:.4g}", step_s) + " s (" +
                           fmt::format("{:.4g}", 1 / step_s) +
                           " Hz), outside any IMU's 10 Hz .. 50 kHz: the time unit looks " +
                           (step_s < 2e-5 ? "10^3 too small (us read as ns, or ms as us)" : "10^3 too large") +
                           "; check time_unit");
}

StreamStats stream_stats(const std::string& name, const std::string& path, const std::vector<int64_t>& t_ns,
                         double max_gap_periods) {
  StreamStats st;
  st.name = name;
  st.path = path;
  st.count = t_ns.size();
  if (t_ns.size() < 2) return st;
  const size_t steps = t_ns.size() - 1;
  const size_t stride = std::max<size_t>(1, steps / 100000);
  std::vector<double> d;
  d.reserve(steps / stride + 1);
  for (size_t i = 0; i < steps; i += stride) d.push_back(1e-9 * static_cast<double>(t_ns[i + 1] - t_ns[i]));
  st.median_step_s = median(d);
  for (double& x : d) x = std::abs(x - st.median_step_s);
  st.jitter_s = 1.4826 * median(d);
  st.rate_hz = st.median_step_s > 0 ? 1.0 / st.median_step_s : 0;
  const double limit_s = max_gap_periods * st.median_step_s;
  for (size_t i = 0; i < steps; ++i) {
    const double step_s = 1e-9 * static_cast<double>(t_ns[i + 1] - t_ns[i]);
    st.longest_step_s = std::max(st.longest_step_s, step_s);
    st.gaps += step_s > limit_s;
  }
  return st;
}

void check_imu_series(ImuSeries& series, const SampleLine& line_of, const ImuFormat& format, int64_t median_step_ns,
                      bool check_rate) {
  if (check_rate) check_imu_rate(series, median_step_ns);
  check_imu_units(series, line_of, format);
  check_imu_gaps(series, line_of, format.max_gap_periods, median_step_ns);
}

StreamStats stream_stats(const std::string& name, const std::string& path, const std::vector<ImuSample>& samples,
                         double max_gap_periods) {
  std::vector<int64_t> t_ns(samples.size());
  for (size_t i = 0; i < t_ns.size(); ++i) t_ns[i] = samples[i].t_ns;
  return stream_stats(name, path, t_ns, max_gap_periods);
}

}  // namespace camimu::io_detail
