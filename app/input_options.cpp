// Input options shared by calibrate and inspect (input_options.hpp).
#include "input_options.hpp"

#include <cstdlib>
#include <tuple>

#include "camimu/core/errors.hpp"
#include "camimu/io/topic_readers.hpp"

namespace camimu::app {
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

void add_input_options(CLI::App* sub, InputArgs& a) {
  sub->add_option("--config", a.config, "YAML config with paths and options")->check(CLI::ExistingFile);
  sub->add_option("--imu", a.imu,
                  "IMU CSV file, or RECORDING:TOPIC (a ROS 1 .bag, .mcap or ROS 2 .db3; sensor_msgs/Imu)");
  sub->add_option("--gyro", a.gyro, "Gyroscope file of an IMU split in two (t x y z; with --accel)");
  sub->add_option("--accel", a.accel, "Accelerometer file of an IMU split in two (t x y z; with --gyro)");
  sub->add_option("--trajectory", a.trajectory,
                  "Camera trajectory file, or RECORDING:TOPIC (PoseStamped, PoseWithCovarianceStamped, "
                  "TransformStamped, Odometry or /tf with --tf-frames)");
  sub->add_option("--tf-frames", a.tf_frames,
                  "PARENT,CHILD: the transform of a trajectory topic to use (required for tf2_msgs/TFMessage)");
  sub->add_option("--stamp", a.stamp, "Stamps of recording topics: header (default) or receive (the recorder's time)")
      ->check(CLI::IsMember({"header", "receive"}));
  sub->add_option("--imu-format", a.imu_format, "euroc | kalibr | generic | rostopic-csv | ros2-csv (default euroc)");
  sub->add_option(
      "--trajectory-format", a.trajectory_format,
      "tum | euroc-csv | generic | rostopic-csv | ros2-csv | orbslam3 | ... (default tum; docs/formats.md)");
  sub->add_option("--imu-time-unit", a.imu_time_unit,
                  "Unit of the IMU stamps (imu.time_unit; both files of a split IMU): s | ms | us | ns (default ns)")
      ->check(CLI::IsMember({"s", "ms", "us", "ns"}));
  sub->add_option("--trajectory-time-unit", a.trajectory_time_unit,
                  "Unit of the trajectory stamps (trajectory.time_unit; tum, generic): s | ms | us | ns (default s)")
      ->check(CLI::IsMember({"s", "ms", "us", "ns"}));
  sub->add_option("--gyro-unit", a.gyro_unit, "imu.gyro_unit: radps (default) | degps")
      ->check(CLI::IsMember({"radps", "degps", "rad/s", "deg/s"}));
  sub->add_option("--accel-unit", a.accel_unit, "imu.accel_unit: mps2 (default) | g")
      ->check(CLI::IsMember({"mps2", "m/s^2", "g"}));
  sub->add_option("--imu-delimiter", a.imu_delimiter,
                  "imu.delimiter: one character, tab or space (any blanks); reads the IMU file as generic");
  sub->add_option("--trajectory-delimiter", a.trajectory_delimiter,
                  "trajectory.delimiter: one character, tab or space (any blanks); reads the trajectory as generic");
  sub->add_option("--imu-columns", a.imu_columns,
                  "T,GX,GY,GZ,AX,AY,AZ: 0-based columns of time, gyro and accelerometer (imu.columns); reads the "
                  "IMU file as generic");
  sub->add_option("--trajectory-columns", a.trajectory_columns,
                  "T,X,Y,Z,QX,QY,QZ,QW: 0-based columns of time, position and quaternion, listed x y z w whatever "
                  "their order in the file (trajectory.columns); reads the trajectory as generic");
  sub->add_option("--poses", a.poses, "T_world_cam (default) or T_cam_world")
      ->check(CLI::IsMember({"T_world_cam", "T_cam_world"}));
  sub->add_option("--pose-rotation", a.pose_rotation,
                  "The file's rotation: R_world_cam (default; camera to world) or R_cam_world (world to camera)")
      ->check(CLI::IsMember({"R_world_cam", "R_cam_world"}));
  sub->add_option("--pose-position", a.pose_position,
                  "The file's position: p_world_cam (default; the camera centre) or p_cam_world (T_cam_world's "
                  "translation)")
      ->check(CLI::IsMember({"p_world_cam", "camera_centre", "p_cam_world", "t_cam_world"}));
  sub->add_option("--trajectory-frame", a.trajectory_frame,
                  "What the poses are of (trajectory.frame): camera (default) | body (the IMU's body: mocap, INS) | "
                  "marker; names the result T_imu_cam, T_imu_body or T_imu_marker")
      ->check(CLI::IsMember({"camera", "body", "marker"}));
  sub->add_option("--scale", a.scale, "fixed (default; metric trajectory) | free (monocular SLAM)")
      ->check(CLI::IsMember({"fixed", "free"}));
}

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
  const std::pair<const char*, const std::string*> all[] = {
      {"--config", &a.config},
      {"--imu", &a.imu},
      {"--gyro", &a.gyro},
      {"--accel", &a.accel},
      {"--trajectory", &a.trajectory},
      {"--tf-frames", &a.tf_frames},
      {"--stamp", &a.stamp},
      {"--imu-format", &a.imu_format},
      {"--trajectory-format", &a.trajectory_format},
      {"--imu-time-unit", &a.imu_time_unit},
      {"--trajectory-time-unit", &a.trajectory_time_unit},
      {"--gyro-unit", &a.gyro_unit},
      {"--accel-unit", &a.accel_unit},
      {"--imu-delimiter", &a.imu_delimiter},
      {"--trajectory-delimiter", &a.trajectory_delimiter},
      {"--imu-columns", &a.imu_columns},
      {"--trajectory-columns", &a.trajectory_columns},
      {"--poses", &a.poses},
      {"--pose-rotation", &a.pose_rotation},
      {"--pose-position", &a.pose_position},
      {"--trajectory-frame", &a.trajectory_frame},
      {"--scale", &a.scale},
  };
  for (const auto& [flag, value] : all)
    if (!value->empty()) l.set(flag, *value);
  return l;
}

}  // namespace camimu::app
