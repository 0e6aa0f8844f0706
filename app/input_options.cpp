// Input options shared by calibrate and inspect (input_options.hpp).
#include "input_options.hpp"

#include <tuple>

#include "camimu/core/errors.hpp"
#include "camimu/io/topic_readers.hpp"

namespace camimu::app {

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
  sub->add_option("--poses", a.poses, "T_world_cam (default) or T_cam_world")
      ->check(CLI::IsMember({"T_world_cam", "T_cam_world"}));
  sub->add_option("--pose-rotation", a.pose_rotation,
                  "The file's rotation: R_world_cam (default; camera to world) or R_cam_world (world to camera)")
      ->check(CLI::IsMember({"R_world_cam", "R_cam_world"}));
  sub->add_option("--pose-position", a.pose_position,
                  "The file's position: p_world_cam (default; the camera centre) or p_cam_world (T_cam_world's "
                  "translation)")
      ->check(CLI::IsMember({"p_world_cam", "camera_centre", "p_cam_world", "t_cam_world"}));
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
  if (!a.poses.empty()) set_pose_convention(a.poses, c.trajectory_format);
  if (!a.pose_rotation.empty()) set_pose_rotation(a.pose_rotation, c.trajectory_format);
  if (!a.pose_position.empty()) set_pose_position(a.pose_position, c.trajectory_format);
  if (!a.scale.empty()) c.solver.free_scale = a.scale == "free";
  return c;
}

}  // namespace camimu::app
