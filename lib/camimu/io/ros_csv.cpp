// Layouts of rostopic and ros2 CSV exports (ros_csv.hpp).
#include "camimu/io/ros_csv.hpp"

#include <map>
#include <vector>

#include "camimu/core/errors.hpp"
#include "camimu/io/parse_util.hpp"

namespace camimu {
namespace {
using namespace io_detail;

// Column index of each header name.
std::map<std::string, int, std::less<>> header_columns(std::string_view header) {
  std::map<std::string, int, std::less<>> cols;
  size_t begin = 0;
  int index = 0;
  for (;;) {
    const size_t end = header.find(',', begin);
    cols.emplace(std::string(trim(header.substr(begin, end == std::string_view::npos ? end : end - begin))), index++);
    if (end == std::string_view::npos) break;
    begin = end + 1;
  }
  return cols;
}

std::string first_names(std::string_view header) {
  constexpr size_t kMax = 120;
  return header.size() <= kMax ? std::string(header) : std::string(header.substr(0, kMax)) + "...";
}

void check_rostopic_header(std::string_view header, const std::string& path, size_t line) {
  if (header.substr(0, 5) != "%time")
    throw InputError(path, line, "header",
                     "a rostopic-csv file starts with the header line of `rostopic echo -p` (%time,field.header.seq,"
                     "...); this one starts '" +
                         first_names(header) + "'" + export_format_hint(header, ""));
}

int column(const std::map<std::string, int, std::less<>>& cols, const std::string& name) {
  const auto it = cols.find(name);
  return it == cols.end() ? -1 : it->second;
}

}  // namespace

RosImuLayout rostopic_imu_layout(std::string_view header, const std::string& path, size_t line) {
  check_rostopic_header(header, path, line);
  const auto cols = header_columns(header);
  RosImuLayout l;
  l.message = "sensor_msgs/Imu";
  const char* axes[3] = {"x", "y", "z"};
  std::vector<std::string> missing;
  auto need = [&](const std::string& name) {
    const int c = column(cols, name);
    if (c < 0) missing.push_back(name);
    return c;
  };
  l.col_t = need("field.header.stamp");
  for (int k = 0; k < 3; ++k) {
    l.col_gyro[k] = need(std::string("field.angular_velocity.") + axes[k]);
    l.col_accel[k] = need(std::string("field.linear_acceleration.") + axes[k]);
  }
  if (!missing.empty())
    throw InputError(path, line, "header",
                     "no column " + missing.front() + ": this is not a sensor_msgs/Imu export (the header is '" +
                         first_names(header) + "')");
  return l;
}

RosPoseLayout rostopic_pose_layout(std::string_view header, const std::string& path, size_t line) {
  check_rostopic_header(header, path, line);
  const auto cols = header_columns(header);
  // Message types by the prefix of their pose fields, with the names of position and rotation.
  struct Kind {
    const char* message;
    const char* position;
    const char* rotation;
  };
  const Kind kinds[] = {
      {"nav_msgs/Odometry or geometry_msgs/PoseWithCovarianceStamped", "field.pose.pose.position.",
       "field.pose.pose.orientation."},
      {"geometry_msgs/PoseStamped", "field.pose.position.", "field.pose.orientation."},
      {"geometry_msgs/TransformStamped", "field.transform.translation.", "field.transform.rotation."},
  };
  const char* axes[4] = {"x", "y", "z", "w"};
  for (const Kind& k : kinds) {
    RosPoseLayout l;
    l.message = k.message;
    l.col_t = column(cols, "field.header.stamp");
    bool complete = l.col_t >= 0;
    for (int a = 0; a < 3; ++a) complete &= (l.col_p[a] = column(cols, std::string(k.position) + axes[a])) >= 0;
    for (int a = 0; a < 4; ++a) complete &= (l.col_q[a] = column(cols, std::string(k.rotation) + axes[a])) >= 0;
    if (complete) return l;
  }
  throw InputError(path, line, "header",
                   "no pose columns: expected field.header.stamp with field.pose.position.x.. and "
                   "field.pose.orientation.x.. (PoseStamped), field.pose.pose.* (Odometry, "
                   "PoseWithCovarianceStamped) or field.transform.translation.*/rotation.* (TransformStamped); the "
                   "header is '" +
                       first_names(header) + "'");
}

RosImuLayout ros2_imu_layout(size_t n, const std::string& path, size_t line) {
  // sec, nanosec, frame_id, orientation[4], covariance[9], angular_velocity[3], covariance[9],
  // linear_acceleration[3], covariance[9].
  if (n != 40)
    throw InputError(
        path, line, "",
        "a ros2-csv IMU line (`ros2 topic echo --csv` of sensor_msgs/msg/Imu) has 40 fields; this one has " +
            std::to_string(n));
  RosImuLayout l;
  l.message = "sensor_msgs/msg/Imu";
  l.col_t = 0, l.col_t_nanosec = 1;
  for (int k = 0; k < 3; ++k) l.col_gyro[k] = 16 + k, l.col_accel[k] = 28 + k;
  return l;
}

RosPoseLayout ros2_pose_layout(size_t n, const std::string& path, size_t line) {
  RosPoseLayout l;
  l.col_t = 0, l.col_t_nanosec = 1;
  int first = 0;  // column of position.x; the quaternion follows it
  switch (n) {
    case 10: first = 3, l.message = "geometry_msgs/msg/PoseStamped"; break;                // header(3), pose(7)
    case 46: first = 3, l.message = "geometry_msgs/msg/PoseWithCovarianceStamped"; break;  // + covariance[36]
    case 11: first = 4, l.message = "geometry_msgs/msg/TransformStamped"; break;           // header(3), child_frame_id
    case 89: first = 4, l.message = "nav_msgs/msg/Odometry"; break;  // header(3), child, pose(7+36), twist(6+36)
    default:
      throw InputError(path, line, "",
                       "a ros2-csv pose line (`ros2 topic echo --csv`) has 10 fields (PoseStamped), 11 "
                       "(TransformStamped), 46 (PoseWithCovarianceStamped) or 89 (Odometry); this one has " +
                           std::to_string(n));
  }
  for (int a = 0; a < 3; ++a) l.col_p[a] = first + a;
  for (int a = 0; a < 4; ++a) l.col_q[a] = first + 3 + a;
  return l;
}

namespace {
template <class Layout, class ByHeader, class ByCount>
Layout layout_of(std::string_view text, bool rostopic, const std::string& path, ByHeader by_header, ByCount by_count) {
  size_t ln = 0;
  const std::string_view first = first_content_line(text, ln);
  if (ln == 0) throw InputError(path, 0, "", "no data lines (the file is empty or holds only comments)");
  if (rostopic) return by_header(first, path, ln);
  Fields f;
  return by_count(split_fields(first, ',', f), path, ln);
}
}  // namespace

RosImuLayout ros_imu_layout_of(std::string_view text, bool rostopic, const std::string& path) {
  return layout_of<RosImuLayout>(text, rostopic, path, rostopic_imu_layout, ros2_imu_layout);
}

RosPoseLayout ros_pose_layout_of(std::string_view text, bool rostopic, const std::string& path) {
  return layout_of<RosPoseLayout>(text, rostopic, path, rostopic_pose_layout, ros2_pose_layout);
}

std::string export_format_hint(std::string_view header, const std::string& key) {
  if (header.substr(0, 11) == "%time,field")
    return "; this is a `rostopic echo -p` export: set " + key + ": rostopic-csv";
  if (header.substr(0, 7) == "__time,")
    return "; this looks like a PlotJuggler CSV export, which camimu does not read by "
           "name: export the topic with `rostopic echo -p` or give a column map";
  return "";
}

}  // namespace camimu
