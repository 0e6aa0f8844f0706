// Layout guesses from a file's first lines (sniff.hpp).
#include "camimu/io/sniff.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <vector>

#include "camimu/core/errors.hpp"
#include "camimu/io/parse_util.hpp"

namespace camimu {
namespace {
using namespace io_detail;

// The first lines of a file: the first comment or header line (if any) and up to 50 data lines.
struct Head {
  std::string header;  // a '#' comment or non-numeric first line, as text
  std::vector<std::string> data;
  size_t first_data_line = 0;
};

Head read_head(const std::string& path) {
  const FileBuffer buf = read_whole_file(path);
  LineCursor cursor(buf.view());
  Head h;
  std::string_view line;
  while (cursor.next(line) && h.data.size() < 50) {
    if (line.empty()) continue;
    if (line[0] == '#' || !looks_numeric_start(line)) {
      if (h.data.empty() && h.header.empty()) h.header = std::string(line);
      continue;
    }
    if (h.data.empty()) h.first_data_line = cursor.line_number();
    h.data.emplace_back(line);
  }
  if (h.data.empty())
    throw InputError(path, 0, "", "no data lines (the file is empty or holds only a header and comments)");
  return h;
}

// The unit that puts the median step between the first stamps inside [lo_s, hi_s]; ns when the
// stamps are too few to tell.
TimeUnit unit_from_steps(const Head& h, char delimiter, size_t col, double lo_s, double hi_s) {
  Fields f;
  std::vector<double> t;
  for (const std::string& l : h.data) {
    double v = 0;
    if (split_fields(l, delimiter, f) > col && parse_double(f[col], v) == NumberStatus::ok) t.push_back(v);
  }
  std::vector<double> d;
  for (size_t i = 1; i < t.size(); ++i) d.push_back(t[i] - t[i - 1]);
  if (d.empty()) return TimeUnit::ns;
  std::nth_element(d.begin(), d.begin() + d.size() / 2, d.end());
  const double step = d[d.size() / 2];
  // Of the units that put the step inside [lo_s, hi_s], the one nearest (in log) to the range's
  // centre: a 5e6 step is 5 ms in ns (200 Hz), not 5 s in us.
  const std::pair<TimeUnit, double> units[] = {
      {TimeUnit::s, 1}, {TimeUnit::ms, 1e-3}, {TimeUnit::us, 1e-6}, {TimeUnit::ns, 1e-9}};
  const double centre = std::sqrt(lo_s * hi_s);
  TimeUnit best = TimeUnit::ns;
  double best_distance = HUGE_VAL;
  for (const auto& [u, to_s] : units) {
    const double step_s = step * to_s;
    if (step_s < lo_s || step_s > hi_s) continue;
    const double distance = std::abs(std::log(step_s / centre));
    if (distance < best_distance) best = u, best_distance = distance;
  }
  return best;
}

std::string delimiter_words(char d) { return delimiter_name(d); }

// ---- a header that names its columns ----

// The header's column names, split like the data (the '#' and spaces around each name dropped,
// a unit in brackets after it too: "#timestamp [ns]" is "timestamp"), lower case.
std::vector<std::string> header_names(const Head& h, char delimiter) {
  std::string line = h.header;
  if (!line.empty() && line[0] == '#') line.erase(0, 1);
  const size_t first = line.find_first_not_of(" \t"), last = line.find_last_not_of(" \t\r");
  line = first == std::string::npos ? std::string() : line.substr(first, last - first + 1);
  Fields f;
  const size_t n = split_fields(line, delimiter, f);
  std::vector<std::string> names;
  for (size_t i = 0; i < n; ++i) {
    std::string name(f[i]);
    const size_t unit = name.find_first_of("[(");
    if (unit != std::string::npos) name.erase(unit);
    std::string out;
    for (const char c : name)
      if (!std::isspace(static_cast<unsigned char>(c)))
        out += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    names.push_back(out);
  }
  return names;
}

// The axis a name ends with after one of `prefixes` and an optional separator ('_', '.', '-'):
// "gyro_x", "gx", "w_rs_s_x", "angular_velocity.x" -> 0 for x; -1 otherwise.
int named_axis(const std::string& name, std::initializer_list<const char*> prefixes) {
  for (const char* prefix : prefixes) {
    const std::string p(prefix);
    if (name.size() < p.size() + 1 || name.compare(0, p.size(), p) != 0) continue;
    std::string rest = name.substr(p.size());
    if (rest.size() == 2 && (rest[0] == '_' || rest[0] == '.' || rest[0] == '-')) rest.erase(0, 1);
    if (rest.size() == 1 && rest[0] >= 'x' && rest[0] <= 'z') return rest[0] - 'x';
    if (rest.size() == 1 && rest[0] == 'w') return 3;
  }
  return -1;
}

bool is_time_name(const std::string& name) {
  return name == "t" || name.find("time") != std::string::npos || name.find("stamp") != std::string::npos;
}

// Columns `kinds[k]` x, y, z (and w for a quaternion) found by name: -1 where a name is missing
// or repeated. The time is the column named so, else an unnamed first column (a pandas index).
struct NamedColumns {
  int t = -1;
  std::vector<std::array<int, 4>> axes;
};
NamedColumns named_columns(const std::vector<std::string>& names,
                           const std::vector<std::initializer_list<const char*>>& kinds) {
  NamedColumns c;
  c.axes.assign(kinds.size(), {-1, -1, -1, -1});
  for (size_t i = 0; i < names.size(); ++i) {
    const int col = static_cast<int>(i);
    if (is_time_name(names[i]) && c.t < 0) c.t = col;
    for (size_t k = 0; k < kinds.size(); ++k) {
      const int a = named_axis(names[i], kinds[k]);
      if (a >= 0) c.axes[k][static_cast<size_t>(a)] = c.axes[k][static_cast<size_t>(a)] < 0 ? col : -2;
    }
  }
  if (c.t < 0 && !names.empty() && names[0].empty()) c.t = 0;
  return c;
}

bool all_found(const std::array<int, 4>& a, size_t n) {
  for (size_t i = 0; i < n; ++i)
    if (a[i] < 0) return false;
  return true;
}

std::string column_list(const int* c, size_t n) {
  std::string s = "[";
  for (size_t i = 0; i < n; ++i) s += (i ? ", " : "") + std::to_string(c[i]);
  return s + "]";
}

// What the first lines show: a ROS export (by its header, or a ros2 line of one of
// `ros2_counts` fields with a frame_id string third), else the delimiter and field count.
struct Shape {
  enum class Ros { none, rostopic, ros2 } ros = Ros::none;
  char delimiter = ' ';
  size_t fields = 0;
};

Shape shape_of(const Head& h, std::initializer_list<size_t> ros2_counts) {
  Shape sh;
  if (h.header.rfind("%time,field", 0) == 0) {
    sh.ros = Shape::Ros::rostopic;
    return sh;
  }
  sh.delimiter = detect_delimiter(h.data.front());
  Fields f;
  sh.fields = split_fields(h.data.front(), sh.delimiter, f);
  double v = 0;
  if (sh.delimiter == ',' && std::find(ros2_counts.begin(), ros2_counts.end(), sh.fields) != ros2_counts.end() &&
      parse_double(f[2], v) != NumberStatus::ok)
    sh.ros = Shape::Ros::ros2;
  return sh;
}

}  // namespace

// IMU rates: 10 Hz .. 50 kHz (steps 2e-5 .. 0.1 s); camera and pose rates 0.2 .. 5000 Hz.
SniffedImu sniff_imu(const std::string& path) {
  const Head h = read_head(path);
  SniffedImu s;
  const Shape sh = shape_of(h, {40});
  if (sh.ros == Shape::Ros::rostopic) {
    s.format.kind = ImuFormat::Kind::rostopic_csv;
    s.name = "rostopic-csv";
    s.description = "a `rostopic echo -p` export (columns by name)";
    return s;
  }
  if (sh.ros == Shape::Ros::ros2) {
    s.format.kind = ImuFormat::Kind::ros2_csv;
    s.name = "ros2-csv";
    s.description = "a `ros2 topic echo --csv` export of sensor_msgs/msg/Imu";
    return s;
  }
  const char d = sh.delimiter;
  const size_t n = sh.fields;
  if (n == 4)
    throw InputError(path, h.first_data_line, "",
                     "the line has 4 " + delimiter_words(d) +
                         " fields (t x y z): this is one sensor of an IMU split in two files; pass --gyro FILE "
                         "--accel FILE");
  if (n < 7)
    throw InputError(path, h.first_data_line, "",
                     "the line has " + std::to_string(n) + " " + delimiter_words(d) +
                         " fields; an IMU line needs 7 (t, gyro x y z, accel x y z): give imu.format and imu.columns");
  s.format.kind = ImuFormat::Kind::generic;
  s.format.delimiter = d;
  // A header naming the time, gyro and accelerometer axes ("timestamp,gx,gy,gz,ax,ay,az",
  // EuRoC's "w_RS_S_x ... a_RS_S_x", ",ax,ay,az,gx,gy,gz" with the time as pandas' unnamed index)
  // gives the columns; without one (or with names missing or repeated) the order is t, gyro, accel.
  const NamedColumns named =
      named_columns(header_names(h, d), {{"gyro", "gyr", "g", "w_rs_s", "w", "omega", "angular_velocity", "wm"},
                                         {"accel", "acc", "a_rs_s", "a", "linear_acceleration", "am"}});
  const bool by_name = named.t >= 0 && all_found(named.axes[0], 3) && all_found(named.axes[1], 3);
  if (by_name) {
    s.format.col_t = named.t;
    for (size_t i = 0; i < 3; ++i) s.format.col_gyro[i] = named.axes[0][i], s.format.col_accel[i] = named.axes[1][i];
  }
  s.format.time_unit = unit_from_steps(h, d, static_cast<size_t>(s.format.col_t), 2e-5, 0.1);
  s.name = "generic";
  const ImuFormat plain;
  const bool reordered = s.format.col_t != plain.col_t ||
                         !std::equal(s.format.col_gyro, s.format.col_gyro + 3, plain.col_gyro) ||
                         !std::equal(s.format.col_accel, s.format.col_accel + 3, plain.col_accel);
  s.description = std::string("t[") + time_unit_name(s.format.time_unit) + "] gyro x y z, accel x y z, " +
                  delimiter_words(d) +
                  (reordered ? "; columns from the header: t " + std::to_string(s.format.col_t) + ", gyro " +
                                   column_list(s.format.col_gyro, 3) + ", accel " + column_list(s.format.col_accel, 3)
                             : "");
  return s;
}

SniffedTrajectory sniff_trajectory(const std::string& path) {
  const Head h = read_head(path);
  SniffedTrajectory s;
  const Shape sh = shape_of(h, {10, 11, 46, 89});
  if (sh.ros == Shape::Ros::rostopic) {
    s.format.kind = TrajectoryFormat::Kind::rostopic_csv;
    s.name = "rostopic-csv";
    s.description = "a `rostopic echo -p` export (columns by name)";
    return s;
  }
  if (sh.ros == Shape::Ros::ros2) {
    s.format.kind = TrajectoryFormat::Kind::ros2_csv;
    s.name = "ros2-csv";
    s.description = "a `ros2 topic echo --csv` export";
    return s;
  }
  const char d = sh.delimiter;
  const size_t n = sh.fields;
  if (n < 8)
    throw InputError(path, h.first_data_line, "",
                     "the line has " + std::to_string(n) + " " + delimiter_words(d) +
                         " fields; a pose line needs 8 (t, position x y z, quaternion): give trajectory.format");
  s.format.kind = TrajectoryFormat::Kind::generic;
  s.format.delimiter = d;
  // A header naming the time, position and quaternion columns ("t,x,y,z,qw,qx,qy,qz", EuRoC's
  // "p_RS_R_x ... q_RS_w ...", in any order) gives the columns; without one (or with names
  // missing or repeated) the order is t, x y z, qx qy qz qw.
  const NamedColumns named = named_columns(
      header_names(h, d), {{"p_rs_r", "position", "pos", "p", "t", ""}, {"q_rs", "orientation", "quaternion", "q"}});
  const bool by_name = named.t >= 0 && all_found(named.axes[0], 3) && all_found(named.axes[1], 4);
  if (by_name) {
    s.format.col_t = named.t;
    for (size_t i = 0; i < 3; ++i) s.format.col_p[i] = named.axes[0][i];
    for (size_t i = 0; i < 4; ++i) s.format.col_q[i] = named.axes[1][i];
  }
  s.format.time_unit = unit_from_steps(h, d, static_cast<size_t>(s.format.col_t), 2e-4, 5.0);
  const bool w_first = s.format.col_q[3] < s.format.col_q[0];
  s.name = "generic";
  s.description = std::string("t[") + time_unit_name(s.format.time_unit) + "] x y z " +
                  (w_first ? "qw qx qy qz (w first: the header says so)" : "qx qy qz qw (x first, as TUM)") + ", " +
                  delimiter_words(d) +
                  (by_name && !(s.format.col_t == 0 && s.format.col_p[0] == 1 && s.format.col_p[1] == 2 &&
                                s.format.col_p[2] == 3 && (s.format.col_q[0] == 4 || s.format.col_q[0] == 5))
                       ? "; columns from the header: t " + std::to_string(s.format.col_t) + ", position " +
                             column_list(s.format.col_p, 3) + ", quaternion xyzw " + column_list(s.format.col_q, 4)
                       : "");
  return s;
}

TimeUnit sniff_stream_time_unit(const std::string& path) {
  const Head h = read_head(path);
  return unit_from_steps(h, detect_delimiter(h.data.front()), 0, 2e-5, 0.1);
}

}  // namespace camimu
