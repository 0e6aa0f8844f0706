// Layout guesses from a file's first lines (sniff.hpp).
#include "camimu/io/sniff.hpp"

#include <algorithm>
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
  s.format.time_unit = unit_from_steps(h, d, 0, 2e-5, 0.1);
  s.name = "generic";
  s.description =
      std::string("t[") + time_unit_name(s.format.time_unit) + "] gyro x y z, accel x y z, " + delimiter_words(d);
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
  s.format.time_unit = unit_from_steps(h, d, 0, 2e-4, 5.0);
  // A header naming w before x (EuRoC: q_RS_w, q_RS_x; or qw, qx) puts w first.
  const size_t w = std::min(h.header.find("q_RS_w"), h.header.find("qw"));
  const size_t x = std::min(h.header.find("q_RS_x"), h.header.find("qx"));
  const bool w_first = w != std::string::npos && x != std::string::npos && w < x;
  if (w_first) s.format.col_q[0] = 5, s.format.col_q[1] = 6, s.format.col_q[2] = 7, s.format.col_q[3] = 4;
  s.name = "generic";
  s.description = std::string("t[") + time_unit_name(s.format.time_unit) + "] x y z " +
                  (w_first ? "qw qx qy qz (w first: the header says so)" : "qx qy qz qw (x first, as TUM)") + ", " +
                  delimiter_words(d);
  return s;
}

TimeUnit sniff_stream_time_unit(const std::string& path) {
  const Head h = read_head(path);
  return unit_from_steps(h, detect_delimiter(h.data.front()), 0, 2e-5, 0.1);
}

}  // namespace camimu
