// The input options (pipeline/input_options.hpp): the flags' table and how they apply.
#include "camimu/pipeline/input_options.hpp"

#include <cstdlib>
#include <string_view>
#include <tuple>

#include "camimu/core/errors.hpp"
#include "camimu/io/topic_readers.hpp"

namespace camimu {
namespace {

// "0,4,5,6,1,2,3": `count` column indices >= 0, separated by commas.
std::vector<int> parse_columns(const std::string& value, size_t count, const std::string& flag,
                               const std::string& names) {
  std::vector<int> cols;
  size_t start = 0;
  while (start <= value.size()) {
    const size_t comma = std::min(value.find(',', start), value.size());
    const std::string item = value.substr(start, comma - start);
    char* end = nullptr;
    const long c = std::strtol(item.c_str(), &end, 10);
    if (item.empty() || *end != '\0' || c < 0 || c > 1000)
      throw UsageError(flag + ": expected " + std::to_string(count) + " column indices >= 0 separated by commas (" +
                       names + "); got '" + value + "'");
    cols.push_back(static_cast<int>(c));
    start = comma + 1;
  }
  if (cols.size() != count)
    throw UsageError(flag + ": expected " + std::to_string(count) + " column indices (" + names + "); got " +
                     std::to_string(cols.size()) + " in '" + value + "'");
  return cols;
}

// A column map or delimiter flag reads the file as `generic`; a named format given with it
// has its own fixed layout, so the two together are an error.
void require_generic(const std::string& flag, const std::string& format_flag, const std::string& format_given) {
  if (!format_given.empty() && format_given != "generic")
    throw UsageError(flag + " sets a column layout, which only format generic reads; " + format_flag + " is '" +
                     format_given + "'");
}

}  // namespace

const std::array<InputFlag, 22> kInputFlags = {{
    {"--config", &InputArgs::config, "YAML config with paths and options", {}, ""},
    {"--imu",
     &InputArgs::imu,
     "IMU CSV file, or RECORDING:TOPIC (a ROS 1 .bag, .mcap or ROS 2 .db3; sensor_msgs/Imu)",
     {},
     "imu.path"},
    {"--gyro", &InputArgs::gyro, "Gyroscope file of an IMU split in two (t x y z; with --accel)", {}, "imu.gyro.path"},
    {"--accel",
     &InputArgs::accel,
     "Accelerometer file of an IMU split in two (t x y z; with --gyro)",
     {},
     "imu.accel.path"},
    {"--trajectory",
     &InputArgs::trajectory,
     "Camera trajectory file, or RECORDING:TOPIC (PoseStamped, PoseWithCovarianceStamped, TransformStamped, Odometry "
     "or /tf with --tf-frames)",
     {},
     "trajectory.path"},
    {"--tf-frames",
     &InputArgs::tf_frames,
     "PARENT,CHILD: the transform of a trajectory topic to use (required for tf2_msgs/TFMessage)",
     {},
     "trajectory.parent_frame"},
    {"--stamp",
     &InputArgs::stamp,
     "Stamps of recording topics: header (default) or receive (the recorder's time)",
     {"header", "receive"},
     "imu.stamp"},
    {"--imu-format",
     &InputArgs::imu_format,
     "euroc | kalibr | generic | rostopic-csv | ros2-csv (default euroc)",
     {},
     "imu.format"},
    {"--trajectory-format",
     &InputArgs::trajectory_format,
     "tum | euroc-csv | generic | rostopic-csv | ros2-csv | orbslam3 | ... (default tum; docs/formats.md)",
     {},
     "trajectory.format"},
    {"--imu-time-unit",
     &InputArgs::imu_time_unit,
     "Unit of the IMU stamps (imu.time_unit; both files of a split IMU): s | ms | us | ns (default ns)",
     {"s", "ms", "us", "ns"},
     "imu.time_unit"},
    {"--trajectory-time-unit",
     &InputArgs::trajectory_time_unit,
     "Unit of the trajectory stamps (trajectory.time_unit; tum, generic): s | ms | us | ns (default s)",
     {"s", "ms", "us", "ns"},
     "trajectory.time_unit"},
    {"--gyro-unit",
     &InputArgs::gyro_unit,
     "imu.gyro_unit: radps (default) | degps",
     {"radps", "degps", "rad/s", "deg/s"},
     "imu.gyro_unit"},
    {"--accel-unit",
     &InputArgs::accel_unit,
     "imu.accel_unit: mps2 (default) | g",
     {"mps2", "m/s^2", "g"},
     "imu.accel_unit"},
    {"--imu-delimiter",
     &InputArgs::imu_delimiter,
     "imu.delimiter: one character, tab or space (any blanks); reads the IMU file as generic",
     {},
     "imu.delimiter"},
    {"--trajectory-delimiter",
     &InputArgs::trajectory_delimiter,
     "trajectory.delimiter: one character, tab or space (any blanks); reads the trajectory as generic",
     {},
     "trajectory.delimiter"},
    {"--imu-columns",
     &InputArgs::imu_columns,
     "T,GX,GY,GZ,AX,AY,AZ: 0-based columns of time, gyro and accelerometer (imu.columns); reads the IMU file as "
     "generic",
     {},
     "imu.columns"},
    {"--trajectory-columns",
     &InputArgs::trajectory_columns,
     "T,X,Y,Z,QX,QY,QZ,QW: 0-based columns of time, position and quaternion, listed x y z w whatever their order in "
     "the file (trajectory.columns); reads the trajectory as generic",
     {},
     "trajectory.columns"},
    {"--poses",
     &InputArgs::poses,
     "T_world_cam (default) or T_cam_world",
     {"T_world_cam", "T_cam_world"},
     "trajectory.poses"},
    {"--pose-rotation",
     &InputArgs::pose_rotation,
     "The file's rotation: R_world_cam (default; camera to world) or R_cam_world (world to camera)",
     {"R_world_cam", "R_cam_world"},
     "trajectory.rotation"},
    {"--pose-position",
     &InputArgs::pose_position,
     "The file's position: p_world_cam (default; the camera centre) or p_cam_world (T_cam_world's translation)",
     {"p_world_cam", "camera_centre", "p_cam_world", "t_cam_world"},
     "trajectory.position"},
    {"--trajectory-frame",
     &InputArgs::trajectory_frame,
     "What the poses are of (trajectory.frame): camera (default) | body (the IMU's body: mocap, INS) | marker; names "
     "the result T_imu_cam, T_imu_body or T_imu_marker",
     {"camera", "body", "marker"},
     "trajectory.frame"},
    {"--scale",
     &InputArgs::scale,
     "fixed (default; metric trajectory) | free (monocular SLAM)",
     {"fixed", "free"},
     "scale"},
}};

CalibrateConfig config_from(const InputArgs& a) {
  CalibrateConfig c = a.config.empty() ? CalibrateConfig{} : load_calibrate_config(a.config);
  if (!a.imu.empty()) std::tie(c.imu_path, c.imu_format.topic.name) = split_topic_spec(a.imu);
  if (!a.gyro.empty()) c.gyro_path = a.gyro;
  if (!a.accel.empty()) c.accel_path = a.accel;
  if (!a.trajectory.empty())
    std::tie(c.trajectory_path, c.trajectory_format.topic.name) = split_topic_spec(a.trajectory);
  if (!a.stamp.empty()) {
    set_stamp_source(a.stamp, c.imu_format.topic);
    set_stamp_source(a.stamp, c.trajectory_format.topic);
  }
  if (!a.tf_frames.empty()) {
    const size_t comma = a.tf_frames.find(',');
    if (comma == std::string::npos || comma == 0 || comma + 1 == a.tf_frames.size())
      throw UsageError("--tf-frames: expected PARENT,CHILD (e.g. world,cam0); got '" + a.tf_frames + "'");
    c.trajectory_format.topic.parent_frame = a.tf_frames.substr(0, comma);
    c.trajectory_format.topic.child_frame = a.tf_frames.substr(comma + 1);
  }
  if (!a.imu_format.empty()) set_imu_format(a.imu_format, c);
  if (!a.trajectory_format.empty()) set_trajectory_format(a.trajectory_format, c);
  ImuFormat& imu = c.imu_format;
  if (!a.imu_time_unit.empty()) {
    imu.time_unit = time_unit_value(a.imu_time_unit, "--imu-time-unit", 0, "imu.time_unit");
    imu.gyro_stream.time_unit = imu.accel_stream.time_unit = imu.time_unit;
  }
  if (!a.gyro_unit.empty()) imu.gyro_unit = gyro_unit_value(a.gyro_unit, "--gyro-unit", 0, "imu.gyro_unit");
  if (!a.accel_unit.empty()) imu.accel_unit = accel_unit_value(a.accel_unit, "--accel-unit", 0, "imu.accel_unit");
  if (!a.imu_delimiter.empty()) {
    imu.delimiter = delimiter_value(a.imu_delimiter, "--imu-delimiter", 0, "imu.delimiter");
    imu.gyro_stream.delimiter = imu.accel_stream.delimiter = imu.delimiter;
    if (c.gyro_path.empty()) {
      require_generic("--imu-delimiter", "--imu-format", a.imu_format);
      set_imu_format("generic", c);
    }
  }
  if (!a.imu_columns.empty()) {
    if (!c.gyro_path.empty())
      throw UsageError(
          "--imu-columns: a split IMU (--gyro, --accel) reads t x y z from each file; set "
          "imu.gyro.columns / imu.accel.columns in a config for other layouts");
    require_generic("--imu-columns", "--imu-format", a.imu_format);
    const std::vector<int> k = parse_columns(a.imu_columns, 7, "--imu-columns", "T,GX,GY,GZ,AX,AY,AZ");
    imu.col_t = k[0];
    for (int i = 0; i < 3; ++i) imu.col_gyro[i] = k[1 + i], imu.col_accel[i] = k[4 + i];
    set_imu_format("generic", c);
  }
  TrajectoryFormat& traj = c.trajectory_format;
  if (!a.trajectory_time_unit.empty())
    traj.time_unit = time_unit_value(a.trajectory_time_unit, "--trajectory-time-unit", 0, "trajectory.time_unit");
  if (!a.trajectory_delimiter.empty()) {
    require_generic("--trajectory-delimiter", "--trajectory-format", a.trajectory_format);
    traj.delimiter = delimiter_value(a.trajectory_delimiter, "--trajectory-delimiter", 0, "trajectory.delimiter");
    set_trajectory_format("generic", c);
  }
  if (!a.trajectory_columns.empty()) {
    require_generic("--trajectory-columns", "--trajectory-format", a.trajectory_format);
    const std::vector<int> k = parse_columns(a.trajectory_columns, 8, "--trajectory-columns", "T,X,Y,Z,QX,QY,QZ,QW");
    traj.col_t = k[0];
    for (int i = 0; i < 3; ++i) traj.col_p[i] = k[1 + i];
    for (int i = 0; i < 4; ++i) traj.col_q[i] = k[4 + i];
    set_trajectory_format("generic", c);
  }
  if (!a.poses.empty()) set_pose_convention(a.poses, c.trajectory_format);
  if (!a.pose_rotation.empty()) set_pose_rotation(a.pose_rotation, c.trajectory_format);
  if (!a.pose_position.empty()) set_pose_position(a.pose_position, c.trajectory_format);
  if (!a.trajectory_frame.empty()) set_pose_frame(a.trajectory_frame, c.trajectory_format);
  if (!a.scale.empty()) c.solver.free_scale = a.scale == "free";
  return c;
}

void FlagList::set(const std::string& flag, const std::string& value) {
  for (auto& [f, v] : flags)
    if (f == flag) {
      v = value;
      return;
    }
  flags.emplace_back(flag, value);
}

void FlagList::set(const std::string& flag_and_value) {
  const size_t space = flag_and_value.find(' ');
  if (space == std::string::npos) set(flag_and_value, "");
  else set(flag_and_value.substr(0, space), flag_and_value.substr(space + 1));
}

std::string FlagList::text() const {
  std::string s;
  for (const auto& [f, v] : flags) s += " " + f + (v.empty() ? "" : " " + shell_word(v));
  return s;
}

std::string shell_word(const std::string& v) {
  bool plain = !v.empty();
  for (const char ch : v)
    if (!(std::isalnum(static_cast<unsigned char>(ch)) ||
          std::string_view("_-./:,=+@%^").find(ch) != std::string_view::npos))
      plain = false;
  if (plain) return v;
  std::string q = "'";
  for (const char ch : v) q += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return q + "'";
}

FlagList given_input_flags(const InputArgs& a) {
  FlagList l;
  for (const InputFlag& f : kInputFlags)
    if (!(a.*f.value).empty()) l.set(f.flag, a.*f.value);
  return l;
}

}  // namespace camimu
