// Split IMU files: one parser per three-axis stream, then the merge onto the gyro's stamps
// (imu_streams.hpp).
#include "camimu/io/imu_streams.hpp"

#include <algorithm>

#include <fmt/format.h>

#include "camimu/core/errors.hpp"
#include "camimu/core/units.hpp"
#include "camimu/io/imu_checks.hpp"
#include "camimu/io/parse_util.hpp"

namespace camimu {
namespace {
using namespace io_detail;

std::string span(const VectorStream& s) {
  return fmt::format("[{:.6f}, {:.6f}] s", 1e-9 * static_cast<double>(s.t_ns.front()),
                     1e-9 * static_cast<double>(s.t_ns.back()));
}

}  // namespace

VectorStream parse_vector_stream_text(std::string_view text, const std::string& path, const StreamFormat& format,
                                      Sensor sensor) {
  const bool gyro = sensor == Sensor::gyro;
  const char* names[4] = {"timestamp", gyro ? "w_x" : "a_x", gyro ? "w_y" : "a_y", gyro ? "w_z" : "a_z"};
  const std::string key = gyro ? "imu.gyro." : "imu.accel.";
  const int cols[4] = {format.col_t, format.col_xyz[0], format.col_xyz[1], format.col_xyz[2]};
  size_t min_fields = 0;
  for (int i = 0; i < 4; ++i) {
    if (cols[i] < 0 || cols[i] >= static_cast<int>(kMaxFields))
      throw InputError(path, 0, names[i],
                       "column index " + std::to_string(cols[i]) + " is outside 0.." + std::to_string(kMaxFields - 1));
    min_fields = std::max(min_fields, static_cast<size_t>(cols[i]) + 1);
  }
  VectorStream s;
  s.path = path;
  LineCursor cursor(text);
  const size_t n_lines = cursor.count_lines();
  s.t_ns.reserve(n_lines), s.xyz.reserve(n_lines), s.lines.reserve(n_lines);
  char delimiter = format.delimiter;
  bool header_possible = true;
  std::string_view header;
  Fields f;
  std::string_view line;
  while (cursor.next(line)) {
    const size_t ln = cursor.line_number();
    if (skip_non_data_line(line, ln, header_possible, header, path)) continue;
    if (delimiter == '\0') delimiter = detect_delimiter(line);
    const size_t n = split_fields(line, delimiter, f);
    if (n < min_fields)
      throw_line_error(path, ln, "",
                       field_count_message(line, delimiter, min_fields, true, n, key + "delimiter") +
                           field_count_cause(f, min_fields, n, cursor.unterminated(), ln, key + "columns"),
                       line);
    const int64_t t = parse_time_field(f[static_cast<size_t>(cols[0])], format.time_unit, path, ln, line);
    if (!s.t_ns.empty()) check_increasing(t, ln, s.t_ns.back(), s.lines.back(), path);
    Eigen::Vector3d v;
    for (int k = 0; k < 3; ++k)
      v[k] = parse_value_field(f[static_cast<size_t>(cols[1 + k])], names[1 + k], path, ln, line);
    s.t_ns.push_back(t);
    s.xyz.push_back(v);
    s.lines.push_back(ln);
  }
  if (s.t_ns.empty())
    throw InputError(path, 0, "", "no data lines (the file is empty or holds only a header and comments)");
  return s;
}

ImuSeries merge_imu_streams(const VectorStream& gyro, const VectorStream& accel, const ImuFormat& format) {
  if (!(format.max_gap_periods > 1.0)) throw InputError(gyro.path, 0, "max_gap_periods", "must be > 1");
  if (gyro.t_ns.back() < accel.t_ns.front() || accel.t_ns.back() < gyro.t_ns.front())
    throw InputError(accel.path, 0, "timestamp",
                     "the accelerometer's stamps " + span(accel) + " do not overlap the gyro's " + span(gyro) + " (" +
                         gyro.path + "): both files must be stamped on one clock");
  const double gyro_scale = format.gyro_unit == GyroUnit::degps ? kDegToRad : 1.0;
  const double accel_scale = format.accel_unit == AccelUnit::g ? format.standard_gravity_mps2 : 1.0;
  ImuSeries out;
  out.path = gyro.path + " + " + accel.path;
  StreamStats gyro_stats = stream_stats("gyro", gyro.path, gyro.t_ns, format.max_gap_periods);
  const StreamStats accel_stats = stream_stats("accel", accel.path, accel.t_ns, format.max_gap_periods);
  const double accel_gap_ns = format.max_gap_periods * 1e9 * accel_stats.median_step_s;

  // r[i] = a_k + (a_{k+1} - a_k) (t_i - t_k) / (t_{k+1} - t_k) with t_k <= t_i <= t_{k+1}.
  out.samples.reserve(gyro.t_ns.size());
  std::vector<size_t> lines;  // gyro file line of each merged sample
  lines.reserve(gyro.t_ns.size());
  size_t k = 0;  // accel index with t_k <= t_i (advanced monotonically)
  for (size_t i = 0; i < gyro.t_ns.size(); ++i) {
    const int64_t t = gyro.t_ns[i];
    if (t < accel.t_ns.front() || t > accel.t_ns.back()) {
      ++gyro_stats.dropped;
      continue;
    }
    while (k + 1 < accel.t_ns.size() && accel.t_ns[k + 1] <= t) ++k;
    Eigen::Vector3d a = accel.xyz[k];
    if (accel.t_ns[k] != t) {
      const int64_t step = accel.t_ns[k + 1] - accel.t_ns[k];
      if (static_cast<double>(step) > accel_gap_ns) {
        ++gyro_stats.dropped;
        continue;
      }
      const double w = static_cast<double>(t - accel.t_ns[k]) / static_cast<double>(step);
      a += w * (accel.xyz[k + 1] - accel.xyz[k]);
    }
    ImuSample s;
    s.t_ns = t;
    s.gyro_radps = gyro_scale * gyro.xyz[i];
    s.accel_mps2 = accel_scale * a;
    out.samples.push_back(s);
    lines.push_back(gyro.lines[i]);
  }
  if (out.samples.size() < 2)
    throw InputError(
        accel.path, 0, "timestamp",
        "fewer than two gyro samples " + span(gyro) + " lie inside the accelerometer's stamps " + span(accel));
  const SampleLine line_of = [&lines](size_t i) { return lines[i]; };
  if (gyro_stats.dropped > 0)
    add_imu_warning(out, std::to_string(gyro_stats.dropped) +
                             " gyro sample(s) had no accelerometer value around them (outside the accelerometer's "
                             "stamps or inside one of its gaps) and were dropped");
  auto unit_warning = [&out](const StreamStats& st, TimeUnit unit, int64_t last_ns) {
    const std::string w = time_unit_warning(unit, static_cast<int64_t>(1e9 * st.median_step_s + 0.5), last_ns);
    if (!w.empty()) add_imu_warning(out, st.path + ": " + w);
  };
  unit_warning(gyro_stats, format.gyro_stream.time_unit, gyro.t_ns.back());
  unit_warning(accel_stats, format.accel_stream.time_unit, accel.t_ns.back());
  const int64_t median_step_ns = static_cast<int64_t>(1e9 * gyro_stats.median_step_s + 0.5);
  check_imu_series(out, line_of, format, median_step_ns, out.warnings.empty());
  out.streams = {gyro_stats, accel_stats};
  return out;
}

ImuSeries read_imu_streams(const std::string& gyro_path, const std::string& accel_path, const ImuFormat& format) {
  const FileBuffer g = read_whole_file(gyro_path);
  const VectorStream gyro = parse_vector_stream_text(g.view(), gyro_path, format.gyro_stream, Sensor::gyro);
  const FileBuffer a = read_whole_file(accel_path);
  const VectorStream accel = parse_vector_stream_text(a.view(), accel_path, format.accel_stream, Sensor::accel);
  return merge_imu_streams(gyro, accel, format);
}

}  // namespace camimu
