// IMU CSV reader: EuRoC/Kalibr layout or a generic column map, converted to SI units
// (rad/s, m/s^2, int64 ns) and validated line by line.
//
// Layout: ImuFormat::Kind::euroc fixes the columns (t, wx, wy, wz, ax, ay, az; exactly 7 fields,
// ',' delimiter); `generic` takes the delimiter and column map from the format (extra columns are
// allowed). The units (time_unit, gyro_unit, accel_unit) are taken from the format for both kinds;
// their defaults are EuRoC's (ns, rad/s, m/s^2).
// Accepted: CRLF, a UTF-8 BOM, '#' comments and blank lines anywhere, surrounding blanks, a
// trailing delimiter, scientific notation (also in the time column, converted exactly), and one
// header line: the first non-comment line when it does not start like a number.
// Errors (InputError with path, 1-based line and field name "timestamp", "w_x".."a_z"; field ""
// for whole-line problems): unopenable file, wrong field count, non-numbers, NaN/Inf, binary
// bytes, no data lines, non-increasing or duplicate timestamps, timestamps outside the int64 ns
// range, and fractional nanoseconds when time_unit is ns (the stamps are then seconds: rounding
// them to ns would collapse them into duplicates, so the reader stops with that diagnosis).
// Warnings (ImuSeries::warnings, not logged: the caller prints them): gyro that looks like deg/s, accel that looks like g
// (or like m/s^2 when g was declared), ns stamps that look like seconds, and gaps longer than
// format.max_gap_periods median steps (each recorded in ImuSeries::gaps).
#pragma once
#include <cstddef>
#include <string>
#include <string_view>

#include "camimu/core/types.hpp"
#include "camimu/io/formats.hpp"

namespace camimu {

// Texts larger than this many bytes are parsed on two threads (split at a line start near the
// middle); the result, warnings and errors are identical to the single-threaded parse. Pass 0
// to split any text that has a line break past its middle, SIZE_MAX to never split.
constexpr size_t kImuCsvParallelMinBytes = size_t{8} << 20;

ImuSeries read_imu_csv(const std::string& path, const ImuFormat& format,
                       size_t parallel_min_bytes = kImuCsvParallelMinBytes);

// The same parser over text already in memory; `path` is used for messages and ImuSeries::path.
ImuSeries parse_imu_csv_text(std::string_view text, const std::string& path, const ImuFormat& format,
                             size_t parallel_min_bytes = kImuCsvParallelMinBytes);

}  // namespace camimu
