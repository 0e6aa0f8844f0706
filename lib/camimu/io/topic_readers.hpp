// IMU and trajectory series from a topic of a recording (io/recording.hpp): sensor_msgs/Imu into
// an ImuSeries, pose messages (io/ros_messages.hpp: PoseStamped, PoseWithCovarianceStamped,
// TransformStamped, Odometry, TFMessage) into a Trajectory of T_world_cam, with the same checks as
// the text readers (units, gaps, rate, quaternion norms, sign continuity, conventions).
//
// Stamps: TopicSelection::stamp = header (the message's header.stamp, default) or receive (the
// recorder's time). Messages are sorted by that stamp (recorders write in receive order, so
// header stamps may be out of order); a repeated stamp keeps the later message and warns, like a
// repeated line in a text file.
// TFMessage: only the transforms from parent_frame to child_frame are used (each TFMessage may
// carry many); none found is an InputError listing the frame pairs the topic holds. Other pose
// types: when parent/child frames are given they must match the messages' frame ids.
// A wrong message type (an IMU topic that is not sensor_msgs/Imu, a trajectory topic that is no
// pose type) is an InputError naming the type found and the types accepted. A message that cannot
// be decoded is an InputError "file: topic T, message N (offset O): ...".
#pragma once
#include <string>

#include "camimu/core/types.hpp"
#include "camimu/io/formats.hpp"

namespace camimu {

ImuSeries read_imu_topic(const std::string& path, const ImuFormat& format);
Trajectory read_trajectory_topic(const std::string& path, const TrajectoryFormat& format);

// "run.bag:/imu0" -> {"run.bag", "/imu0"} when the part before the last ':' followed by '/' is an
// existing file or folder that is not itself the whole path; otherwise {spec, ""}. ROS topic names
// start with '/', so a Windows drive letter or a plain file name never splits.
std::pair<std::string, std::string> split_topic_spec(const std::string& spec);

}  // namespace camimu
