// Plain data types shared by every stage. Timestamps are int64 nanoseconds.
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

namespace camimu {

// One IMU reading in the IMU (body) frame, units converted to SI on read.
struct ImuSample {
  int64_t t_ns = 0;
  Eigen::Vector3d gyro_radps = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_mps2 = Eigen::Vector3d::Zero();
};

// A stretch of the IMU stream with no samples, longer than the allowed gap.
// Intervals that overlap [start_ns, end_ns] are not used by later stages.
struct ImuGap {
  int64_t start_ns = 0;
  int64_t end_ns = 0;
  size_t line = 0;  // 1-based line of the sample after the gap
};

// Timing of one input stream (the IMU file, or each file of a split IMU): the steps between
// consecutive stamps. jitter_s is the robust spread of the steps (1.4826 x their median absolute
// deviation); a gap is a step longer than max_gap_periods median steps.
struct StreamStats {
  std::string name;  // imu | gyro | accel
  std::string path;
  size_t count = 0;
  double rate_hz = 0;  // 1 / median step
  double median_step_s = 0, jitter_s = 0, longest_step_s = 0;
  size_t gaps = 0;
  size_t dropped = 0;  // gyro samples with no accelerometer value (outside its span or in its gaps)
  std::string sha256;  // of this file, for a split IMU (filled by the pipeline)
};

// Where a series read from a recording came from (io/topic_readers.hpp); topic empty for files.
struct TopicSource {
  std::string topic, type;               // "/imu0", "sensor_msgs/Imu"
  std::string container;                 // "ROS 1 bag" | "MCAP" | "ROS 2 db3"
  std::string stamp;                     // header | receive
  std::string frame_id, child_frame_id;  // of the messages used (child: pose topics that carry one)
  size_t messages = 0;                   // messages on the topic
};

struct ImuSeries {
  std::string path;
  std::vector<ImuSample> samples;
  std::vector<ImuGap> gaps;
  std::vector<std::string> warnings;
  std::vector<StreamStats> streams;  // one per file read
  TopicSource source;
};

// One camera pose: T_world_cam (p_world = R_world_cam * p_cam + p_world_cam).
// Positions are in trajectory units (metric = scale * units).
struct StampedPose {
  int64_t t_ns = 0;
  Eigen::Quaterniond q_world_cam = Eigen::Quaterniond::Identity();
  Eigen::Vector3d p_world_cam = Eigen::Vector3d::Zero();
};

struct Trajectory {
  std::string path;
  std::vector<StampedPose> poses;
  std::vector<std::string> warnings;
  TopicSource source;
};

}  // namespace camimu
