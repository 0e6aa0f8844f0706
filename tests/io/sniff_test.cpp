// Tests of the layout guesses `camimu inspect` makes without a format (io/sniff.hpp): on the
// shapes of real files (the phone's SfM poses, EuRoC's ground-truth CSV with its w-first header,
// TUM, the ROS export fixtures) and the message for one sensor of a split IMU.
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "camimu/core/errors.hpp"
#include "camimu/io/sniff.hpp"
#include "support/paths.hpp"

namespace camimu {
namespace {

std::string write(const std::string& name, const std::string& text) {
  static const std::string dir = test::make_temp_dir("io_sniff");
  const std::string path = dir + "/" + name;
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

TEST(Sniff, PhonePosesAreNsSpaceSeparatedXFirst) {
  const SniffedTrajectory s =
      sniff_trajectory(write("phone.txt",
                             "1218946934000 -4.44 -1.60 -11.47 0.9405 0.3314 -0.0126 -0.0724\n"
                             "1218980265000 -4.41 -1.61 -11.46 0.9403 0.3321 -0.0125 -0.0722\n"
                             "1219013596000 -4.31 -1.54 -11.53 0.9388 0.3363 -0.0181 -0.0710\n"));
  EXPECT_EQ(s.name, "generic");
  EXPECT_EQ(s.format.delimiter, ' ');
  EXPECT_EQ(s.format.time_unit, TimeUnit::ns);  // 33 ms steps
  EXPECT_EQ(s.format.col_q[3], 7);              // no header: x first, as TUM (the readings test decides)
}

TEST(Sniff, EurocHeaderPutsWFirst) {
  const SniffedTrajectory s = sniff_trajectory(
      write("gt.csv",
            "#timestamp, p_RS_R_x [m], p_RS_R_y [m], p_RS_R_z [m], q_RS_w [], q_RS_x [], q_RS_y [], q_RS_z []\n"
            "1403636580838555648,4.688,-1.786,0.783,0.534,-0.153,-0.827,-0.082\n"
            "1403636580843555328,4.688,-1.786,0.787,0.534,-0.152,-0.827,-0.082\n"));
  EXPECT_EQ(s.format.delimiter, ',');
  EXPECT_EQ(s.format.time_unit, TimeUnit::ns);  // 5 ms steps
  EXPECT_EQ(s.format.col_q[0], 5);
  EXPECT_EQ(s.format.col_q[3], 4);  // w in column 4
  EXPECT_NE(s.description.find("w first"), std::string::npos);
}

TEST(Sniff, TumSecondsAndImuLayouts) {
  const SniffedTrajectory t =
      sniff_trajectory(write("t.tum", "# t tx ty tz qx qy qz qw\n1.00 0 0 0 0 0 0 1\n1.05 0 0 0 0 0 0 1\n"));
  EXPECT_EQ(t.format.time_unit, TimeUnit::s);
  EXPECT_EQ(t.format.col_q[3], 7);
  const SniffedImu i = sniff_imu(write("i.csv", "1000,0,0,0,0,0,9.8\n6000,0,0,0,0,0,9.8\n11000,0,0,0,0,0,9.8\n"));
  EXPECT_EQ(i.name, "generic");
  EXPECT_EQ(i.format.time_unit, TimeUnit::us);  // 5000-unit steps: 200 Hz in us
  EXPECT_EQ(sniff_imu(test::source_dir() + "/tests/data/ros/rostopic_imu.csv").name, "rostopic-csv");
  EXPECT_EQ(sniff_imu(test::source_dir() + "/tests/data/ros/ros2_imu.csv").name, "ros2-csv");
  EXPECT_EQ(sniff_trajectory(test::source_dir() + "/tests/data/ros/rostopic_odometry.csv").name, "rostopic-csv");
  EXPECT_EQ(sniff_trajectory(test::source_dir() + "/tests/data/ros/ros2_pose.csv").name, "ros2-csv");
}

TEST(Sniff, OneStreamOfASplitImuSaysSo) {
  try {
    sniff_imu(
        write("gyroscope.txt", "1218994713625 -0.00117 0.05666 -0.00286\n1219004711208 -0.00649 0.04601 0.00033\n"));
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 1u);
    EXPECT_NE(e.message().find("pass --gyro FILE --accel FILE"), std::string::npos) << e.message();
  }
}

}  // namespace
}  // namespace camimu
