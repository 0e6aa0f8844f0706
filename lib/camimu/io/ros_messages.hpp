// Decoders of the ROS messages camimu reads from recordings, in both serializations
// (io/recording.hpp, MessageEncoding):
//   ROS 1: fields packed little-endian with no padding; string = u32 length + bytes;
//     std_msgs/Header = u32 seq, time {u32 sec, u32 nsec}, string frame_id.
//   CDR (ROS 2, XCDR1): a 4-byte encapsulation header {0x00, 0x01 little-endian | 0x00 big-endian,
//     options u16}; then each primitive is aligned to its size, counted from the byte after that
//     header; string = u32 length including the terminating NUL + bytes + NUL;
//     std_msgs/Header = builtin_interfaces/Time {i32 sec, u32 nanosec}, string frame_id.
//   Fixed arrays (float64[9], float64[36]) carry no length; sequences (TFMessage's transforms) a
//   u32 count first.
// Message layouts (field order as in the .msg files):
//   sensor_msgs/Imu: Header, Quaternion orientation, float64[9] orientation_covariance,
//     Vector3 angular_velocity, float64[9], Vector3 linear_acceleration, float64[9].
//   geometry_msgs/PoseStamped: Header, Pose {Point position, Quaternion orientation}.
//   geometry_msgs/PoseWithCovarianceStamped: Header, PoseWithCovariance {Pose, float64[36]}.
//   geometry_msgs/TransformStamped: Header, string child_frame_id, Transform {Vector3
//     translation, Quaternion rotation}.
//   nav_msgs/Odometry: Header, string child_frame_id, PoseWithCovariance, TwistWithCovariance.
//   tf2_msgs/TFMessage: TransformStamped[] transforms.
//   Point/Vector3 = 3 x float64 (x, y, z); Quaternion = 4 x float64 (x, y, z, w).
// A message shorter than its layout throws MessageDecodeError naming the field it ends in; the
// topic readers (io/topic_readers.hpp) add the file, topic and offset.
#pragma once
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "camimu/io/recording.hpp"

namespace camimu {

class MessageDecodeError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// "sensor_msgs/msg/Imu" -> "sensor_msgs/Imu" (ROS 2 names carry "/msg/").
std::string ros_type_name(const std::string& stored_type);

// The pose message types camimu reads, ROS 1 spelling.
const std::vector<std::string>& ros_pose_types();

struct RosHeader {
  int64_t stamp_ns = 0;
  std::string frame_id;
};

struct RosImu {
  RosHeader header;
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();     // rad/s
  Eigen::Vector3d linear_acceleration = Eigen::Vector3d::Zero();  // m/s^2
};

// One pose of child_frame_id in header.frame_id: p_parent = R(q) * p_child + position. For
// PoseStamped and PoseWithCovarianceStamped child_frame_id is empty.
struct RosPose {
  RosHeader header;
  std::string child_frame_id;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  double qx = 0, qy = 0, qz = 0, qw = 1;
};

RosImu decode_ros_imu(const uint8_t* data, size_t size, MessageEncoding encoding);

// Every pose in one message of `type` (ros_type_name spelling): one, or TFMessage's transforms.
// A type that is not in ros_pose_types() throws MessageDecodeError.
std::vector<RosPose> decode_ros_poses(const std::string& type, const uint8_t* data, size_t size,
                                      MessageEncoding encoding);

}  // namespace camimu
