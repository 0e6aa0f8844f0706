// calibration.yaml / camchain-imucam.yaml round trip through write_results and yaml-cpp, and the
// atomic output directory's behaviour around an existing directory.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <sstream>
#include <string>

#include "camimu/lie/so3.hpp"
#include "camimu/report/calibration_yaml.hpp"
#include "camimu/report/write_results.hpp"
#include "support/paths.hpp"
#include "support/sim_helpers.hpp"

namespace camimu {
namespace {

namespace fs = std::filesystem;

CalibrationResult sample_result() {
  CalibrationResult r;
  r.status = Status::ok;
  r.estimate = Estimate::full;
  r.q_imu_cam = lie::exp_q(Eigen::Vector3d(0.3, -1.2, 2.0));
  r.p_imu_cam_m = Eigen::Vector3d(-0.0216, -0.0647, 0.0098);
  r.time_offset_s = -0.00123456789;
  r.clock_offset_s = 1000.0;
  r.gyro_bias_radps = Eigen::Vector3d(0.0012, -0.0021, 0.0008);
  r.accel_bias_mps2 = Eigen::Vector3d(0.02, -0.015, 0.03);
  r.gravity_world_mps2 = Eigen::Vector3d(0.1, -0.2, -9.807);
  r.scale = 1.0123;
  r.sigma.rotation_deg = Eigen::Vector3d(0.001, 0.002, 0.003);
  r.sigma.translation_m = Eigen::Vector3d(0.0004, 0.0005, 0.0006);
  r.sigma.time_offset_s = 2.5e-5;
  r.sigma.gyro_bias_radps = Eigen::Vector3d(1e-5, 2e-5, 3e-5);
  r.sigma.accel_bias_mps2 = Eigen::Vector3d(1e-3, 2e-3, 3e-3);
  r.sigma.scale = 1e-4;
  r.rotation_residuals.unit = "deg";
  r.rotation_residuals.before = {500, 1.5, 1.2, 1.1, 3.0, 4.5};
  r.rotation_residuals.after = {498, 0.05, 0.04, 0.035, 0.09, 0.2};
  r.observability.analysed = true;
  r.observability.parameters.push_back({"rotation", Verdict::observable, 1.0, ""});
  r.observability.parameters.push_back({"time_offset_s", Verdict::weak, 0.005, "little rotation"});
  r.solver.iterations = 17;
  r.solver.converged = true;
  r.solver.termination = "CONVERGENCE";
  r.solver.time_s = 1.25;
  r.imu = {"/data/imu0.csv", "euroc", 10000, 200.0, 50.0, 1, 2, std::string(64, 'a'), {}, "", "", "", {}};
  r.trajectory = {"/data/traj.tum",
                  "tum",
                  982,
                  20.0,
                  49.0,
                  3,
                  4,
                  std::string(64, 'b'),
                  {},
                  "R_world_cam",
                  "p_world_cam (camera centre)",
                  "camera",
                  {}};
  return r;
}

Eigen::Matrix4d mat4(const YAML::Node& n) {
  Eigen::Matrix4d T;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) T(i, j) = n[i][j].as<double>();
  return T;
}

// The file writes 12 significant digits: values in [1e-6, 1e4] come back to ~1e-11 relative.
constexpr double kRel = 1e-10;
void expect_vec(const YAML::Node& n, const Eigen::Vector3d& v, const char* what) {
  ASSERT_TRUE(n.IsSequence()) << what;
  ASSERT_EQ(n.size(), 3u) << what;
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(n[k].as<double>(), v[k], kRel * std::max(1.0, std::abs(v[k]))) << what;
}
void expect_stats(const YAML::Node& n, const ResidualStats& s) {
  ASSERT_TRUE(n.IsMap());
  EXPECT_EQ(n["count"].as<size_t>(), s.count);
  EXPECT_DOUBLE_EQ(n["rms"].as<double>(), s.rms);
  EXPECT_DOUBLE_EQ(n["mean"].as<double>(), s.mean);
  EXPECT_DOUBLE_EQ(n["median"].as<double>(), s.median);
  EXPECT_DOUBLE_EQ(n["p95"].as<double>(), s.p95);
  EXPECT_DOUBLE_EQ(n["max"].as<double>(), s.max);
}

TEST(Writers, CalibrationYamlRoundTrip) {
  const CalibrationResult r = sample_result();
  const std::string dir = test::make_temp_dir("writers") + "/out";
  OutputRequest req;
  req.output_dir = dir;
  req.report = false;
  const std::vector<std::string> files = write_results(r, req);
  ASSERT_TRUE(fs::exists(dir + "/calibration.yaml"));
  const YAML::Node y = YAML::LoadFile(dir + "/calibration.yaml");

  EXPECT_EQ(y["status"].as<std::string>(), "ok");
  const Eigen::Matrix4d T = mat4(y["T_imu_cam"]);
  const Eigen::Matrix4d Tci = mat4(y["T_cam_imu"]);
  const Eigen::Matrix3d R_written = T.topLeftCorner<3, 3>();
  const Eigen::Vector3d p_written = T.topRightCorner<3, 1>();
  EXPECT_LT((R_written - r.q_imu_cam.toRotationMatrix()).cwiseAbs().maxCoeff(), 1e-11);
  EXPECT_LT((p_written - *r.p_imu_cam_m).cwiseAbs().maxCoeff(), 1e-11);
  EXPECT_TRUE((T.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).isZero(0.0));
  // T_cam_imu is the inverse of T_imu_cam (to 1e-12 on the product's entries; the 12 digits
  // written make each entry exact to ~1e-12 of unit-sized rotation entries).
  EXPECT_LT((T * Tci - Eigen::Matrix4d::Identity()).cwiseAbs().maxCoeff(), 1e-11);
  EXPECT_LT((Tci - T_imu_cam_matrix(r).inverse()).cwiseAbs().maxCoeff(), 1e-12);
  const YAML::Node q = y["q_imu_cam_xyzw"];
  ASSERT_EQ(q.size(), 4u);
  const Eigen::Quaterniond qr(q[3].as<double>(), q[0].as<double>(), q[1].as<double>(), q[2].as<double>());
  EXPECT_LT(qr.angularDistance(r.q_imu_cam), 1e-10);
  EXPECT_NEAR(q[3].as<double>(), r.q_imu_cam.w(), 1e-11);  // xyzw order, not wxyz
  expect_vec(y["p_imu_cam_m"], *r.p_imu_cam_m, "p_imu_cam_m");
  EXPECT_NEAR(y["time_offset_s"].as<double>(), r.time_offset_s, 1e-15);
  EXPECT_DOUBLE_EQ(y["clock_offset_s"].as<double>(), r.clock_offset_s);
  expect_vec(y["gyro_bias_radps"], r.gyro_bias_radps, "gyro_bias_radps");
  expect_vec(y["accel_bias_mps2"], *r.accel_bias_mps2, "accel_bias_mps2");
  expect_vec(y["gravity_world_mps2"], *r.gravity_world_mps2, "gravity_world_mps2");
  EXPECT_DOUBLE_EQ(y["scale"].as<double>(), r.scale);

  const YAML::Node s = y["sigma"];
  ASSERT_TRUE(s.IsMap());
  expect_vec(s["rotation_deg"], *r.sigma.rotation_deg, "sigma.rotation_deg");
  expect_vec(s["translation_m"], *r.sigma.translation_m, "sigma.translation_m");
  EXPECT_DOUBLE_EQ(s["time_offset_s"].as<double>(), *r.sigma.time_offset_s);
  expect_vec(s["gyro_bias_radps"], *r.sigma.gyro_bias_radps, "sigma.gyro_bias_radps");
  expect_vec(s["accel_bias_mps2"], *r.sigma.accel_bias_mps2, "sigma.accel_bias_mps2");
  EXPECT_DOUBLE_EQ(s["scale"].as<double>(), *r.sigma.scale);

  const YAML::Node rot = y["residuals"]["rotation_deg"];
  ASSERT_TRUE(rot.IsMap());
  expect_stats(rot["before"], r.rotation_residuals.before);
  expect_stats(rot["after"], r.rotation_residuals.after);

  const YAML::Node obs = y["observability"];
  ASSERT_TRUE(obs.IsMap());
  const std::string obs_text = YAML::Dump(obs);
  EXPECT_NE(obs_text.find("time_offset_s"), std::string::npos) << obs_text;
  EXPECT_NE(obs_text.find("weak"), std::string::npos) << obs_text;

  EXPECT_EQ(y["solver"]["iterations"].as<int>(), 17);
  EXPECT_EQ(y["solver"]["termination"].as<std::string>(), "CONVERGENCE");
  EXPECT_DOUBLE_EQ(y["solver"]["time_s"].as<double>(), 1.25);

  const YAML::Node in = y["inputs"];
  EXPECT_EQ(in["imu"]["path"].as<std::string>(), r.imu.path);
  EXPECT_EQ(in["imu"]["samples"].as<size_t>(), r.imu.count);
  EXPECT_DOUBLE_EQ(in["imu"]["rate_hz"].as<double>(), r.imu.rate_hz);
  EXPECT_EQ(in["imu"]["sha256"].as<std::string>(), r.imu.sha256);
  EXPECT_EQ(in["trajectory"]["path"].as<std::string>(), r.trajectory.path);
  EXPECT_EQ(in["trajectory"]["poses"].as<size_t>(), r.trajectory.count);
  EXPECT_DOUBLE_EQ(in["trajectory"]["rate_hz"].as<double>(), r.trajectory.rate_hz);
  EXPECT_EQ(in["trajectory"]["sha256"].as<std::string>(), r.trajectory.sha256);
}

TEST(Writers, CalibrationYamlStartsWithConventionComments) {
  const std::string text = calibration_yaml(sample_result());
  ASSERT_FALSE(text.empty());
  EXPECT_EQ(text[0], '#');
  // The leading block of comment lines, before the first key.
  std::istringstream in(text);
  std::string line, header;
  while (std::getline(in, line) && !line.empty() && line[0] == '#') header += line + "\n";
  EXPECT_NE(header.find("t_imu = t_cam +"), std::string::npos) << header;
  EXPECT_NE(header.find("time_offset_s"), std::string::npos) << header;
  EXPECT_NE(header.find("p_a = T_a_b * p_b"), std::string::npos) << header;
  EXPECT_NE(header.find("T_imu_cam"), std::string::npos) << header;
  // The exact forms of docs/design.md §3 appear as comments at their keys.
  EXPECT_NE(text.find("# t_imu = t_cam + time_offset_s"), std::string::npos);
  EXPECT_NE(text.find("# p_imu = T_imu_cam * p_cam"), std::string::npos);
}

TEST(Writers, RotationOnlyWritesNulls) {
  CalibrationResult r = sample_result();
  r.estimate = Estimate::rotation_only;
  r.p_imu_cam_m.reset();
  r.accel_bias_mps2.reset();
  r.gravity_world_mps2.reset();
  r.sigma.translation_m.reset();
  const YAML::Node y = YAML::Load(calibration_yaml(r));
  EXPECT_TRUE(!y["p_imu_cam_m"] || y["p_imu_cam_m"].IsNull());
  EXPECT_TRUE(y["accel_bias_mps2"].IsNull());
  EXPECT_TRUE(y["gravity_world_mps2"].IsNull());
  EXPECT_TRUE(y["sigma"]["translation_m"].IsNull());
  // Translation written as zero in T_imu_cam.
  const Eigen::Matrix4d T = mat4(y["T_imu_cam"]);
  const Eigen::Vector3d p_written = T.topRightCorner<3, 1>();
  EXPECT_TRUE(p_written.isZero(0.0)) << p_written.transpose();
}

TEST(Writers, CamchainIsKalibrLayout) {
  const CalibrationResult r = sample_result();
  const std::string dir = test::make_temp_dir("camchain") + "/out";
  OutputRequest req;
  req.output_dir = dir;
  req.report = false;
  write_results(r, req);
  const YAML::Node y = YAML::LoadFile(dir + "/camchain-imucam.yaml");
  const Eigen::Matrix4d Tci = mat4(y["cam0"]["T_cam_imu"]);
  EXPECT_LT((Tci - T_imu_cam_matrix(r).inverse()).cwiseAbs().maxCoeff(), 1e-12);
  // timeshift_cam_imu: t_imu = t_cam + timeshift, i.e. clock base + fine offset.
  EXPECT_NEAR(y["cam0"]["timeshift_cam_imu"].as<double>(), r.clock_offset_s + r.time_offset_s, 1e-9);
}

TEST(Writers, ExistingDirectoryKeepsUserFilesAndLeavesNoStaging) {
  const std::string parent = test::make_temp_dir("existing");
  const std::string dir = parent + "/out";
  fs::create_directories(dir);
  test::write_text(dir + "/notes.txt", "my notes\n");
  test::write_text(dir + "/calibration.yaml", "status: stale\n");

  OutputRequest req;
  req.output_dir = dir;
  req.report = false;
  const CalibrationResult r = sample_result();
  write_results(r, req);
  EXPECT_EQ(test::read_text(dir + "/notes.txt"), "my notes\n");
  const YAML::Node y = YAML::LoadFile(dir + "/calibration.yaml");
  EXPECT_EQ(y["status"].as<std::string>(), "ok");
  EXPECT_TRUE(fs::exists(dir + "/camchain-imucam.yaml"));

  // A second run over it, too.
  write_results(r, req);
  EXPECT_EQ(test::read_text(dir + "/notes.txt"), "my notes\n");

  // Nothing but the output directory beside it: no staging (".out.camimu-tmp-*") or old copy.
  std::vector<std::string> entries;
  for (const auto& e : fs::directory_iterator(parent)) entries.push_back(e.path().filename().string());
  ASSERT_EQ(entries.size(), 1u) << entries.size() << " entries, first: " << entries.front();
  EXPECT_EQ(entries[0], "out");
}

TEST(Writers, UnknownExportFormatThrowsBeforeWriting) {
  const std::string dir = test::make_temp_dir("badexport") + "/out";
  OutputRequest req;
  req.output_dir = dir;
  req.exports = {"no-such-format"};
  EXPECT_ANY_THROW(write_results(sample_result(), req));
  EXPECT_FALSE(fs::exists(dir));
}

}  // namespace
}  // namespace camimu
