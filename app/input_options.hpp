// The input options calibrate and inspect share: the files, their formats and conventions.
#pragma once
#include <CLI/CLI.hpp>
#include <string>

#include "camimu/pipeline/config.hpp"

namespace camimu::app {

struct InputArgs {
  std::string config, imu, gyro, accel, trajectory, imu_format, trajectory_format, poses, pose_rotation, pose_position,
      scale, stamp, tf_frames;
};

void add_input_options(CLI::App* sub, InputArgs& args);

// The config file (or the defaults) with the command line's input options applied.
CalibrateConfig config_from(const InputArgs& args);

}  // namespace camimu::app
