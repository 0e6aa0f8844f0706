// Column layouts of ROS topic exports, so that they read without a column map (docs/formats.md).
//
// `rostopic-csv`: `rostopic echo -p [-b run.bag] TOPIC > file.csv` (ROS 1). A header line
//   `%time,field.header.seq,field.header.stamp,...` names every column; values are ',' separated,
//   stamps are integer ns. The stamp read is field.header.stamp (the sensor's time); %time is the
//   bag's record time with -b, which is late by the transport delay.
//   IMU: sensor_msgs/Imu (field.angular_velocity.x.., field.linear_acceleration.x..).
//   Poses: geometry_msgs/PoseStamped (field.pose.position.x, field.pose.orientation.x..),
//   PoseWithCovarianceStamped and nav_msgs/Odometry (field.pose.pose.*), TransformStamped
//   (field.transform.translation.*, field.transform.rotation.*).
// `ros2-csv`: `ros2 topic echo --csv TOPIC > file.csv` (ROS 2). No header line: each message is
//   one line of its fields in .msg order, the stamp as two fields sec, nanosec. The message type
//   follows from the field count: Imu 40; PoseStamped 10, TransformStamped 11,
//   PoseWithCovarianceStamped 46, Odometry 89.
// Either way the pose is the child frame's (the camera's or rig's) pose in the parent frame,
// T_world_cam: R_world_cam and the child's origin in the world.
#pragma once
#include <cstddef>
#include <string>
#include <string_view>

namespace camimu {

struct RosImuLayout {
  int col_t = 0;
  int col_t_nanosec = -1;  // >= 0: the stamp is sec (col_t) + nanosec (this column)
  int col_gyro[3] = {0, 0, 0}, col_accel[3] = {0, 0, 0};
  std::string message;  // e.g. "sensor_msgs/Imu"
};

struct RosPoseLayout {
  int col_t = 0;
  int col_t_nanosec = -1;
  int col_p[3] = {0, 0, 0};
  int col_q[4] = {0, 0, 0, 0};  // x, y, z, w
  std::string message;
};

// From a rostopic header line; InputError(path, line, "header", ...) naming the missing column
// and what the header does hold.
RosImuLayout rostopic_imu_layout(std::string_view header_line, const std::string& path, size_t line);
RosPoseLayout rostopic_pose_layout(std::string_view header_line, const std::string& path, size_t line);

// From the field count of a ros2 data line; InputError naming the counts it knows.
RosImuLayout ros2_imu_layout(size_t field_count, const std::string& path, size_t line);
RosPoseLayout ros2_pose_layout(size_t field_count, const std::string& path, size_t line);

// The layout of a whole export's text: from its first non-comment line, the header (rostopic)
// or a data line's field count (ros2).
RosImuLayout ros_imu_layout_of(std::string_view text, bool rostopic, const std::string& path);
RosPoseLayout ros_pose_layout_of(std::string_view text, bool rostopic, const std::string& path);

// When a header line names a known export, the format to set for it ("; this is a `rostopic echo
// -p` export: set imu.format: rostopic-csv"), else "". `key` is imu.format or trajectory.format.
std::string export_format_hint(std::string_view header_line, const std::string& key);

}  // namespace camimu
