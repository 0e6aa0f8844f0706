// Checks every IMU reader runs on the series it built: units that look wrong, gaps, and the
// timing statistics of each stream (ImuSeries::streams). Warnings are appended to the series
// (not logged: the caller prints them, once).
#pragma once
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "camimu/core/types.hpp"
#include "camimu/io/formats.hpp"

namespace camimu::io_detail {

// The file line of sample i, for messages.
using SampleLine = std::function<size_t(size_t)>;

void add_imu_warning(ImuSeries& series, const std::string& message);

// Gyro that looks like deg/s (max |w| above 35 rad/s, faster than any hand-held or vehicle
// motion), accel that looks like g (median |a| 0.8-1.2 m/s^2) or like m/s^2 declared as g.
void check_imu_units(ImuSeries& series, const SampleLine& line_of, const ImuFormat& format);

// IMUs sample at 10 Hz .. 50 kHz: a median step outside 20 us .. 0.1 s is a time unit off by
// 10^3, and a warning says so. `median_step_ns` is the one the reader computed for its gap check.
// Not run when the time unit was already warned about.
void check_imu_rate(ImuSeries& series, int64_t median_step_ns);

// Records every step longer than max_gap_periods x median_step_ns in series.gaps and warns once.
void check_imu_gaps(ImuSeries& series, const SampleLine& line_of, double max_gap_periods, int64_t median_step_ns);

// The checks every IMU reader runs on a finished series, in this order: the rate (when
// `check_rate`; a reader that already warned about the time unit skips it), the units, the gaps.
void check_imu_series(ImuSeries& series, const SampleLine& line_of, const ImuFormat& format, int64_t median_step_ns,
                      bool check_rate);

// Timing statistics of stamps t_ns (increasing); at most ~100k steps are sampled for the median
// and the spread, all of them for the longest step and the gap count.
StreamStats stream_stats(const std::string& name, const std::string& path, const std::vector<int64_t>& t_ns,
                         double max_gap_periods);
// The same over a series' samples.
StreamStats stream_stats(const std::string& name, const std::string& path, const std::vector<ImuSample>& samples,
                         double max_gap_periods);

}  // namespace camimu::io_detail
