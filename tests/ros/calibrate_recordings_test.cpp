// The bundled sample written into ROS 1 bags, MCAP files (three writers, three codecs) and a
// ROS 2 db3 by independent writers (tests/ros/make_recordings.py) calibrates to the CSV result,
// to the last digit: every key of calibration.yaml but the inputs' description and the run
// times is equal. Also: receive stamps shift the offset by exactly the recorder's delays.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cstdlib>
#include <string>

#include "support/paths.hpp"
#include "support/sim_helpers.hpp"

namespace camimu {
namespace {

#define REQUIRE_RECORDINGS(dir)                                                                          \
  const std::string dir = test::generated_ros_recordings_dir();                                          \
  if (dir.empty()) {                                                                                     \
    const char* ci = std::getenv("CI");                                                                  \
    if (ci && std::string(ci) == "true") FAIL() << "CI=true but no generated ROS recordings found";      \
    GTEST_SKIP() << "no generated recordings (ctest's RosRecordings.Make needs pip to install rosbags)"; \
  }

// calibration.yaml without what legitimately differs: inputs (paths, formats, hashes, topics)
// and the solver's run times.
std::string comparable(const std::string& out_dir) {
  YAML::Node y = YAML::LoadFile(out_dir + "/calibration.yaml");
  y.remove("inputs");
  y["solver"].remove("time_s");
  y["solver"].remove("stage_times_s");
  YAML::Emitter e;
  e.SetDoublePrecision(17);
  e << y;
  return e.c_str();
}

// Runs `camimu calibrate` with the sample's config and `inputs`; returns the output dir.
std::string calibrate(const std::string& tag, const std::string& inputs) {
  const std::string out = test::make_temp_dir("ros_" + tag);
  const std::string cmd = test::sh_quote(test::camimu_binary()) + " calibrate --config " +
                          test::sh_quote(test::data_dir() + "/calibrate.yaml") + " " + inputs + " --output-dir " +
                          test::sh_quote(out) + " -q";
  EXPECT_EQ(test::run_command(cmd, out + "/run.stdout", out + "/run.stderr"), 0) << cmd << "\n"
                                                                         << test::read_text(out + "/run.stderr");
  return out;
}

TEST(RosRecordings, EveryContainerCalibratesToTheCsvResult) {
  REQUIRE_RECORDINGS(dir);
  const std::string csv = comparable(calibrate("csv", ""));
  struct Case {
    const char* file;
    const char* pose_topic;
  };
  // Each pose message type at least once; /tf needs its frame pair.
  const Case cases[] = {{"sample.bag", "/cam0/pose"},          {"sample_bz2.bag", "/tf --tf-frames world,cam0"},
                        {"sample_lz4.bag", "/cam0/odom"},      {"sample_none.mcap", "/cam0/transform"},
                        {"sample_lz4.mcap", "/cam0/pose_cov"}, {"sample_zstd.mcap", "/tf --tf-frames world,cam0"},
                        {"sample_rosbags_mcap", "/cam0/pose"}, {"sample_db3", "/cam0/odom"}};
  for (const Case& c : cases) {
    const std::string file = dir + "/" + c.file;
    const std::string out = calibrate(c.file, "--imu " + test::sh_quote(file + ":/imu0") + " --trajectory " +
                                                  test::sh_quote(file) + ":" + c.pose_topic);
    EXPECT_EQ(comparable(out), csv) << c.file << " " << c.pose_topic;
    const YAML::Node in = YAML::LoadFile(out + "/calibration.yaml")["inputs"];
    EXPECT_EQ(in["imu"]["topic"]["name"].as<std::string>(), "/imu0") << c.file;
    EXPECT_EQ(in["imu"]["topic"]["frame_id"].as<std::string>(), "imu0") << c.file;
    EXPECT_EQ(in["trajectory"]["topic"]["frame_id"].as<std::string>(), "world") << c.file;
  }
}

TEST(RosRecordings, ReceiveStampsShiftTheOffsetByTheRecorderDelays) {
  REQUIRE_RECORDINGS(dir);
  const std::string file = test::sh_quote(dir + "/sample_lz4.mcap");
  const auto offset = [](const std::string& out) {
    return YAML::LoadFile(out + "/calibration.yaml")["time_offset_s"].as<double>();
  };
  const double header = offset(calibrate("header", "--imu " + file + ":/imu0 --trajectory " + file + ":/cam0/pose"));
  const double receive =
      offset(calibrate("receive", "--imu " + file + ":/imu0 --trajectory " + file + ":/cam0/pose --stamp receive"));
  // The writer received the IMU 3 ms and the poses 7 ms after their header stamps, so with receive
  // stamps t_imu = t_cam + offset holds with an offset 4 ms smaller. 1 us: the solver's tolerance
  // on the offset (its sigma here is 22 us), far below the 4 ms shift.
  EXPECT_NEAR(receive - header, -0.004, 1e-6);
}

// `camimu inspect RECORDING` on the committed small MCAP: every topic with its use, the /tf frame
// pairs, a command line; exit 0. A text file is no recording: exit 2.
TEST(RosRecordings, InspectListsTopicsAndTheirUse) {
  const std::string mcap = test::source_dir() + "/tests/data/ros/recordings/small_lz4.mcap";
  const std::string out = test::make_temp_dir("inspect_recording") + "/stdout";
  ASSERT_EQ(test::run_command(test::sh_quote(test::camimu_binary()) + " inspect " + test::sh_quote(mcap), out), 0);
  const std::string text = test::read_text(out);
  EXPECT_NE(text.find("MCAP, 6 topic(s)"), std::string::npos) << text;
  EXPECT_NE(text.find("IMU (--imu " + mcap + ":/imu0)"), std::string::npos) << text;
  EXPECT_NE(text.find("poses (--trajectory " + mcap + ":/cam0/odom)"), std::string::npos) << text;
  EXPECT_NE(text.find("world -> cam0: 3 transforms  (--tf-frames world,cam0)"), std::string::npos) << text;
  EXPECT_NE(text.find("camimu calibrate --imu " + mcap + ":/imu0 --trajectory " + mcap + ":/cam0/odom"),
            std::string::npos)
      << text;
  EXPECT_EQ(test::run_command(test::sh_quote(test::camimu_binary()) + " inspect " +
                              test::sh_quote(test::data_dir() + "/imu0.csv")),
            2);
}

}  // namespace
}  // namespace camimu
