// Trajectory reader: parses TUM / EuRoC CSV / generic poses into T_world_cam (trajectory_reader.hpp).
#include "camimu/io/trajectory_reader.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "camimu/core/errors.hpp"
#include "camimu/io/parse_util.hpp"
#include "camimu/io/pose_parts.hpp"
#include "camimu/io/ros_csv.hpp"

namespace camimu {
namespace {
using namespace io_detail;

// Order of the 8 columns in Layout::col: t, px, py, pz, qx, qy, qz, qw.
constexpr const char* kFieldNames[8] = {"timestamp", "px", "py", "pz", "qx", "qy", "qz", "qw"};

struct Layout {
  char delimiter = ' ';
  int col[8] = {0, 1, 2, 3, 4, 5, 6, 7};
  size_t min_fields = 8;
  bool exact_field_count = true;
  TimeUnit time_unit = TimeUnit::s;
  bool detect_time_unit = false;      // s or ns, decided from the first stamp (detected_time_unit)
  bool conjugate_quaternion = false;  // the file stores conj(q_world_cam) (ORB-SLAM3 *_GT.txt)
  int col_t_nanosec = -1;             // >= 0: the stamp is sec (col[0]) + nanosec (ros2-csv)
};

// Stamps at or above this value cannot be seconds (int64 ns ends at ~9.2e9 s), so they are ns;
// below it they are read as seconds. Used by the presets whose writers use either unit.
constexpr double kNsStampThreshold = 1e10;
TimeUnit detected_time_unit(std::string_view field) {
  double v = 0;
  return parse_double(field, v) == NumberStatus::ok && std::abs(v) >= kNsStampThreshold ? TimeUnit::ns : TimeUnit::s;
}

Layout layout_for(const TrajectoryFormat& format, const std::string& path, std::string_view text) {
  Layout l;
  switch (format.kind) {
    case TrajectoryFormat::Kind::rostopic_csv:
    case TrajectoryFormat::Kind::ros2_csv: {
      const RosPoseLayout r = ros_pose_layout_of(text, format.kind == TrajectoryFormat::Kind::rostopic_csv, path);
      const int cols[8] = {r.col_t, r.col_p[0], r.col_p[1], r.col_p[2], r.col_q[0], r.col_q[1], r.col_q[2], r.col_q[3]};
      for (int i = 0; i < 8; ++i)  // a header may name more columns than a line is split into
        if (cols[i] >= static_cast<int>(kMaxFields))
          throw InputError(path, 0, kFieldNames[i],
                           "column " + std::to_string(cols[i]) + " of the header is beyond the " +
                               std::to_string(kMaxFields) + " columns camimu reads");
      std::copy(cols, cols + 8, l.col);
      l.col_t_nanosec = r.col_t_nanosec;
      l.delimiter = ',';
      l.exact_field_count = false;
      l.time_unit = TimeUnit::ns;
      l.min_fields = static_cast<size_t>(std::max(*std::max_element(cols, cols + 8), r.col_t_nanosec)) + 1;
      return l;
    }
    case TrajectoryFormat::Kind::tum: l.time_unit = format.time_unit; return l;
    case TrajectoryFormat::Kind::euroc_csv: {
      const int cols[8] = {0, 1, 2, 3, 5, 6, 7, 4};  // file order: t, p, qw, qx, qy, qz
      std::copy(cols, cols + 8, l.col);
      l.delimiter = ',';
      l.exact_field_count = false;
      l.time_unit = TimeUnit::ns;
      return l;
    }
    case TrajectoryFormat::Kind::orbslam3:  // TUM order, s or ns
      l.detect_time_unit = true;
      return l;
    case TrajectoryFormat::Kind::orbslam3_euroc_gt: {
      const int cols[8] = {0, 1, 2, 3, 5, 6, 7, 4};  // file order: t, p, a(w), b(x), c(y), d(z)
      std::copy(cols, cols + 8, l.col);
      l.time_unit = TimeUnit::ns;
      l.conjugate_quaternion = true;
      return l;
    }
    case TrajectoryFormat::Kind::openvins:  // TUM order plus optional covariance columns
      l.exact_field_count = false;
      return l;
    case TrajectoryFormat::Kind::vins_fusion: {
      const int cols[8] = {0, 1, 2, 3, 5, 6, 7, 4};  // file order: t, p, qw, qx, qy, qz, v
      std::copy(cols, cols + 8, l.col);
      l.delimiter = ',';
      l.exact_field_count = false;
      l.detect_time_unit = true;
      return l;
    }
    case TrajectoryFormat::Kind::hand_eye_csv:  // TUM order, ',' separated
      l.delimiter = ',';
      return l;
    case TrajectoryFormat::Kind::generic: break;
  }
  l.delimiter = format.delimiter;
  l.exact_field_count = false;
  l.time_unit = format.time_unit;
  const int cols[8] = {format.col_t,    format.col_p[0], format.col_p[1], format.col_p[2],
                       format.col_q[0], format.col_q[1], format.col_q[2], format.col_q[3]};
  int max_col = 0;
  for (int i = 0; i < 8; ++i) {
    if (cols[i] < 0 || cols[i] >= static_cast<int>(kMaxFields))
      throw InputError(path, 0, kFieldNames[i],
                       "column index " + std::to_string(cols[i]) + " is outside 0.." + std::to_string(kMaxFields - 1));
    l.col[i] = cols[i];
    max_col = std::max(max_col, cols[i]);
  }
  l.min_fields = static_cast<size_t>(max_col) + 1;
  return l;
}

// Not logged here, as for the IMU readers (io/imu_checks.cpp).
void add_warning(Trajectory& traj, const std::string& message) { traj.warnings.push_back(message); }

}  // namespace

Trajectory parse_trajectory_text(std::string_view text, const std::string& path, const TrajectoryFormat& format) {
  const Layout layout = layout_for(format, path, text);
  Trajectory traj;
  traj.path = path;
  LineCursor cursor(text);
  traj.poses.reserve(cursor.count_lines());
  Fields f;
  std::string_view line;
  bool header_possible = true;
  std::string_view header;
  TimeUnit time_unit = layout.time_unit;
  bool time_unit_pending = layout.detect_time_unit;
  size_t prev_line = 0;
  int64_t prev_t_ns = 0;
  NormStats norms;
  struct {
    size_t count = 0, first_line = 0;
  } duplicates;

  while (cursor.next(line)) {
    const size_t ln = cursor.line_number();
    if (skip_non_data_line(line, ln, header_possible, header, path)) continue;
    const size_t n = split_fields(line, layout.delimiter, f);
    if (layout.exact_field_count ? n != layout.min_fields : n < layout.min_fields) {
      throw_line_error(path, ln, "",
                       field_count_message(line, layout.delimiter, layout.min_fields, !layout.exact_field_count, n,
                                           "trajectory.delimiter") +
                           field_count_cause(f, layout.min_fields, n, cursor.unterminated(), ln,
                                             "trajectory.columns, --trajectory-columns") +
                           export_format_hint(header, "trajectory.format"),
                       line);
    }
    if (time_unit_pending) {
      time_unit = detected_time_unit(f[layout.col[0]]);
      time_unit_pending = false;
    }
    const int64_t t_ns = layout.col_t_nanosec >= 0
                             ? parse_sec_nanosec_fields(f[layout.col[0]], f[layout.col_t_nanosec], path, ln, line)
                             : parse_time_field(f[layout.col[0]], time_unit, path, ln, line);
    // An exact duplicate stamp is common in SLAM/VIO output (a pose re-published after an
    // update): keep the later one and warn. A stamp that goes backwards is an error.
    const bool duplicate = !traj.poses.empty() && t_ns == prev_t_ns;
    if (duplicate) {
      if (duplicates.count++ == 0) duplicates.first_line = ln;
    } else {
      check_increasing(t_ns, ln, prev_t_ns, prev_line, path);
    }
    double v[8];
    for (int k = 1; k < 8; ++k) v[k] = parse_value_field(f[layout.col[k]], kFieldNames[k], path, ln, line);
    StampedPose pose =
        pose_from_parts(t_ns, Eigen::Quaterniond(v[7], v[4], v[5], v[6]), Eigen::Vector3d(v[1], v[2], v[3]),
                        layout.conjugate_quaternion, format, path, ln, norms);
    // Sign continuity against the previous kept pose (the one before a replaced duplicate).
    const size_t n_prev = traj.poses.size() - (duplicate ? 1 : 0);
    make_sign_continuous(n_prev > 0 ? &traj.poses[n_prev - 1] : nullptr, pose);
    if (duplicate) traj.poses.back() = pose;
    else traj.poses.push_back(pose);
    prev_t_ns = pose.t_ns;
    prev_line = ln;
  }
  if (traj.poses.empty())
    throw InputError(path, 0, "", "no data lines (the file is empty or holds only a header and comments)");

  if (duplicates.count > 0)
    add_warning(traj, std::to_string(duplicates.count) + " pose(s) repeated the previous timestamp (first on line " +
                          std::to_string(duplicates.first_line) + "); the later pose of each pair was kept");
  if (norms.count > 0) add_warning(traj, norm_warning(norms, "line"));
  const int64_t median_step = median_step_ns_of(traj.poses, [](const StampedPose& p) { return p.t_ns; });
  const std::string time_warning = time_unit_warning(time_unit, median_step, traj.poses.back().t_ns);
  if (!time_warning.empty()) add_warning(traj, time_warning);
  return traj;
}

Trajectory read_trajectory(const std::string& path, const TrajectoryFormat& format) {
  const FileBuffer buf = read_whole_file(path);
  return parse_trajectory_text(buf.view(), path, format);
}

}  // namespace camimu
