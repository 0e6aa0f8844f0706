// write_dataset output parses back (tiny local parsers; the real readers live in io/).
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "camimu/sim/simulate.hpp"
#include "camimu/sim/write_dataset.hpp"
#include "sim_test_util.hpp"
#include "support/paths.hpp"

namespace camimu::sim {
namespace {

std::vector<std::string> lines_of(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> out;
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

std::vector<std::string> split(const std::string& s, char delim) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  for (std::string f; std::getline(ss, f, delim);) out.push_back(f);
  return out;
}

// Parses "sec.nnnnnnnnn" exactly into int64 ns.
int64_t parse_seconds_ns(const std::string& s) {
  const auto dot = s.find('.');
  EXPECT_NE(dot, std::string::npos);
  EXPECT_EQ(s.size() - dot - 1, 9u) << s;
  const bool neg = s[0] == '-';
  const int64_t sec = std::stoll(s.substr(neg ? 1 : 0, dot - (neg ? 1 : 0)));
  const int64_t ns = std::stoll(s.substr(dot + 1));
  return (neg ? -1 : 1) * (sec * 1'000'000'000 + ns);
}

Eigen::Vector3d vec3(const YAML::Node& n) {
  return Eigen::Vector3d(n[0].as<double>(), n[1].as<double>(), n[2].as<double>());
}

TEST(SimWrite, FilesParseBack) {
  SimConfig c = preset("full");
  c.duration_s = 6.0;
  c.camera.time_offset_s = 0.013;
  c.camera.clock_offset_s = 1.4e9;
  c.trajectory_world.scale = 0.5;
  c.trajectory_world.rotation_rad = Eigen::Vector3d(0.1, 0.2, 0.3);
  const SimDataset d = simulate(c);
  const std::string dir = camimu::test::make_temp_dir("sim_write");
  write_dataset(d, c, dir);

  // imu.csv: EuRoC header, integer ns, 6 values that round-trip exactly.
  const auto imu = lines_of(dir + "/imu.csv");
  ASSERT_EQ(imu.size(), d.imu.samples.size() + 1);
  EXPECT_EQ(imu[0],
            "#timestamp [ns],w_RS_S_x [rad s^-1],w_RS_S_y [rad s^-1],w_RS_S_z [rad s^-1],"
            "a_RS_S_x [m s^-2],a_RS_S_y [m s^-2],a_RS_S_z [m s^-2]");
  for (size_t i = 0; i < d.imu.samples.size(); ++i) {
    const auto f = split(imu[i + 1], ',');
    ASSERT_EQ(f.size(), 7u);
    EXPECT_EQ(std::stoll(f[0]), d.imu.samples[i].t_ns);
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(std::strtod(f[1 + k].c_str(), nullptr), d.imu.samples[i].gyro_radps[k]);
      EXPECT_EQ(std::strtod(f[4 + k].c_str(), nullptr), d.imu.samples[i].accel_mps2[k]);
    }
  }

  // trajectory.tum: '#' header naming T_world_cam, then exact stamps and poses.
  const auto traj = lines_of(dir + "/trajectory.tum");
  ASSERT_GT(traj.size(), 2u);
  EXPECT_NE(traj[0].find("T_world_cam"), std::string::npos);
  size_t k = 0;
  for (const auto& l : traj) {
    if (l.empty() || l[0] == '#') continue;
    std::istringstream in(l);
    std::string t;
    double v[7];
    in >> t >> v[0] >> v[1] >> v[2] >> v[3] >> v[4] >> v[5] >> v[6];
    ASSERT_TRUE(in) << l;
    ASSERT_LT(k, d.trajectory.poses.size());
    const auto& p = d.trajectory.poses[k++];
    EXPECT_EQ(parse_seconds_ns(t), p.t_ns);
    EXPECT_EQ(Eigen::Vector3d(v[0], v[1], v[2]), p.p_world_cam);
    EXPECT_EQ(Eigen::Vector4d(v[3], v[4], v[5], v[6]), p.q_world_cam.coeffs());
  }
  EXPECT_EQ(k, d.trajectory.poses.size());

  // truth.yaml: calibration.yaml's keys.
  const YAML::Node truth = YAML::LoadFile(dir + "/truth.yaml");
  EXPECT_EQ(truth["status"].as<std::string>(), "ok");
  Eigen::Matrix4d T_imu_cam, T_cam_imu;
  for (int r = 0; r < 4; ++r)
    for (int col = 0; col < 4; ++col) {
      T_imu_cam(r, col) = truth["T_imu_cam"][r][col].as<double>();
      T_cam_imu(r, col) = truth["T_cam_imu"][r][col].as<double>();
    }
  EXPECT_LT((T_imu_cam * T_cam_imu - Eigen::Matrix4d::Identity()).norm(), 1e-12);
  EXPECT_LT((T_imu_cam.topRightCorner<3, 1>() - c.camera.p_imu_cam_m).norm(), 1e-15);
  const YAML::Node q = truth["q_imu_cam_xyzw"];
  EXPECT_LT(Eigen::Quaterniond(q[3].as<double>(), q[0].as<double>(), q[1].as<double>(), q[2].as<double>())
                .angularDistance(d.truth.q_imu_cam),
            1e-12);
  EXPECT_EQ(vec3(truth["p_imu_cam_m"]), d.truth.p_imu_cam_m);
  EXPECT_EQ(truth["time_offset_s"].as<double>(), 0.013);
  EXPECT_EQ(truth["clock_offset_s"].as<double>(), 1.4e9);
  EXPECT_EQ(vec3(truth["gyro_bias_radps"]), d.truth.gyro_bias_radps);
  EXPECT_EQ(vec3(truth["accel_bias_mps2"]), d.truth.accel_bias_mps2);
  EXPECT_EQ(vec3(truth["gravity_world_mps2"]), d.truth.gravity_world_mps2);
  EXPECT_EQ(truth["scale"].as<double>(), 0.5);

  // Exponent floats always carry a '.', so YAML 1.1 readers (PyYAML) see floats, not strings.
  const std::regex bare_exponent(R"((^|[\s\[,])-?[0-9]+[eE])");
  for (const auto& l : lines_of(dir + "/truth.yaml")) {
    if (l.empty() || l[0] != '#') {
      EXPECT_FALSE(std::regex_search(l, bare_exponent)) << l;
    }
  }

  // calibrate.yaml: exactly the agreed schema.
  const YAML::Node cal = YAML::LoadFile(dir + "/calibrate.yaml");
  ASSERT_EQ(cal.size(), 3u);
  EXPECT_EQ(cal["imu"]["path"].as<std::string>(), "imu.csv");
  EXPECT_EQ(cal["imu"]["format"].as<std::string>(), "euroc");
  EXPECT_EQ(cal["imu"]["gyro_noise_density_radps_sqrthz"].as<double>(), c.imu.gyro_noise_density_radps_sqrthz);
  EXPECT_EQ(cal["imu"]["accel_noise_density_mps2_sqrthz"].as<double>(), c.imu.accel_noise_density_mps2_sqrthz);
  EXPECT_EQ(cal["imu"].size(), 4u);
  EXPECT_EQ(cal["trajectory"]["path"].as<std::string>(), "trajectory.tum");
  EXPECT_EQ(cal["trajectory"]["format"].as<std::string>(), "tum");
  EXPECT_EQ(cal["trajectory"]["rotation_noise_deg"].as<double>(), 0.02);
  EXPECT_EQ(cal["trajectory"]["position_noise_m"].as<double>(), 0.001);
  EXPECT_EQ(cal["trajectory"].size(), 4u);
  EXPECT_EQ(cal["scale"].as<std::string>(), "free");

  // No temp files left behind.
  for (const auto& e : std::filesystem::directory_iterator(dir)) EXPECT_NE(e.path().extension(), ".tmp") << e.path();
  std::filesystem::remove_all(dir);
}

TEST(SimWrite, NoiseFreeCalibrateConfigUsesFloors) {
  const SimConfig c = test::noise_free("still", 3.0);
  const std::string dir = camimu::test::make_temp_dir("sim_floor");
  write_dataset(simulate(c), c, dir);
  const YAML::Node cal = YAML::LoadFile(dir + "/calibrate.yaml");
  EXPECT_EQ(cal["trajectory"]["rotation_noise_deg"].as<double>(), 0.01);
  EXPECT_EQ(cal["trajectory"]["position_noise_m"].as<double>(), 0.001);
  EXPECT_GT(cal["imu"]["gyro_noise_density_radps_sqrthz"].as<double>(), 0.0);
  EXPECT_EQ(cal["scale"].as<std::string>(), "fixed");
  std::filesystem::remove_all(dir);
}

TEST(SimWrite, NegativeCameraStampsAreWrittenExactly) {
  SimConfig c = test::noise_free("still", 3.0);
  c.imu.start_ns = 0;
  c.camera.clock_offset_s = 100.0;  // camera clock 100 s behind: stamps are negative
  const SimDataset d = simulate(c);
  ASSERT_LT(d.trajectory.poses.front().t_ns, 0);
  const std::string dir = camimu::test::make_temp_dir("sim_neg");
  write_dataset(d, c, dir);
  const auto traj = lines_of(dir + "/trajectory.tum");
  size_t k = 0;
  for (const auto& l : traj) {
    if (l.empty() || l[0] == '#') continue;
    EXPECT_EQ(parse_seconds_ns(l.substr(0, l.find(' '))), d.trajectory.poses[k++].t_ns) << l;
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace camimu::sim
