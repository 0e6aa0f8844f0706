// Exports (`calibrate --export FORMAT`): each file is parsed back and turned into T_imu_cam and
// t_imu = t_cam + offset using THAT tool's documented convention. The same convention readers are
// first checked on a fixture in the tool's own layout (tests/interop/fixtures/, EuRoC cam0 values:
// T_imu_cam = cam0 sensor.yaml T_BS, offset 0), so a reader that flipped a frame or a sign would
// fail on the fixture before it could bless a wrong export. The export must also use the fixture's
// keys with the same node shapes (its layout).
// basalt_euroc_calib.json: written for camimu in the layout of Basalt's data/euroc_ds_calib.json,
// with a pinhole camera and EuRoC cam0 values.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <functional>
#include <fstream>
#include <map>
#include <memory>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "camimu/core/errors.hpp"
#include "camimu/pipeline/aligned_outputs.hpp"
#include "camimu/report/calibration_yaml.hpp"
#include "camimu/report/document.hpp"
#include "camimu/report/exports.hpp"
#include "camimu/report/write_results.hpp"
#include "support/paths.hpp"

namespace camimu {
namespace {

// ---------------------------------------------------------------- JSON, read by nlohmann-json

// A parsed JSON value in the terms the checks use: one number type, objects in file order.
struct Json {
  enum class Type { null, boolean, number, string, array, object } type = Type::null;
  bool b = false;
  double num = 0;
  std::string str;
  std::vector<Json> arr;
  std::vector<std::pair<std::string, Json>> obj;
  const Json& operator[](const std::string& key) const {
    for (const auto& kv : obj)
      if (kv.first == key) return kv.second;
    throw std::runtime_error("json: no key " + key);
  }
  bool has(const std::string& key) const {
    for (const auto& kv : obj)
      if (kv.first == key) return true;
    return false;
  }
};

Json from_nlohmann(const nlohmann::ordered_json& n) {
  Json v;
  if (n.is_boolean()) v.type = Json::Type::boolean, v.b = n.get<bool>();
  else if (n.is_number()) v.type = Json::Type::number, v.num = n.get<double>();
  else if (n.is_string()) v.type = Json::Type::string, v.str = n.get<std::string>();
  else if (n.is_array()) {
    v.type = Json::Type::array;
    for (const auto& item : n) v.arr.push_back(from_nlohmann(item));
  } else if (n.is_object()) {
    v.type = Json::Type::object;
    for (const auto& [key, item] : n.items()) v.obj.emplace_back(key, from_nlohmann(item));
  }
  return v;
}

// Throws nlohmann::json::parse_error on text that is not JSON.
Json parse_json(const std::string& s) { return from_nlohmann(nlohmann::ordered_json::parse(s)); }

// ---------------------------------------------------------------- helpers

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  EXPECT_TRUE(in.good()) << path;
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
std::string fixture(const std::string& name) {
  return read_text(test::source_dir() + "/tests/interop/fixtures/" + name);
}

// OpenCV FileStorage YAML -> YAML yaml-cpp reads: drop the "%YAML:1.0" line and the !!opencv-matrix tag.
YAML::Node load_opencv_yaml(std::string text) {
  EXPECT_EQ(text.rfind("%YAML:1.0\n", 0), 0u) << "OpenCV YAML must start with %YAML:1.0";
  if (text.rfind("%YAML:1.0", 0) == 0) text = text.substr(text.find('\n') + 1);
  for (size_t p; (p = text.find("!!opencv-matrix")) != std::string::npos;) text.erase(p, 15);
  return YAML::Load(text);
}
Eigen::Matrix4d opencv_matrix(const YAML::Node& n) {
  EXPECT_EQ(n["rows"].as<int>(), 4);
  EXPECT_EQ(n["cols"].as<int>(), 4);
  EXPECT_TRUE(n["dt"].as<std::string>() == "d" || n["dt"].as<std::string>() == "f");
  const YAML::Node& d = n["data"];
  EXPECT_EQ(d.size(), 16u);
  Eigen::Matrix4d T;
  for (int k = 0; k < 16; ++k) T(k / 4, k % 4) = d[k].as<double>();
  return T;
}
Eigen::Matrix4d nested_matrix(const YAML::Node& n) {
  EXPECT_TRUE(n.IsSequence() && n.size() == 4);
  Eigen::Matrix4d T;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) T(r, c) = n[r][c].as<double>();
  return T;
}
Eigen::Matrix4d inverse(const Eigen::Matrix4d& T) {
  Eigen::Matrix4d I = Eigen::Matrix4d::Identity();
  I.topLeftCorner<3, 3>() = T.topLeftCorner<3, 3>().transpose();
  I.topRightCorner<3, 1>() = -T.topLeftCorner<3, 3>().transpose() * T.topRightCorner<3, 1>();
  return I;
}

// What a tool's calibration file says, in camimu's terms.
struct ToolCalibration {
  Eigen::Matrix4d T_imu_cam = Eigen::Matrix4d::Identity();
  double offset_s = 0;  // that tool's parameter, as the tool defines it
  // The IMU-clock time of a camera stamp, by the tool's own definition of its parameter.
  std::function<double(double)> imu_time_of_cam_time;
};

// ---- each tool's convention, from its documentation ----

// Kalibr: T_cam_imu maps IMU into camera; t_imu = t_cam + timeshift_cam_imu.
ToolCalibration read_kalibr(const std::string& text) {
  const YAML::Node cam0 = YAML::Load(text)["cam0"];
  ToolCalibration c;
  c.T_imu_cam = inverse(nested_matrix(cam0["T_cam_imu"]));
  c.offset_s = cam0["timeshift_cam_imu"].as<double>();
  const double dt = c.offset_s;
  c.imu_time_of_cam_time = [dt](double t_cam) { return t_cam + dt; };
  return c;
}
// OpenVINS: cam0.T_imu_cam = {R_CtoI, p_CinI} maps camera into IMU; calib_camimu_dt from
// timeshift_cam_imu with t_imu = t_cam + dt.
ToolCalibration read_openvins(const std::string& text) {
  const YAML::Node cam0 = load_opencv_yaml(text)["cam0"];
  ToolCalibration c;
  c.T_imu_cam = nested_matrix(cam0["T_imu_cam"]);
  c.offset_s = cam0["timeshift_cam_imu"].as<double>();
  const double dt = c.offset_s;
  c.imu_time_of_cam_time = [dt](double t_cam) { return t_cam + dt; };
  return c;
}
// VINS-Fusion: body_T_cam0 is cam0's pose in the body (IMU) frame; the estimator integrates the IMU up
// to image time + td, so the image stamp t_cam is the IMU-clock instant t_cam + td.
ToolCalibration read_vins_fusion(const std::string& text) {
  const YAML::Node n = load_opencv_yaml(text);
  ToolCalibration c;
  c.T_imu_cam = opencv_matrix(n["body_T_cam0"]);
  c.offset_s = n["td"].as<double>();
  const double td = c.offset_s;
  c.imu_time_of_cam_time = [td](double t_cam) { return t_cam + td; };
  return c;
}
// Basalt: T_imu_cam[0] {p, q (Hamilton, xyzw)} maps camera into IMU; t_imu = t_cam + cam_time_offset_ns.
ToolCalibration read_basalt(const std::string& text) {
  const Json root = parse_json(text);
  const Json& v = root["value0"];
  const Json& T = v["T_imu_cam"].arr.at(0);
  ToolCalibration c;
  const Eigen::Quaterniond q(T["qw"].num, T["qx"].num, T["qy"].num, T["qz"].num);
  EXPECT_NEAR(q.norm(), 1.0, 1e-9);
  c.T_imu_cam.topLeftCorner<3, 3>() = q.normalized().toRotationMatrix();
  c.T_imu_cam.topRightCorner<3, 1>() = Eigen::Vector3d(T["px"].num, T["py"].num, T["pz"].num);
  EXPECT_EQ(v["cam_time_offset_ns"].num, std::floor(v["cam_time_offset_ns"].num)) << "an integer";
  c.offset_s = v["cam_time_offset_ns"].num * 1e-9;
  const double dt = c.offset_s;
  c.imu_time_of_cam_time = [dt](double t_cam) { return t_cam + dt; };
  return c;
}
// ORB-SLAM3: IMU.T_b_c1 = transformation from camera 1 to body (IMU). No time offset: the images must
// be restamped; camimu says by how much in a comment ("t_imu = t_cam + X s").
ToolCalibration read_orbslam3(const std::string& text) {
  const YAML::Node n = load_opencv_yaml(text);
  ToolCalibration c;
  c.T_imu_cam = opencv_matrix(n["IMU.T_b_c1"]);
  std::smatch m;
  static const std::regex offset_comment(R"(t_imu = t_cam \+ ([-+0-9.eE]+) s)");
  if (std::regex_search(text, m, offset_comment)) c.offset_s = std::stod(m[1].str());
  const double dt = c.offset_s;
  c.imu_time_of_cam_time = [dt](double t_image) { return t_image + dt; };  // after restamping as told
  return c;
}

// The EuRoC cam0 calibration every fixture carries.
Eigen::Matrix4d euroc_T_BS_cam0() {
  Eigen::Matrix4d T;
  T << 0.0148655429818, -0.999880929698, 0.00414029679422, -0.0216401454975, 0.999557249008, 0.0149672133247,
      0.025715529948, -0.064676986768, -0.0257744366974, 0.00375618835797, 0.999660727178, 0.00981073058949, 0, 0, 0, 1;
  return T;
}

CalibrationResult make_result() {
  CalibrationResult r;
  r.status = Status::ok;
  r.q_imu_cam = Eigen::Quaterniond(Eigen::AngleAxisd(2.1, Eigen::Vector3d(0.3, -0.5, 0.8).normalized()));
  r.p_imu_cam_m = Eigen::Vector3d(0.051, -0.023, 0.114);
  r.time_offset_s = 0.0125;
  r.gyro_bias_radps = Eigen::Vector3d(0.001, -0.002, 0.003);
  r.accel_bias_mps2 = Eigen::Vector3d(0.01, 0.02, -0.03);
  r.gravity_world_mps2 = Eigen::Vector3d(0, 0, -9.81);
  r.sigma.rotation_deg = Eigen::Vector3d(0.01, 0.02, 0.03);
  r.sigma.time_offset_s = 1e-4;
  r.rotation_residuals.after.count = 100;
  r.rotation_residuals.after.rms = 0.05;
  r.solver.termination = "CONVERGENCE";
  r.imu.path = "imu0/data.csv";
  r.imu.sha256 = "9f86d081884c7d659a2feaa0c55ad015a3bf4f1b2b0b822cd15d6c15b0f00a08";
  r.trajectory.path = "traj \"quoted\".tum";
  r.options["estimate"] = "full";
  r.warnings.push_back("line one\nline two");
  return r;
}

// The file `name` among those `format` writes (every format writes one, openvins two).
std::string export_file(const CalibrationResult& r, const std::string& format, const std::string& name) {
  const auto files = export_files(r, format);
  EXPECT_EQ(files.size(), format == "openvins" ? 2u : 1u) << format;
  for (const auto& [file, text] : files)
    if (file == name) return text;
  ADD_FAILURE() << format << " writes no " << name;
  return "";
}

// The tool's reading of the export agrees with the result: frame direction (a point mapped from
// camera into IMU) and offset sign (the IMU-clock time of a camera stamp).
void expect_round_trip(const ToolCalibration& c, const CalibrationResult& r, double time_tol_s = 1e-12) {
  const Eigen::Matrix4d T_expect = T_imu_cam_matrix(r);
  EXPECT_LT((c.T_imu_cam - T_expect).cwiseAbs().maxCoeff(), 1e-9) << c.T_imu_cam << "\nvs\n" << T_expect;
  const Eigen::Vector3d p_cam(0.3, -1.2, 2.5);
  const Eigen::Vector3d p_imu_expect = r.q_imu_cam * p_cam + r.p_imu_cam_m.value_or(Eigen::Vector3d::Zero());
  const Eigen::Vector3d p_imu = (c.T_imu_cam * p_cam.homogeneous()).head<3>();
  EXPECT_LT((p_imu - p_imu_expect).norm(), 1e-9);
  const double t_cam = 100.0;
  EXPECT_NEAR(c.imu_time_of_cam_time(t_cam), t_cam + r.clock_offset_s + r.time_offset_s, time_tol_s);
}

void expect_fixture_reads_as_euroc(const ToolCalibration& c) {
  EXPECT_LT((c.T_imu_cam - euroc_T_BS_cam0()).cwiseAbs().maxCoeff(), 1e-9) << c.T_imu_cam;
  EXPECT_EQ(c.offset_s, 0.0);
}

// Every key the export writes exists in the fixture with the same node type (and, for
// sequences, the same length), recursively: the export is in the tool's layout.
void expect_same_layout(const YAML::Node& exported, const YAML::Node& reference, const std::string& where = "") {
  ASSERT_EQ(exported.Type(), reference.Type()) << "at '" << where << "'";
  if (exported.IsMap()) {
    for (const auto& kv : exported) {
      const std::string key = kv.first.as<std::string>();
      ASSERT_TRUE(reference[key]) << "key '" << where << key << "' is not in the tool's layout";
      expect_same_layout(kv.second, reference[key], where + key + ".");
    }
  } else if (exported.IsSequence()) {
    ASSERT_EQ(exported.size(), reference.size()) << "at '" << where << "'";
    for (size_t i = 0; i < exported.size(); ++i)
      expect_same_layout(exported[i], reference[i], where + std::to_string(i) + ".");
  }
}
// JSON layout check: objects' keys exist in the fixture, arrays non-empty with the fixture's element type.
void expect_same_layout(const Json& exported, const Json& reference, const std::string& where = "") {
  ASSERT_EQ(exported.type, reference.type) << "at '" << where << "'";
  if (exported.type == Json::Type::object) {
    for (const auto& kv : exported.obj) {
      ASSERT_TRUE(reference.has(kv.first)) << "key '" << where << kv.first << "' is not in the tool's layout";
      expect_same_layout(kv.second, reference[kv.first], where + kv.first + ".");
    }
  } else if (exported.type == Json::Type::array) {
    ASSERT_EQ(exported.arr.size(), reference.arr.size()) << "at '" << where << "'";
    for (size_t i = 0; i < exported.arr.size(); ++i) expect_same_layout(exported.arr[i], reference.arr[i], where);
  }
}

// Every tool's export of `r`, read back in that tool's convention, gives r's extrinsic and offset.
void expect_every_tool_reads_it_back(const CalibrationResult& r) {
  expect_round_trip(read_kalibr(export_file(r, "kalibr", "camchain-imucam.yaml")), r);
  expect_round_trip(read_openvins(export_file(r, "openvins", "kalibr_imucam_chain.yaml")), r);
  expect_round_trip(read_vins_fusion(export_file(r, "vins-fusion", "vins_fusion_imu_cam.yaml")), r);
  expect_round_trip(read_basalt(export_file(r, "basalt", "basalt_calib_imu_cam.json")), r, 0.5e-9);
  expect_round_trip(read_orbslam3(export_file(r, "orbslam3", "orbslam3_imu_cam.yaml")), r);
}

// ---------------------------------------------------------------- tests

TEST(InteropExports, KnownFormatsAndUnknownFormatError) {
  EXPECT_EQ(export_formats(), (std::vector<std::string>{"kalibr", "openvins", "vins-fusion", "basalt", "orbslam3",
                                                        "json", "aligned-trajectory"}));
  EXPECT_THROW(export_files(make_result(), "rovio"), UsageError);
  EXPECT_THROW(check_export_formats({"json", "rovio"}), UsageError);
  EXPECT_NO_THROW(check_export_formats(export_formats()));
}

TEST(InteropExports, Kalibr) {
  expect_fixture_reads_as_euroc(read_kalibr(fixture("kalibr_camchain-imucam.yaml")));
  const CalibrationResult r = make_result();
  const std::string text = export_file(r, "kalibr", "camchain-imucam.yaml");
  EXPECT_EQ(text, camchain_imucam_yaml(r));
  expect_same_layout(YAML::Load(text), YAML::Load(fixture("kalibr_camchain-imucam.yaml")));
  expect_round_trip(read_kalibr(text), r);
}

TEST(InteropExports, OpenVins) {
  const std::string ref = fixture("openvins_kalibr_imucam_chain.yaml");
  expect_fixture_reads_as_euroc(read_openvins(ref));
  const CalibrationResult r = make_result();
  const std::string text = export_file(r, "openvins", "kalibr_imucam_chain.yaml");
  expect_same_layout(load_opencv_yaml(text), load_opencv_yaml(ref));
  expect_round_trip(read_openvins(text), r);
  EXPECT_NE(text.find("fill in from your camera calibration"), std::string::npos);
  // OpenVINS and Kalibr describe the same extrinsic in opposite directions.
  EXPECT_LT((read_openvins(text).T_imu_cam - read_kalibr(camchain_imucam_yaml(r)).T_imu_cam).cwiseAbs().maxCoeff(),
            1e-9);
}

// A 3 x 3 matrix written as three rows of three numbers.
Eigen::Matrix3d matrix3(const YAML::Node& rows) {
  Eigen::Matrix3d A;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) A(i, j) = rows[i][j].as<double>();
  return A;
}

