// Trajectory reader: TUM, EuRoC ground-truth CSV or a generic column map, into T_world_cam
// poses with int64 ns stamps and unit quaternions, validated line by line.
//
// Layouts: `tum` = t tx ty tz qx qy qz qw, whitespace separated, exactly 8 fields, time in
// format.time_unit (default s). `euroc_csv` = t[ns], px, py, pz, qw, qx, qy, qz[, more ignored],
// ',' separated, at least 8 fields, always ns. `generic` = format.delimiter (' ' = any blanks),
// column map (col_q holds the columns of qx, qy, qz, qw) and format.time_unit; extra columns allowed.
// format.rotation / format.position say what the file's parts mean (formats.hpp); the reader
// converts each pose to T_world_cam. Quaternions are normalised and made
// sign-continuous (q -> -q when its dot with the previous one is negative).
// Accepted: CRLF, UTF-8 BOM, '#' comments and blank lines anywhere, surrounding blanks, trailing
// delimiter, scientific notation, one header line (first non-comment line not starting like a number).
// Errors (InputError with path, 1-based line, field "timestamp", "px".."pz", "qx".."qw", or
// "quaternion" for norm problems; "" for whole-line problems): unopenable file, field count,
// non-numbers, NaN/Inf, binary bytes, no data lines, non-increasing/duplicate stamps, zero
// quaternion or |norm - 1| > 0.1, stamps outside the int64 ns range (seconds values > ~9.2e9 cannot
// be represented: that is how ns stamps declared as seconds fail, with a "look like ns" hint),
// fractional nanoseconds with a ns time unit (the stamps are seconds).
// Warnings (Trajectory::warnings, not logged: the caller prints them): one summary when some quaternion norms deviate from
// 1 by more than 1e-3 (up to 0.1), ns stamps that look like seconds.
#pragma once
#include <string>
#include <string_view>

#include "camimu/core/types.hpp"
#include "camimu/io/formats.hpp"

namespace camimu {

Trajectory read_trajectory(const std::string& path, const TrajectoryFormat& format);

// The same parser over text already in memory; `path` is used for messages and Trajectory::path.
Trajectory parse_trajectory_text(std::string_view text, const std::string& path, const TrajectoryFormat& format);

}  // namespace camimu
