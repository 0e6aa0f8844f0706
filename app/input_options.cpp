// Input options shared by calibrate and inspect (input_options.hpp).
#include "input_options.hpp"

namespace camimu::app {

void add_input_options(CLI::App* sub, InputArgs& a) {
  sub->add_option("--config", a.config, "YAML config with paths and options")->check(CLI::ExistingFile);
  sub->add_option("--imu", a.imu, "IMU CSV file");
  sub->add_option("--gyro", a.gyro, "Gyroscope file of an IMU split in two (t x y z; with --accel)");
  sub->add_option("--accel", a.accel, "Accelerometer file of an IMU split in two (t x y z; with --gyro)");
  sub->add_option("--trajectory", a.trajectory, "Camera trajectory file");
  sub->add_option("--imu-format", a.imu_format, "euroc | kalibr | generic | rostopic-csv | ros2-csv (default euroc)");
  sub->add_option("--trajectory-format", a.trajectory_format,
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
  if (!a.imu.empty()) c.imu_path = a.imu;
  if (!a.gyro.empty()) c.gyro_path = a.gyro;
  if (!a.accel.empty()) c.accel_path = a.accel;
  if (!a.trajectory.empty()) c.trajectory_path = a.trajectory;
  if (!a.imu_format.empty()) set_imu_format(a.imu_format, c);
  if (!a.trajectory_format.empty()) set_trajectory_format(a.trajectory_format, c);
  if (!a.poses.empty()) set_pose_convention(a.poses, c.trajectory_format);
  if (!a.pose_rotation.empty()) set_pose_rotation(a.pose_rotation, c.trajectory_format);
  if (!a.pose_position.empty()) set_pose_position(a.pose_position, c.trajectory_format);
  if (!a.scale.empty()) c.solver.free_scale = a.scale == "free";
  return c;
}

}  // namespace camimu::app
