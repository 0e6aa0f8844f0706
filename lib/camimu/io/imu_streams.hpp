// An IMU that comes as two files, one per sensor (Android SensorManager and iOS CoreMotion logs:
// gyroscope.txt and accelerometer.txt, `t x y z`), read and merged into one ImuSeries.
//
// Each file has its own StreamFormat (delimiter, columns, time unit); ImuFormat's gyro_unit and
// accel_unit convert the values. Both files must stamp on one clock.
// Merge: the gyro's stamps are kept and the accelerometer is linearly interpolated to each of
// them (at equal stamps that is the accelerometer's own sample). Preintegration holds each sample
// over the step after it, so the gyro, whose rotation error grows with every step, keeps its own
// rate; the accelerometer at any rate is resampled. A gyro sample is dropped when no accelerometer
// value brackets it: before the accelerometer's first or after its last sample, or inside an
// accelerometer gap (a step longer than max_gap_periods of its median step). The merged series
// then has a gap there, found and reported like any IMU gap, and intervals over it are not used.
// ImuSeries::streams holds the timing of each file (rate, jitter, gaps, dropped samples).
// Errors (InputError): those of the line parser (file, line, field "timestamp", "x", "y", "z"),
// and streams that do not overlap in time (different clocks), naming both spans.
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "camimu/core/types.hpp"
#include "camimu/io/formats.hpp"

namespace camimu {

// One file's samples, in the file's units.
struct VectorStream {
  std::string path;
  std::vector<int64_t> t_ns;
  std::vector<Eigen::Vector3d> xyz;
  std::vector<size_t> lines;  // 1-based file line of each sample
};

enum class Sensor { gyro, accel };  // names the fields (w_x or a_x) and settings (imu.gyro.*) in messages

VectorStream parse_vector_stream_text(std::string_view text, const std::string& path, const StreamFormat& format,
                                      Sensor sensor);

// Merges onto the gyro's stamps (see above). gyro and accel are in the files' units.
ImuSeries merge_imu_streams(const VectorStream& gyro, const VectorStream& accel, const ImuFormat& format);

ImuSeries read_imu_streams(const std::string& gyro_path, const std::string& accel_path, const ImuFormat& format);

}  // namespace camimu
