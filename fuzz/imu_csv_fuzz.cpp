// libFuzzer target: parse_imu_csv_text over arbitrary bytes, with the EuRoC layout and with
// generic layouts (other delimiters, column orders and units). InputError is the expected way
// to reject bad input; anything else (crash, sanitizer report, other exception, hang, a
// returned series that breaks the reader's guarantees) is a finding.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "camimu/core/errors.hpp"
#include "camimu/core/log.hpp"
#include "camimu/io/imu_csv.hpp"
#include "camimu/io/imu_streams.hpp"

namespace {

// The guarantees of imu_csv.hpp: at least one sample, strictly increasing stamps, finite values.
void check_series(const camimu::ImuSeries& s) {
  if (s.samples.empty()) __builtin_trap();
  for (size_t i = 0; i < s.samples.size(); ++i) {
    const auto& x = s.samples[i];
    if (!x.gyro_radps.allFinite() || !x.accel_mps2.allFinite()) __builtin_trap();
    if (i > 0 && x.t_ns <= s.samples[i - 1].t_ns) __builtin_trap();
  }
}

void parse(std::string_view text, const camimu::ImuFormat& format) {
  try {
    check_series(camimu::parse_imu_csv_text(text, "fuzz.csv", format));
  } catch (const camimu::InputError&) {}
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  camimu::log::set_level(camimu::log::Level::quiet);  // warnings are expected; keep stderr clean
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);

  camimu::ImuFormat euroc;  // defaults: EuRoC, ns, rad/s, m/s^2
  parse(text, euroc);

  camimu::ImuFormat csv_swapped;  // accel before gyro, seconds, deg/s, g
  csv_swapped.kind = camimu::ImuFormat::Kind::generic;
  csv_swapped.col_t = 0;
  for (int k = 0; k < 3; ++k) csv_swapped.col_accel[k] = 1 + k, csv_swapped.col_gyro[k] = 4 + k;
  csv_swapped.time_unit = camimu::TimeUnit::s;
  csv_swapped.gyro_unit = camimu::GyroUnit::degps;
  csv_swapped.accel_unit = camimu::AccelUnit::g;
  parse(text, csv_swapped);

  camimu::ImuFormat blanks;  // any whitespace, time in the last used column, ms
  blanks.kind = camimu::ImuFormat::Kind::generic;
  blanks.delimiter = ' ';
  blanks.col_t = 7;
  blanks.time_unit = camimu::TimeUnit::ms;
  blanks.max_gap_periods = 1.5;
  parse(text, blanks);

  camimu::ImuFormat semicolon;  // ';' separated, us
  semicolon.kind = camimu::ImuFormat::Kind::generic;
  semicolon.delimiter = ';';
  semicolon.time_unit = camimu::TimeUnit::us;
  parse(text, semicolon);

  for (const auto kind : {camimu::ImuFormat::Kind::rostopic_csv, camimu::ImuFormat::Kind::ros2_csv}) {
    camimu::ImuFormat ros;
    ros.kind = kind;
    parse(text, ros);
  }

  // One stream of a split IMU (t x y z, delimiter detected), merged with itself.
  try {
    const camimu::VectorStream v =
        camimu::parse_vector_stream_text(text, "fuzz.txt", camimu::StreamFormat{}, camimu::Sensor::gyro);
    check_series(camimu::merge_imu_streams(v, v, camimu::ImuFormat{}));
  } catch (const camimu::InputError&) {}
  return 0;
}
