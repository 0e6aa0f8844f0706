// A layout guessed from a file's first lines, for `camimu inspect` when no format is given. The
// guess covers what the text shows: the delimiter, the field count, a header naming the columns
// (rostopic, EuRoC's `q_RS_w` first), and the time unit from the spacing of the first stamps.
// What the text cannot show (the quaternion's order without a header, the poses' direction, the
// units of the values) is left to the readings test (pipeline/readings.hpp).
#pragma once
#include <string>

#include "camimu/io/formats.hpp"

namespace camimu {

struct SniffedImu {
  ImuFormat format;
  std::string name;         // the format name as in a config: euroc, generic, rostopic-csv, ros2-csv
  std::string description;  // what was guessed, for the user
};

struct SniffedTrajectory {
  TrajectoryFormat format;
  std::string name;
  std::string description;
};

// InputError(path, line, "", ...) when the file has no data line or a layout no guess fits.
SniffedImu sniff_imu(const std::string& path);
SniffedTrajectory sniff_trajectory(const std::string& path);

// The time unit of one stream file of a split IMU (`t x y z`), from its first stamps.
TimeUnit sniff_stream_time_unit(const std::string& path);

}  // namespace camimu
