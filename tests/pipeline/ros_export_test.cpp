// The bundled sample written as `rostopic echo -p` exports (sensor_msgs/Imu and
// geometry_msgs/PoseStamped, the header lines of tests/data/ros/) and as `ros2 topic echo --csv`
// lines calibrates to exactly the numbers of the CSV/TUM files: the same values reach the solver.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "camimu/core/log.hpp"
#include "camimu/pipeline/calibrate.hpp"
#include "support/paths.hpp"

namespace camimu {
namespace {

std::vector<std::vector<std::string>> rows(const std::string& path, char delimiter) {
  std::vector<std::vector<std::string>> out;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> f;
    std::string field;
    std::istringstream s(line);
    if (delimiter == ' ') {
      while (s >> field) f.push_back(field);
    } else {
      while (std::getline(s, field, delimiter)) f.push_back(field);
    }
    out.push_back(f);
  }
  return out;
}

std::string first_line(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  return line;
}

// "1403715289.112139940" (s, 9 decimals) -> "1403715289112139940" (ns).
std::string ns_of(const std::string& seconds) {
  std::string s = seconds;
  s.erase(s.find('.'), 1);
  return s;
}

std::string zeros(int n) {
  std::string s;
  for (int k = 0; k < n; ++k) s += ",0.0";
  return s;
}

TEST(RosExport, BundledSampleAsRostopicAndRos2ExportsGivesTheSameCalibration) {
  log::set_level(log::Level::error);
  const std::string root = test::source_dir();
  const auto imu = rows(root + "/data/imu0.csv", ',');
  const auto poses = rows(root + "/data/cam0_vio_openvins.tum", ' ');
  const std::string dir = test::make_temp_dir("ros_export");
  {
    std::ofstream o(dir + "/imu_rostopic.csv");
    o << first_line(root + "/tests/data/ros/rostopic_imu.csv") << "\n";
    std::ofstream o2(dir + "/imu_ros2.csv");
    for (size_t i = 0; i < imu.size(); ++i) {
      const auto& r = imu[i];  // t, w xyz, a xyz
      // %time, seq, stamp, frame_id, orientation(4), cov(9), angular_velocity(3), cov(9), linear_acceleration(3), cov(9)
      o << r[0] << "," << i << "," << r[0] << ",imu0" << zeros(13) << "," << r[1] << "," << r[2] << "," << r[3]
        << zeros(9) << "," << r[4] << "," << r[5] << "," << r[6] << zeros(9) << "\n";
      const std::string sec = r[0].substr(0, r[0].size() - 9), nsec = r[0].substr(r[0].size() - 9);
      o2 << sec << "," << std::stoll(nsec) << ",imu0" << zeros(13) << "," << r[1] << "," << r[2] << "," << r[3]
         << zeros(9) << "," << r[4] << "," << r[5] << "," << r[6] << zeros(9) << "\n";
    }
  }
  {
    std::ofstream o(dir + "/pose_rostopic.csv");
    o << first_line(root + "/tests/data/ros/rostopic_pose.csv") << "\n";
    std::ofstream o2(dir + "/pose_ros2.csv");
    for (size_t i = 0; i < poses.size(); ++i) {
      const auto& r = poses[i];  // t[s] x y z qx qy qz qw
      const std::string t = ns_of(r[0]);
      std::string rest;
      for (int k = 1; k < 8; ++k) rest += "," + r[k];
      o << t << "," << i << "," << t << ",world" << rest << "\n";
      o2 << t.substr(0, t.size() - 9) << "," << std::stoll(t.substr(t.size() - 9)) << ",world" << rest << "\n";
    }
  }
  CalibrateConfig csv = load_calibrate_config(root + "/data/calibrate.yaml");
  const CalibrationResult a = calibrate(csv);
  for (const char* kind : {"rostopic", "ros2"}) {
    SCOPED_TRACE(kind);
    CalibrateConfig c = csv;
    c.imu_path = dir + "/imu_" + kind + ".csv";
    c.trajectory_path = dir + "/pose_" + kind + ".csv";
    set_imu_format(std::string(kind) + "-csv", c);
    set_trajectory_format(std::string(kind) + "-csv", c);
    const CalibrationResult b = calibrate(c);
    EXPECT_EQ(b.status, a.status);
    EXPECT_EQ(b.q_imu_cam.coeffs(), a.q_imu_cam.coeffs());
    ASSERT_TRUE(a.p_imu_cam_m && b.p_imu_cam_m);
    EXPECT_EQ(*b.p_imu_cam_m, *a.p_imu_cam_m);
    EXPECT_EQ(b.time_offset_s, a.time_offset_s);
    EXPECT_EQ(b.gyro_bias_radps, a.gyro_bias_radps);
    EXPECT_EQ(b.imu.count, a.imu.count);
    EXPECT_EQ(b.trajectory.count, a.trajectory.count);
  }
  log::set_level(log::Level::warn);
}

}  // namespace
}  // namespace camimu
