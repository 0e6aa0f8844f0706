// The input options calibrate and inspect share: the files, their formats and conventions, as
// one table (kInputFlags) that app/input_options.cpp registers with the command line, that
// config_from applies and given_input_flags lists, and that
// tests/pipeline/input_options_test.cpp checks against README.md and docs/config.md. Every key of
// the input layout that `inspect` prints has a flag here, so that inspect's suggested command
// line works without a config file.
#pragma once
#include <array>
#include <string>
#include <utility>
#include <vector>

#include "camimu/pipeline/config.hpp"

namespace camimu {

// The flags' values as given (empty: not given).
struct InputArgs {
  std::string config, imu, gyro, accel, trajectory, imu_format, trajectory_format, poses, pose_rotation, pose_position,
      scale, stamp, tf_frames;
  std::string imu_time_unit, trajectory_time_unit, gyro_unit, accel_unit, imu_delimiter, trajectory_delimiter,
      imu_columns, trajectory_columns, trajectory_frame;
};

// One row per flag: the flag, the field it fills, its help line, the words it takes (nullptr
// ends the list; none: any text) and the config key(s) it stands for ("" for --config).
struct InputFlag {
  const char* flag;
  std::string InputArgs::*value;
  const char* help;
  std::array<const char*, 5> words;
  const char* key;
};
extern const std::array<InputFlag, 22> kInputFlags;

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

// The input options as given on the command line, in kInputFlags' order.
FlagList given_input_flags(const InputArgs& args);

// A value as a POSIX shell word: unchanged when it is plain, else in single quotes.
std::string shell_word(const std::string& value);

}  // namespace camimu
