// Tests of the ROS export formats (io/ros_csv.hpp) on fixtures laid out as rostopic echo -p and
// ros2 topic echo --csv write them (tests/data/ros/README.md names the code each layout follows):
// every fixture of one message kind holds the same messages, so each must read to the same
// stamps and values; the stamp is the header's, not the record time; and the errors name what
// is missing.
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "camimu/core/errors.hpp"
#include "camimu/core/log.hpp"
#include "camimu/io/imu_csv.hpp"
#include "camimu/io/trajectory_reader.hpp"
#include "support/paths.hpp"

namespace camimu {
namespace {

std::string ros_csv_fixture(const std::string& name) { return test::source_dir() + "/tests/data/ros/" + name; }

ImuFormat imu_format(ImuFormat::Kind kind) {
  ImuFormat f;
  f.kind = kind;
  return f;
}
TrajectoryFormat pose_format(TrajectoryFormat::Kind kind) {
  TrajectoryFormat f;
  f.kind = kind;
  return f;
}

class RosCsvTest : public ::testing::Test {
 protected:
  void SetUp() override { log::set_level(log::Level::quiet); }
  void TearDown() override { log::set_level(log::Level::warn); }
  std::string write(const std::string& name, const std::string& content) {
    if (dir_.empty()) dir_ = test::make_temp_dir("io_ros");
    const std::string path = dir_ + "/" + name;
    std::ofstream(path, std::ios::binary) << content;
    return path;
  }
  std::string dir_;
};

TEST_F(RosCsvTest, RostopicImuReadsHeaderStampAndFields) {
  const ImuSeries s = read_imu_csv(ros_csv_fixture("rostopic_imu.csv"), imu_format(ImuFormat::Kind::rostopic_csv));
  ASSERT_EQ(s.samples.size(), 8u);
  // Row 1: %time 1403636579758968064 (record), field.header.stamp 1403636579758555392.
  EXPECT_EQ(s.samples[0].t_ns, 1403636579758555392LL);
  EXPECT_DOUBLE_EQ(s.samples[0].gyro_radps.x(), 0.012616113);
  EXPECT_DOUBLE_EQ(s.samples[0].gyro_radps.y(), -0.02);
  EXPECT_DOUBLE_EQ(s.samples[0].gyro_radps.z(), 0.043115053);
  EXPECT_DOUBLE_EQ(s.samples[0].accel_mps2.x(), 0.1047);
  EXPECT_DOUBLE_EQ(s.samples[0].accel_mps2.y(), -0.315);
  EXPECT_DOUBLE_EQ(s.samples[0].accel_mps2.z(), 9.7286);
  EXPECT_EQ(s.samples[1].t_ns, 1403636579763555584LL);
}

TEST_F(RosCsvTest, Ros2ImuReadsTheSameMessages) {
  const ImuSeries a = read_imu_csv(ros_csv_fixture("rostopic_imu.csv"), imu_format(ImuFormat::Kind::rostopic_csv));
  const ImuSeries b = read_imu_csv(ros_csv_fixture("ros2_imu.csv"), imu_format(ImuFormat::Kind::ros2_csv));
  ASSERT_EQ(a.samples.size(), b.samples.size());
  for (size_t i = 0; i < a.samples.size(); ++i) {
    EXPECT_EQ(a.samples[i].t_ns, b.samples[i].t_ns) << i;  // sec + nanosec, exactly
    EXPECT_EQ(a.samples[i].gyro_radps, b.samples[i].gyro_radps) << i;
    EXPECT_EQ(a.samples[i].accel_mps2, b.samples[i].accel_mps2) << i;
  }
}

TEST_F(RosCsvTest, EveryPoseMessageKindReadsTheSamePoses) {
  const Trajectory ref =
      read_trajectory(ros_csv_fixture("rostopic_pose.csv"), pose_format(TrajectoryFormat::Kind::rostopic_csv));
  ASSERT_EQ(ref.poses.size(), 8u);
  EXPECT_EQ(ref.poses[0].t_ns, 1403636579758555392LL);
  EXPECT_DOUBLE_EQ(ref.poses[0].p_world_cam.x(), 4.688319);
  EXPECT_DOUBLE_EQ(ref.poses[0].p_world_cam.z(), 0.783338);
  EXPECT_NEAR(ref.poses[0].q_world_cam.z(), 0.381789503387, 1e-12);
  EXPECT_NEAR(ref.poses[0].q_world_cam.w(), 0.924178604431, 1e-12);
  const std::pair<const char*, TrajectoryFormat::Kind> others[] = {
      {"rostopic_pose_cov.csv", TrajectoryFormat::Kind::rostopic_csv},
      {"rostopic_odometry.csv", TrajectoryFormat::Kind::rostopic_csv},
      {"rostopic_transform.csv", TrajectoryFormat::Kind::rostopic_csv},
      {"ros2_pose.csv", TrajectoryFormat::Kind::ros2_csv},
      {"ros2_odometry.csv", TrajectoryFormat::Kind::ros2_csv},
  };
  for (const auto& [name, kind] : others) {
    const Trajectory t = read_trajectory(ros_csv_fixture(name), pose_format(kind));
    ASSERT_EQ(t.poses.size(), ref.poses.size()) << name;
    for (size_t i = 0; i < t.poses.size(); ++i) {
      EXPECT_EQ(t.poses[i].t_ns, ref.poses[i].t_ns) << name << " " << i;
      EXPECT_TRUE(t.poses[i].p_world_cam.isApprox(ref.poses[i].p_world_cam, 1e-12)) << name << " " << i;
      EXPECT_NEAR(std::abs(t.poses[i].q_world_cam.dot(ref.poses[i].q_world_cam)), 1.0, 1e-12) << name << " " << i;
    }
  }
}

TEST_F(RosCsvTest, AnImuExportReadAsPosesNamesWhatIsMissing) {
  try {
    read_trajectory(ros_csv_fixture("rostopic_imu.csv"), pose_format(TrajectoryFormat::Kind::rostopic_csv));
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 1u);
    EXPECT_EQ(e.field(), "header");
    EXPECT_NE(e.message().find("no pose columns"), std::string::npos) << e.message();
  }
  try {
    read_imu_csv(ros_csv_fixture("rostopic_pose.csv"), imu_format(ImuFormat::Kind::rostopic_csv));
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "header");
    EXPECT_NE(e.message().find("no column field.angular_velocity.x: this is not a sensor_msgs/Imu export"),
              std::string::npos)
        << e.message();
  }
}