// OpenVINS's IMU intrinsics ("kalibr" model): the loader takes Da = Ta^-1 and corrects
// a = R_IMUtoACC^T Da (a_m - b_a); read back that way, a measured specific force gives the true one
// of camimu's model a_true = diag(t_a) a_m - c (c = t_a b), to the file's round-trip digits.
TEST(InteropExports, OpenVinsImuIntrinsics) {
  const std::string ref = fixture("openvins_kalibr_imu_chain.yaml");
  CalibrationResult r = make_result();
  r.imu.rate_hz = 200.0;
  r.imu_intrinsics.model = "scale";
  r.imu_intrinsics.accel_scale_correction = Eigen::Vector3d(1.0417, 1.0, 0.9873);
  const std::string text = export_file(r, "openvins", "kalibr_imu_chain.yaml");
  expect_same_layout(load_opencv_yaml(text), load_opencv_yaml(ref));
  const YAML::Node imu0 = load_opencv_yaml(text)["imu0"];
  EXPECT_EQ(imu0["model"].as<std::string>(), "kalibr");
  EXPECT_DOUBLE_EQ(imu0["update_rate"].as<double>(), 200.0);
  const Eigen::Matrix3d Ta = matrix3(imu0["Ta"]), Tw = matrix3(imu0["Tw"]), R_acc = matrix3(imu0["R_IMUtoACC"]),
                        R_gyro = matrix3(imu0["R_IMUtoGYRO"]), Tg = matrix3(imu0["Tg"]);
  const Eigen::Vector3d b = r.accel_bias_mps2.value(), a_m(0.3, -9.2, 1.7), w_m(0.1, 0.2, -0.3);
  const Eigen::Vector3d a_openvins = R_acc.transpose() * Ta.inverse() * (a_m - b);
  const Eigen::Vector3d t = r.imu_intrinsics.accel_scale_correction;
  const Eigen::Vector3d a_camimu = t.asDiagonal() * a_m - t.asDiagonal() * b;
  EXPECT_LT((a_openvins - a_camimu).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((R_gyro.transpose() * Tw.inverse() * w_m - w_m).norm(), 1e-15);  // camimu: no gyro intrinsics
  EXPECT_EQ(Tg, Eigen::Matrix3d::Zero());
  // The noise model is not camimu's to give: placeholders, never made-up figures.
  EXPECT_FALSE(imu0["accelerometer_random_walk"]);
  EXPECT_NE(text.find("# accelerometer_random_walk:"), std::string::npos);
}

// Scale-misalignment (docs/math.md 3a): the lower-triangular accel_matrix is OpenVINS's Ta as it
// is; the full gyro_matrix is split as Tw R_IMUtoGYRO with Tw lower triangular (positive
// diagonal) and R_IMUtoGYRO a rotation. Read back through OpenVINS's w = R_IMUtoGYRO^T Tw^-1
// (w_m - b_g) (Dw = Tw^-1) it gives camimu's T_g (w_m - b_g), and a = Ta^-1 (a_m - b_a) its
// T_a a_m - c (c = T_a b_a), to rounding.
TEST(InteropExports, OpenVinsScaleMisalignment) {
  CalibrationResult r = make_result();
  r.imu_intrinsics.model = "scale-misalignment";
  r.imu_intrinsics.accel_scale_correction = Eigen::Vector3d(1.02, 0.985, 1.03);
  r.imu_intrinsics.accel_misalignment = Eigen::Vector3d(0.004, -0.006, 0.005);
  r.imu_intrinsics.gyro_matrix_estimated.fill(true);
  r.imu_intrinsics.gyro_correction << 0.99, 0.004, -0.003, -0.005, 1.015, 0.006, 0.007, -0.004, 1.02;
  const YAML::Node imu0 = load_opencv_yaml(export_file(r, "openvins", "kalibr_imu_chain.yaml"))["imu0"];
  const Eigen::Matrix3d Ta = matrix3(imu0["Ta"]), Tw = matrix3(imu0["Tw"]), R_acc = matrix3(imu0["R_IMUtoACC"]),
                        R_gyro = matrix3(imu0["R_IMUtoGYRO"]);
  for (const Eigen::Matrix3d* L : {&Ta, &Tw}) {
    EXPECT_EQ(L->triangularView<Eigen::StrictlyUpper>().toDenseMatrix().norm(), 0.0);
    EXPECT_GT(L->diagonal().minCoeff(), 0.0);
  }
  EXPECT_LT((R_gyro * R_gyro.transpose() - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  EXPECT_GT(R_gyro.determinant(), 0.0);
  EXPECT_EQ(R_acc, Eigen::Matrix3d::Identity());
  const Eigen::Vector3d b(0.01, -0.02, 0.03), a_m(0.3, -9.2, 1.7), w_m(0.1, 0.2, -0.3), bg(0.002, -0.001, 0.003);
  const Eigen::Matrix3d T_a = r.imu_intrinsics.accel_correction(), T_g = r.imu_intrinsics.gyro_correction;
  EXPECT_LT((R_gyro.transpose() * Tw.inverse() * (w_m - bg) - T_g * (w_m - bg)).norm(), 1e-9);
  EXPECT_LT((Ta.inverse() * (a_m - b) - T_a * (a_m - b)).norm(), 1e-9);
}

TEST(InteropExports, VinsFusion) {
  const std::string ref = fixture("vins_fusion_euroc_mono_imu_config.yaml");
  expect_fixture_reads_as_euroc(read_vins_fusion(ref));
  const CalibrationResult r = make_result();
  const std::string text = export_file(r, "vins-fusion", "vins_fusion_imu_cam.yaml");
  expect_same_layout(load_opencv_yaml(text), load_opencv_yaml(ref));
  expect_round_trip(read_vins_fusion(text), r);
  EXPECT_DOUBLE_EQ(read_vins_fusion(text).offset_s, 0.0125);  // same sign as time_offset_s
}

TEST(InteropExports, Basalt) {
  const std::string ref = fixture("basalt_euroc_calib.json");
  expect_fixture_reads_as_euroc(read_basalt(ref));
  const CalibrationResult r = make_result();
  const std::string text = export_file(r, "basalt", "basalt_calib_imu_cam.json");
  expect_same_layout(parse_json(text), parse_json(ref));
  expect_round_trip(read_basalt(text), r, 0.5e-9);  // integer ns
  EXPECT_EQ(parse_json(text)["value0"]["cam_time_offset_ns"].num, 12500000.0);
}

TEST(InteropExports, Orbslam3) {
  const std::string ref = fixture("orbslam3_EuRoC_settings.yaml");
  expect_fixture_reads_as_euroc(read_orbslam3(ref));
  const CalibrationResult r = make_result();
  const std::string text = export_file(r, "orbslam3", "orbslam3_imu_cam.yaml");
  expect_same_layout(load_opencv_yaml(text), load_opencv_yaml(ref));
  expect_round_trip(read_orbslam3(text), r);
  EXPECT_NE(text.find("no camera-IMU time-offset parameter"), std::string::npos);
  EXPECT_NE(text.find("12500000 ns"), std::string::npos);
  EXPECT_NE(text.find("add this to every image"), std::string::npos);
}

// The type a YAML 1.2 reader gives a scalar: quoted, a string; plain, null, a flag or a number by
// the core schema, else a string.
Json::Type yaml_scalar_type(const YAML::Node& y) {
  if (y.Tag() == "!") return Json::Type::string;
  static const std::regex flag("true|True|TRUE|false|False|FALSE");
  static const std::regex number(
      R"([-+]?(\.[0-9]+|[0-9]+(\.[0-9]*)?)([eE][-+]?[0-9]+)?|0o[0-7]+|0x[0-9a-fA-F]+|[-+]?\.(inf|Inf|INF)|\.(nan|NaN|NAN))");
  if (std::regex_match(y.Scalar(), flag)) return Json::Type::boolean;
  if (std::regex_match(y.Scalar(), number)) return Json::Type::number;
  return Json::Type::string;
}

// calibration.json holds exactly calibration.yaml's keys and values, each of the type the YAML
// gives it.
void expect_json_matches_yaml(const Json& j, const YAML::Node& y, const std::string& where) {
  switch (y.Type()) {
    case YAML::NodeType::Null:
    case YAML::NodeType::Undefined: EXPECT_EQ(j.type, Json::Type::null) << where; return;
    case YAML::NodeType::Map:
      ASSERT_EQ(j.type, Json::Type::object) << where;
      ASSERT_EQ(j.obj.size(), y.size()) << where;
      for (const auto& kv : y) {
        const std::string k = kv.first.as<std::string>();
        ASSERT_TRUE(j.has(k)) << where << k;
        expect_json_matches_yaml(j[k], kv.second, where + k + ".");
      }
      return;
    case YAML::NodeType::Sequence:
      ASSERT_EQ(j.type, Json::Type::array) << where;
      ASSERT_EQ(j.arr.size(), y.size()) << where;
      for (size_t i = 0; i < y.size(); ++i) expect_json_matches_yaml(j.arr[i], y[i], where + std::to_string(i) + ".");
      return;
    case YAML::NodeType::Scalar: {
      const Json::Type t = yaml_scalar_type(y);
      const bool non_finite = t == Json::Type::number && !std::isfinite(y.as<double>());
      ASSERT_EQ(j.type, non_finite ? Json::Type::null : t) << where << " '" << y.Scalar() << "'";
      if (t == Json::Type::number && !non_finite) {
        EXPECT_DOUBLE_EQ(j.num, y.as<double>()) << where;
      } else if (t == Json::Type::boolean) {
        EXPECT_EQ(j.b, y.as<bool>()) << where;
      } else if (t == Json::Type::string) {
        EXPECT_EQ(j.str, y.Scalar()) << where;
      }
      return;
    }
  }
}

TEST(InteropExports, JsonHasEveryCalibrationYamlKey) {
  CalibrationResult r = make_result();
  r.p_imu_cam_m.reset();  // nulls survive as null
  const std::string text = export_file(r, "json", "calibration.json");
  const Json j = parse_json(text);
  expect_json_matches_yaml(j, YAML::Load(calibration_yaml(r)), "");
  EXPECT_EQ(j["status"].str, "ok");
  EXPECT_EQ(j["p_imu_cam_m"].type, Json::Type::null);
  EXPECT_EQ(j["inputs"]["imu"]["sha256"].type, Json::Type::string);
  EXPECT_EQ(j["inputs"]["trajectory"]["path"].str, "traj \"quoted\".tum");
  EXPECT_EQ(j["warnings"].arr.at(0).str, "line one\nline two");
  // Round trip in camimu's own convention.
  ToolCalibration c;
  const Json& T = j["T_imu_cam"];
  for (int row = 0; row < 4; ++row)
    for (int col = 0; col < 4; ++col) c.T_imu_cam(row, col) = T.arr.at(row).arr.at(col).num;
  c.offset_s = j["time_offset_s"].num;
  const double dt = c.offset_s;
  c.imu_time_of_cam_time = [dt](double t_cam) { return t_cam + dt; };
  expect_round_trip(c, r);
  const Json& q = j["q_imu_cam_xyzw"];
  EXPECT_LT(Eigen::Quaterniond(q.arr[3].num, q.arr[0].num, q.arr[1].num, q.arr[2].num).angularDistance(r.q_imu_cam),
            1e-9);
}

// Strings a YAML reader would take for numbers, flags or null (paths `2024` and `1e3`, a ROS
// frame_id `1`) are strings in calibration.yaml (quoted) and in calibration.json; numbers and
// flags stay numbers and flags, echoed options included.
TEST(InteropExports, NumericLookingStringsAreStringsInBothFiles) {
  CalibrationResult r = make_result();
  r.imu.path = "2024";
  r.trajectory.path = "1e3";
  r.trajectory.topic.topic = "/pose";
  r.trajectory.topic.frame_id = "1";
  r.trajectory.topic.child_frame_id = "true";
  r.imu.format = "null";
  r.options["loss"] = "yes";
  r.options["loss_scale"] = 3.0;
  r.options["joint_refinement"] = true;
  const YAML::Node y = YAML::Load(calibration_yaml(r));
  const Json j = parse_json(export_file(r, "json", "calibration.json"));
  expect_json_matches_yaml(j, y, "");
  const auto expect_string = [&](const YAML::Node& yn, const Json& jn, const std::string& value) {
    EXPECT_EQ(yn.Tag(), "!") << value << " is not quoted in calibration.yaml";
    EXPECT_EQ(yn.as<std::string>(), value);
    EXPECT_EQ(jn.type, Json::Type::string) << value;
    EXPECT_EQ(jn.str, value);
  };
  expect_string(y["inputs"]["imu"]["path"], j["inputs"]["imu"]["path"], "2024");
  expect_string(y["inputs"]["imu"]["format"], j["inputs"]["imu"]["format"], "null");
  expect_string(y["inputs"]["trajectory"]["path"], j["inputs"]["trajectory"]["path"], "1e3");
  expect_string(y["inputs"]["trajectory"]["topic"]["frame_id"], j["inputs"]["trajectory"]["topic"]["frame_id"], "1");
  expect_string(y["inputs"]["trajectory"]["topic"]["child_frame_id"],
                j["inputs"]["trajectory"]["topic"]["child_frame_id"], "true");
  expect_string(y["options"]["loss"], j["options"]["loss"], "yes");
  EXPECT_EQ(j["options"]["loss_scale"].type, Json::Type::number);
  EXPECT_EQ(j["options"]["loss_scale"].num, 3.0);
  EXPECT_EQ(y["options"]["loss_scale"].Scalar(), "3");
  EXPECT_EQ(j["options"]["joint_refinement"].type, Json::Type::boolean);
  EXPECT_EQ(y["options"]["joint_refinement"].Scalar(), "true");
  EXPECT_NE(y["options"]["joint_refinement"].Tag(), "!");
}

// The document tree's scalars: what is quoted in YAML, how numbers, null and non-finite values
// read in JSON.
TEST(InteropExports, DocumentScalarsKeepTheirTypes) {
  for (const char* s :
       {"2024", "1e3",   "-1.5", ".5",  "0x1F", "1_000", "1:30", ".inf", "-.Inf",      ".nan",
        "true", "False", "yes",  "off", "y",    "~",     "null", "",     "2024-01-01", "2024-1-1 10:00:00"})
    EXPECT_TRUE(doc::plain_scalar_is_not_a_string(s)) << s;
  for (const char* s : {"imu.csv", "huber", "auto", "2024.csv", "1e3x", "v1", "/imu0", "inf", "nan", "1 2", "-x"})
    EXPECT_FALSE(doc::plain_scalar_is_not_a_string(s)) << s;
  doc::Builder b;
  b << YAML::BeginMap << YAML::Key << "a" << YAML::Value << 1 << YAML::Key << "b" << YAML::Value << -2.5e-3;
  b << YAML::Key << "c" << YAML::Value << HUGE_VAL << YAML::Key << "d" << YAML::Value << YAML::Null;
  b << YAML::Key << "e" << YAML::Value << true << YAML::Key << "f" << YAML::Value << "12";
  b << YAML::Key << "g" << YAML::Value << YAML::Flow << YAML::BeginSeq << 1 << "x" << YAML::EndSeq;
  b << YAML::Key << "h" << YAML::Value << YAML::BeginMap << YAML::EndMap;
  b << YAML::Key << "i" << YAML::Comment("why") << YAML::Value << doc::Real{1.0 / 3, 3} << YAML::EndMap;
  const Json j = parse_json(doc::to_json(b.root(), 12));
  EXPECT_EQ(j["a"].num, 1.0);
  EXPECT_EQ(j["b"].num, -2.5e-3);
  EXPECT_EQ(j["c"].type, Json::Type::null);
  EXPECT_EQ(j["d"].type, Json::Type::null);
  EXPECT_TRUE(j["e"].b);
  EXPECT_EQ(j["f"].str, "12");
  EXPECT_EQ(j["g"].arr.at(1).str, "x");
  EXPECT_EQ(j["h"].type, Json::Type::object);
  EXPECT_EQ(j["i"].num, 0.333);
  const std::string yaml_text = doc::to_yaml(b.root(), 12);
  const YAML::Node y = YAML::Load(yaml_text);
  EXPECT_EQ(y["f"].Tag(), "!") << yaml_text;  // quoted: "12"
  EXPECT_EQ(y["a"].Tag(), "?") << yaml_text;  // plain: 1
  EXPECT_EQ(y["c"].Scalar(), ".inf");
  EXPECT_TRUE(y["d"].IsNull());
  EXPECT_EQ(y["i"].Scalar(), "0.333");
  EXPECT_NE(yaml_text.find("# why"), std::string::npos) << yaml_text;
  EXPECT_THROW(doc::Builder() << YAML::BeginMap << YAML::Value, InternalError);
}

TEST(InteropExports, ClockOffsetIsIncludedAndNoted) {
  CalibrationResult r = make_result();
  r.clock_offset_s = 3.0;
  expect_every_tool_reads_it_back(r);
  EXPECT_NE(export_file(r, "vins-fusion", "vins_fusion_imu_cam.yaml").find("clock_offset_s"), std::string::npos);
}

TEST(InteropExports, RotationOnlyWritesZeroTranslationWithANote) {
  CalibrationResult r = make_result();
  r.p_imu_cam_m.reset();
  r.estimate = Estimate::rotation_only;
  for (const std::string f : {"openvins", "vins-fusion", "orbslam3"}) {
    const std::string text = export_files(r, f).at(0).second;
    EXPECT_NE(text.find("Translation was not estimated"), std::string::npos) << f;
  }
  expect_round_trip(read_vins_fusion(export_files(r, "vins-fusion").at(0).second), r);
  expect_round_trip(read_basalt(export_files(r, "basalt").at(0).second), r, 0.5e-9);
}

TEST(InteropExports, WriteResultsWritesEveryRequestedExportOnce) {
  const std::string dir = test::make_temp_dir("interop_exports") + "/out";
  OutputRequest req;
  req.output_dir = dir;
  req.exports = {"kalibr", "openvins", "vins-fusion", "basalt", "orbslam3", "json", "json"};
  const std::vector<std::string> files = write_results(make_result(), req);
  for (const char* name :
       {"calibration.yaml", "camchain-imucam.yaml", "kalibr_imucam_chain.yaml", "kalibr_imu_chain.yaml",
        "vins_fusion_imu_cam.yaml", "basalt_calib_imu_cam.json", "orbslam3_imu_cam.yaml", "calibration.json"}) {
    EXPECT_EQ(std::count(files.begin(), files.end(), name), 1) << name;
    EXPECT_TRUE(std::filesystem::exists(dir + "/" + name)) << name;
  }
  expect_round_trip(read_vins_fusion(read_text(dir + "/vins_fusion_imu_cam.yaml")), make_result());
  OutputRequest bad = req;
  bad.exports = {"rovio"};
  bad.output_dir = dir + "_bad";
  EXPECT_THROW(write_results(make_result(), bad), UsageError);
  EXPECT_FALSE(std::filesystem::exists(bad.output_dir));
}

// A drift (issue 28.4): the formats with one constant offset carry the offset at time_reference_s
// (time_offset_s holds there) and say the drift is not representable; Basalt's JSON has no comments,
// so a run warning says it; json (every calibration.yaml key) carries clock_drift_ppm itself.
TEST(InteropExports, DriftIsNotedWhereItIsNotRepresentable) {
  CalibrationResult r = make_result();
  r.clock_drift_ppm = -80.0;
  r.time_reference_s = 1403636880.5;
  expect_every_tool_reads_it_back(r);
  EXPECT_NE(export_file(r, "kalibr", "camchain-imucam.yaml").find("not representable"), std::string::npos);
  for (const auto& [format, name] :
       std::vector<std::pair<std::string, std::string>>{{"openvins", "kalibr_imucam_chain.yaml"},
                                                        {"vins-fusion", "vins_fusion_imu_cam.yaml"},
                                                        {"orbslam3", "orbslam3_imu_cam.yaml"}}) {
    const std::string text = export_file(r, format, name);
    EXPECT_NE(text.find("clock drift (clock_drift_ppm = -80) is not representable"), std::string::npos) << text;
    EXPECT_NE(text.find("time_reference_s = 1403636880.5 s"), std::string::npos) << text;
  }
  const std::vector<std::string> all = {"kalibr", "openvins", "vins-fusion", "basalt", "orbslam3", "json"};
  const std::vector<std::string> w = export_warnings(r, all);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_NE(w[0].find("basalt_calib_imu_cam.json"), std::string::npos) << w[0];
  EXPECT_NE(w[0].find("(-80 ppm)"), std::string::npos) << w[0];
  EXPECT_NE(export_file(r, "json", "calibration.json").find("\"clock_drift_ppm\": -80"), std::string::npos);
  // No drift: no note and no warning.
  const CalibrationResult plain = make_result();
  EXPECT_TRUE(export_warnings(plain, all).empty());
  for (const std::string f : {"openvins", "vins-fusion", "orbslam3"})
    EXPECT_EQ(export_files(plain, f).at(0).second.find("not representable"), std::string::npos) << f;
}

// --export aligned-trajectory (issue 29): read back, every line is the IMU's pose
// T_world_imu = T_world_cam(scaled) * T_cam_imu at t_imu = t_cam + offsets + drift, to the file's
// 9 significant digits (positions of a few metres: 1e-8 m; quaternions 1e-9).
TEST(InteropExports, AlignedTrajectoryIsTheImuPoseAtScale) {
  CalibrationResult r = make_result();
  r.scale = 1.25;
  r.clock_offset_s = 2.0;
  r.clock_drift_ppm = 150.0;
  r.time_reference_s = 10.0;
  Trajectory traj;
  for (int k = 0; k < 50; ++k) {
    StampedPose p;
    p.t_ns = 5'000'000'000LL + 100'000'000LL * k + 137;
    p.q_world_cam = Eigen::Quaterniond(Eigen::AngleAxisd(0.1 * k, Eigen::Vector3d(0.2, 0.9, -0.4).normalized()));
    p.p_world_cam = Eigen::Vector3d(std::sin(0.3 * k), 0.5 * std::cos(0.2 * k), 0.01 * k);
    traj.poses.push_back(p);
  }
  r.aligned_trajectory = aligned_trajectory(traj, r);
  EXPECT_NO_THROW(check_export_formats({"aligned-trajectory"}));
  const std::string text = export_file(r, "aligned-trajectory", "aligned_trajectory_tum.txt");
  EXPECT_NE(text.find("T_world_imu = T_world_cam * T_cam_imu"), std::string::npos);
  Eigen::Matrix4d T_imu_cam = Eigen::Matrix4d::Identity();
  T_imu_cam.topLeftCorner<3, 3>() = r.q_imu_cam.toRotationMatrix();
  T_imu_cam.topRightCorner<3, 1>() = *r.p_imu_cam_m;
  const Eigen::Matrix4d T_cam_imu = T_imu_cam.inverse();
  std::istringstream in(text);
  std::string line;
  size_t k = 0;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    ASSERT_LT(k, traj.poses.size());
    std::istringstream f(line);
    double t, x, y, z, qx, qy, qz, qw;
    ASSERT_TRUE(f >> t >> x >> y >> z >> qx >> qy >> qz >> qw) << line;
    const StampedPose& p = traj.poses[k];
    const double t_cam = 1e-9 * static_cast<double>(p.t_ns);
    EXPECT_NEAR(t, t_cam + 2.0 + 0.0125 + 150e-6 * (t_cam - 10.0), 1e-9) << line;
    Eigen::Matrix4d T_world_cam = Eigen::Matrix4d::Identity();
    T_world_cam.topLeftCorner<3, 3>() = p.q_world_cam.toRotationMatrix();
    T_world_cam.topRightCorner<3, 1>() = r.scale * p.p_world_cam;
    const Eigen::Matrix4d T_world_imu = T_world_cam * T_cam_imu;
    EXPECT_LT((Eigen::Vector3d(x, y, z) - T_world_imu.topRightCorner<3, 1>()).norm(), 1e-8) << line;
    const Eigen::Quaterniond q(qw, qx, qy, qz);
    EXPECT_NEAR(q.norm(), 1.0, 1e-8);
    EXPECT_LT(Eigen::AngleAxisd(
                  Eigen::Matrix3d(q.normalized().toRotationMatrix().transpose() * T_world_imu.topLeftCorner<3, 3>()))
                  .angle(),
              1e-8)
        << line;
    ++k;
  }
  EXPECT_EQ(k, traj.poses.size());
  // Without the poses (the pipeline fills them only when the export is asked for) it refuses.
  CalibrationResult empty = make_result();
  EXPECT_THROW(export_files(empty, "aligned-trajectory"), InternalError);
}

}  // namespace
}  // namespace camimu
