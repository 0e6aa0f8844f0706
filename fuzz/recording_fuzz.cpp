// libFuzzer target: the recording readers (io/recording.hpp, io/topic_readers.hpp) over arbitrary
// file bytes: ROS 1 bags, MCAP and ROS 2 db3, told apart by their first bytes (the seed corpus
// holds one small file of each, tests/data/ros/recordings/). Each input is written to a file,
// since the containers are read from paths; then every topic is listed and /imu0 and the /tf
// transform world -> cam0 are read. InputError is the expected rejection; anything else, or a
// series that breaks the readers' guarantees (stamps strictly increasing, finite values, unit
// quaternions), is a finding.
#include <unistd.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

#include "camimu/core/errors.hpp"
#include "camimu/core/log.hpp"
#include "camimu/io/recording.hpp"
#include "camimu/io/topic_readers.hpp"

namespace {

const std::string& scratch_path() {
  static const std::string p = "/tmp/camimu_recording_fuzz_" + std::to_string(getpid());
  return p;
}

template <class F>
void expect_input_error_or_ok(F f) {
  try {
    f();
  } catch (const camimu::InputError&) {}
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  camimu::log::set_level(camimu::log::Level::quiet);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string& path = scratch_path();
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return 0;
  if (size > 0) std::fwrite(data, 1, size, f);
  std::fclose(f);

  expect_input_error_or_ok([&] { camimu::recording_topics(path); });
  expect_input_error_or_ok([&] {
    camimu::ImuFormat format;
    format.topic.name = "/imu0";
    const camimu::ImuSeries s = camimu::read_imu_topic(path, format);
    for (size_t i = 0; i < s.samples.size(); ++i) {
      if (!s.samples[i].gyro_radps.allFinite() || !s.samples[i].accel_mps2.allFinite()) __builtin_trap();
      if (i > 0 && s.samples[i].t_ns <= s.samples[i - 1].t_ns) __builtin_trap();
    }
  });
  expect_input_error_or_ok([&] {
    camimu::TrajectoryFormat format;
    format.topic = {"/tf", camimu::StampSource::header, "world", "cam0"};
    const camimu::Trajectory t = camimu::read_trajectory_topic(path, format);
    for (size_t i = 0; i < t.poses.size(); ++i) {
      const auto& p = t.poses[i];
      if (!p.p_world_cam.allFinite() || std::abs(p.q_world_cam.norm() - 1.0) > 1e-9) __builtin_trap();
      if (i > 0 && p.t_ns <= t.poses[i - 1].t_ns) __builtin_trap();
    }
  });
  return 0;
}
