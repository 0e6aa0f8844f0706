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

// A header that names its columns gives the column map, in any order (issue 29: the guess took
// t, gyro, accel whatever the header said): accelerometer first with gyro after it, pandas' unnamed
// index as the time, EuRoC's own names (the default order, so no map); names missing or repeated
// leave the default order.
TEST(Sniff, HeaderNamesGiveTheImuColumns) {
  const std::string data = "1000000,0.1,0.2,9.8,0.01,0.02,0.03\n6000000,0.1,0.2,9.8,0.01,0.02,0.03\n";
  for (const char* header : {"timestamp,ax,ay,az,gx,gy,gz", ",ax,ay,az,gx,gy,gz",
                             "# time [ns], acc_x [m/s^2], acc_y, acc_z, gyro_x [rad/s], gyro_y, gyro_z"}) {
    SCOPED_TRACE(header);
    const SniffedImu s = sniff_imu(write("reordered.csv", std::string(header) + "\n" + data));
    EXPECT_EQ(s.format.col_t, 0);
    EXPECT_EQ(s.format.col_gyro[0], 4);
    EXPECT_EQ(s.format.col_gyro[2], 6);
    EXPECT_EQ(s.format.col_accel[0], 1);
    EXPECT_EQ(s.format.col_accel[2], 3);
    EXPECT_EQ(s.format.time_unit, TimeUnit::ns);  // 5 ms steps
    EXPECT_NE(s.description.find("columns from the header"), std::string::npos) << s.description;
  }
  const SniffedImu time_last = sniff_imu(write("time_last.csv",
                                               "gz,gy,gx,az,ay,ax,t\n0.03,0.02,0.01,9.8,0.2,0.1,1000000\n"
                                               "0.03,0.02,0.01,9.8,0.2,0.1,6000000\n"));
  EXPECT_EQ(time_last.format.col_t, 6);
  EXPECT_EQ(time_last.format.col_gyro[0], 2);
  EXPECT_EQ(time_last.format.col_accel[2], 3);
  EXPECT_EQ(time_last.format.time_unit, TimeUnit::ns);  // from column 6's steps
  for (const char* header :
       {"#timestamp [ns],w_RS_S_x [rad s^-1],w_RS_S_y,w_RS_S_z,a_RS_S_x [m s^-2],a_RS_S_y,a_RS_S_z",
        "t,ax,ay,az,ax,ay,az", "t,a,b,c,d,e,f"}) {
    SCOPED_TRACE(header);
    const SniffedImu s = sniff_imu(write("plain.csv", std::string(header) + "\n" + data));
    EXPECT_EQ(s.format.col_gyro[0], 1);
    EXPECT_EQ(s.format.col_accel[0], 4);
    EXPECT_EQ(s.description.find("columns from the header"), std::string::npos) << s.description;
  }
}

TEST(Sniff, HeaderNamesGiveThePoseColumns) {
  const SniffedTrajectory s = sniff_trajectory(write("poses.csv",
                                                     "qw,qx,qy,qz,x,y,z,time\n"
                                                     "1,0,0,0,0.5,0.6,0.7,1.00\n"
                                                     "1,0,0,0,0.5,0.6,0.7,1.05\n"));
  EXPECT_EQ(s.format.col_t, 7);
  EXPECT_EQ(s.format.col_p[0], 4);
  EXPECT_EQ(s.format.col_p[2], 6);
  EXPECT_EQ(s.format.col_q[0], 1);  // x
  EXPECT_EQ(s.format.col_q[3], 0);  // w
  EXPECT_EQ(s.format.time_unit, TimeUnit::s);
  EXPECT_NE(s.description.find("columns from the header"), std::string::npos) << s.description;
}

}  // namespace
}  // namespace camimu
