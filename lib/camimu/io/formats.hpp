// Input format descriptions: how to read an IMU file and a trajectory file.
// Filled from the config (io/config.*) or the command line; consumed by the readers.
#pragma once
#include <cstdint>
#include <string>

namespace camimu {

enum class TimeUnit { s, ms, us, ns };
enum class GyroUnit { radps, degps };
enum class AccelUnit { mps2, g };

// Which time a message from a recording (io/topic_readers.hpp) is stamped with: its header's
// stamp (the sensor's or driver's time; default) or the recorder's receive time.
enum class StampSource { header, receive };

// A topic in a ROS 1 bag, MCAP file or ROS 2 db3 bag (io/recording.hpp). Empty `name`: the input
// is a text file. For tf2_msgs/TFMessage topics (/tf) the pose is the transform from
// parent_frame to child_frame, both required.
struct TopicSelection {
  std::string name;
  StampSource stamp = StampSource::header;
  std::string parent_frame, child_frame;
};

// One three-axis stream of an IMU that comes as two files (phone logs: gyroscope.txt and
// accelerometer.txt, `t x y z`). delimiter '\0' = detected from the first data line (',' when it
// holds one, else ';', '\t' or blanks); ' ' = any run of blanks.
struct StreamFormat {
  char delimiter = '\0';
  int col_t = 0;
  int col_xyz[3] = {1, 2, 3};
  TimeUnit time_unit = TimeUnit::ns;
};

// IMU CSV. `euroc` (also Kalibr's imu csv): t[ns], wx, wy, wz [rad/s], ax, ay, az [m/s^2],
// header line optional ('#'-prefixed or non-numeric first line). `generic`: the column map,
// delimiter and units below. Column indices are 0-based.
// `rostopic_csv`, `ros2_csv`: ROS topic exports, columns found by name or count (io/ros_csv.hpp).
struct ImuFormat {
  enum class Kind { euroc, generic, rostopic_csv, ros2_csv } kind = Kind::euroc;
  char delimiter = ',';
  int col_t = 0;
  int col_gyro[3] = {1, 2, 3};
  int col_accel[3] = {4, 5, 6};
  TimeUnit time_unit = TimeUnit::ns;
  GyroUnit gyro_unit = GyroUnit::radps;
  AccelUnit accel_unit = AccelUnit::mps2;
  double standard_gravity_mps2 = 9.80665;  // for accel_unit g
  // A step between samples longer than this many median sample periods is a gap.
  double max_gap_periods = 5.0;
  // Layouts of the two files of a split IMU (io/imu_streams.hpp); gyro_unit and accel_unit above
  // apply to them.
  StreamFormat gyro_stream, accel_stream;
  // sensor_msgs/Imu messages of a recording instead of a text file (the layout above is unused).
  TopicSelection topic;
};

// What a trajectory file's rotation and position mean. Our poses are T_world_cam; files hold:
//   rotation R_world_cam (camera to world; TUM, EuRoC) or R_cam_world (world to camera; COLMAP,
//     most SfM and photogrammetry);
//   position p_world_cam (the camera centre in the world; TUM, EuRoC, the phone's SfM) or
//     p_cam_world (the translation of T_cam_world = -R_cam_world * centre; COLMAP's tvec).
// `poses: T_cam_world` sets both to the _cam_world meaning.
enum class PoseRotation { R_world_cam, R_cam_world };
enum class PosePosition { p_world_cam, p_cam_world };
// What the poses are of (trajectory.frame): a camera (the default; visual SLAM, SfM), the body
// the IMU is on (mocap of the IMU body, an INS), or a mocap marker body. The math is the same;
// the result is named for it: T_imu_cam, T_imu_body or T_imu_marker.
enum class PoseFrame { camera, body, marker };

// Trajectory file. `tum`: t[s] tx ty tz qx qy qz qw, whitespace separated, '#' comments.
// `euroc_csv`: t[ns], px, py, pz, qw, qx, qy, qz[, anything more] (EuRoC ground truth).
// `generic`: the column map, delimiter (' ' means any whitespace), quaternion order and time unit.
// Presets of other tools' outputs (docs/formats.md); their layout is fixed, like tum's:
// `orbslam3`: TUM order; time in s, or in ns when the stamps cannot be seconds (ORB-SLAM3's
//   EuRoC-style CameraTrajectory.txt / KeyFrameTrajectory.txt write ns).
// `orbslam3_euroc_gt`: ORB-SLAM3's EuRoC *_GT.txt: t[ns] tx ty tz a b c d, whitespace separated,
//   where (a,b,c,d) read as (w,x,y,z) is the conjugate of q_world_cam; the reader undoes it.
// `openvins`: TUM order, time in s, extra (covariance) columns allowed.
// `vins_fusion`: t, px, py, pz, qw, qx, qy, qz[, v, ...], ',' separated (trailing ',' allowed);
//   time in ns, or in s when the stamps look like seconds (fractional, below ~9.2e9).
// `hand_eye_csv`: ETH hand_eye_calibration CSV: t[s], x, y, z, qx, qy, qz, qw, ',' separated.
// `rostopic_csv`, `ros2_csv`: ROS exports of pose, odometry and transform topics (io/ros_csv.hpp).
struct TrajectoryFormat {
  enum class Kind {
    tum,
    euroc_csv,
    generic,
    orbslam3,
    orbslam3_euroc_gt,
    openvins,
    vins_fusion,
    hand_eye_csv,
    rostopic_csv,
    ros2_csv
  } kind = Kind::tum;
  char delimiter = ' ';
  int col_t = 0;
  int col_p[3] = {1, 2, 3};
  int col_q[4] = {4, 5, 6, 7};  // columns of qx, qy, qz, qw
  TimeUnit time_unit = TimeUnit::s;
  PoseRotation rotation = PoseRotation::R_world_cam;
  PosePosition position = PosePosition::p_world_cam;
  PoseFrame frame = PoseFrame::camera;
  // Pose messages of a recording instead of a text file (ros_pose_types() in io/ros_messages.hpp).
  TopicSelection topic;
};

}  // namespace camimu