TEST_F(RosCsvTest, Ros2FieldCountsNameTheKnownMessages) {
  try {
    read_imu_csv(ros_csv_fixture("ros2_pose.csv"), imu_format(ImuFormat::Kind::ros2_csv));
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 1u);
    EXPECT_NE(e.message().find("has 40 fields; this one has 10"), std::string::npos) << e.message();
  }
  try {
    read_trajectory(ros_csv_fixture("ros2_imu.csv"), pose_format(TrajectoryFormat::Kind::ros2_csv));
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(e.message().find("89 (Odometry); this one has 40"), std::string::npos) << e.message();
  }
}

TEST_F(RosCsvTest, Ros2NanosecOutOfRangeIsAnError) {
  std::string line = "1403636579,1000000000,imu4";
  for (int k = 3; k < 40; ++k) line += ",0.5";
  try {
    read_imu_csv(write("bad_nsec.csv", line + "\n"), imu_format(ImuFormat::Kind::ros2_csv));
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "timestamp");
    EXPECT_NE(e.message().find("outside 0..999999999"), std::string::npos) << e.message();
  }
}

TEST_F(RosCsvTest, DefaultFormatsOnARostopicExportSayWhichFormatToSet) {
  try {
    read_imu_csv(ros_csv_fixture("rostopic_imu.csv"), ImuFormat{});
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 2u);
    EXPECT_NE(e.message().find("this is a `rostopic echo -p` export: set imu.format: rostopic-csv"), std::string::npos)
        << e.message();
  }
  try {
    read_trajectory(ros_csv_fixture("rostopic_odometry.csv"), TrajectoryFormat{});
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(e.message().find("set trajectory.format: rostopic-csv"), std::string::npos) << e.message();
  }
}

// Found by trajectory_fuzz: a header can name a pose column beyond the 128 fields a line is split
// into (reading it was out of bounds); that is an input error naming the field.
TEST_F(RosCsvTest, PoseColumnBeyondTheSplitLimitIsAnError) {
  std::string header = "%time,field.header.seq,field.header.stamp";
  for (int k = 0; k < 150; ++k) header += ",field.extra" + std::to_string(k);
  header +=
      ",field.pose.position.x,field.pose.position.y,field.pose.position.z,field.pose.orientation.x,"
      "field.pose.orientation.y,field.pose.orientation.z,field.pose.orientation.w";
  try {
    read_trajectory(write("wide.csv", header + "\n1,2,3\n"), pose_format(TrajectoryFormat::Kind::rostopic_csv));
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "px");
    EXPECT_NE(e.message().find("beyond the 128 columns"), std::string::npos) << e.message();
  }
}

TEST_F(RosCsvTest, PlotJugglerExportIsNamed) {
  try {
    read_imu_csv(ros_csv_fixture("plotjuggler_imu.csv"), imu_format(ImuFormat::Kind::rostopic_csv));
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(e.message().find("PlotJuggler"), std::string::npos) << e.message();
  }
}

}  // namespace
}  // namespace camimu
