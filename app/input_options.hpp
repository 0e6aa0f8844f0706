// The input options calibrate and inspect share: the files, their formats and conventions.
// Every key of the input layout that `inspect` prints has a flag here, so that inspect's
// suggested command line works without a config file.
#pragma once
#include <CLI/CLI.hpp>
#include <string>
#include <utility>
#include <vector>

#include "camimu/pipeline/config.hpp"

namespace camimu::app {

struct InputArgs {
  std::string config, imu, gyro, accel, trajectory, imu_format, trajectory_format, poses, pose_rotation, pose_position,
      scale, stamp, tf_frames;
  std::string imu_time_unit, trajectory_time_unit, gyro_unit, accel_unit, imu_delimiter, trajectory_delimiter,
      imu_columns, trajectory_columns, trajectory_frame;
};

void add_input_options(CLI::App* sub, InputArgs& args);

// The config file (or the defaults) with the command line's input options applied.
CalibrateConfig config_from(const InputArgs& args);

// A command line as (flag, value) pairs, in order; setting a flag again replaces its value.
struct FlagList {
  std::vector<std::pair<std::string, std::string>> flags;
  void set(const std::string& flag, const std::string& value);
  void set(const std::string& flag_and_value);  // "--pose-rotation R_cam_world"
  // " --flag value ..." with the values quoted for a POSIX shell where needed.
  std::string text() const;
};

// The input options as given on the command line.
FlagList given_input_flags(const InputArgs& args);

// A value as a POSIX shell word: unchanged when it is plain, else in single quotes.
std::string shell_word(const std::string& value);

}  // namespace camimu::app
