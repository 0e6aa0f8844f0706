// load_calibrate_config / validate_calibrate_config on temp files, and the CLI override of a
// config value.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "camimu/core/errors.hpp"
#include "camimu/pipeline/config.hpp"
#include "camimu/pipeline/gates.hpp"
#include "support/paths.hpp"
#include "support/sim_helpers.hpp"

namespace camimu {
namespace {

namespace fs = std::filesystem;

using test::write_config;

// Loads and expects an InputError; returns its what().
std::string load_error(const std::string& path) {
  try {
    load_calibrate_config(path);
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InputError for " << path;
  return "";
}

TEST(Config, EveryKeyApplied) {
  const std::string path = write_config("cfg_all", R"(imu:
  path: sub/imu.csv
  format: generic
  delimiter: ";"
  columns: {t: 1, gyro: [2, 3, 4], accel: [5, 6, 7]}
  time_unit: us
  gyro_unit: degps
  accel_unit: g
  gyro_noise_density_radps_sqrthz: 1.0e-3
  accel_noise_density_mps2_sqrthz: 3.0e-2
  max_gap_periods: 7
trajectory:
  path: traj.txt
  format: generic
  delimiter: ","
  columns: {t: 2, position: [3, 4, 5], quaternion_xyzw: [6, 7, 8, 9]}
  time_unit: ms
  poses: T_cam_world
  rotation_noise_deg: 0.2
  position_noise_m: 0.003
estimate: rotation-only
scale: free
time_offset: {search_window_s: 0.7, initial_s: 0.01, fixed: true, detect_clock_offset: false}
extrinsic:
  initial_T_imu_cam: [[1, 0, 0, 0.1], [0, 1, 0, 0.2], [0, 0, 1, 0.3], [0, 0, 0, 1]]
  fix_rotation: true
  fix_translation: true
gyro_bias: {initial_radps: [0.1, 0.2, 0.3], fixed: true}
accel_bias: {initial_mps2: [0.4, 0.5, 0.6], fixed: true}
gravity: {norm_mps2: 9.80665, fixed: true}
solver:
  loss: cauchy
  loss_scale: 2.5
  max_iterations: 42
  max_relinearisations: 3
  threads: 2
  accel_weight_noise_density_mps2_sqrthz: 0.05
  joint_refinement: false
  init_window_s: 0.8
observability: {weak_below: 0.02, unobservable_below: 0.0002, single_axis_snr_below: 5}
gates: {max_rotation_residual_deg: 0.5, max_sigma_rotation_deg: 0.1, max_sigma_time_offset_s: 0.001, max_sigma_translation_m: 0.01}
expect:
  T_imu_cam: [[0, -1, 0, 0.01], [1, 0, 0, 0.02], [0, 0, 1, 0.03], [0, 0, 0, 1]]
  time_offset_s: 0.003
  tolerance_deg: 0.2
  tolerance_m: 0.02
  tolerance_s: 0.004
outputs: {export: [kalibr, openvins], report: false, residuals_csv: false}
allow_degenerate: true
name: job-a
)");
  const fs::path dir = fs::path(path).parent_path();
  const CalibrateConfig c = load_calibrate_config(path);
  EXPECT_EQ(c.source, path);
  // Relative paths resolve against the config's folder.
  EXPECT_EQ(c.imu_path, (dir / "sub/imu.csv").lexically_normal().string());
  EXPECT_EQ(c.trajectory_path, (dir / "traj.txt").lexically_normal().string());
  EXPECT_EQ(c.imu_format_name, "generic");
  EXPECT_EQ(c.imu_format.kind, ImuFormat::Kind::generic);
  EXPECT_EQ(c.imu_format.delimiter, ';');
  EXPECT_EQ(c.imu_format.col_t, 1);
  EXPECT_EQ(c.imu_format.col_gyro[0], 2);
  EXPECT_EQ(c.imu_format.col_gyro[2], 4);
  EXPECT_EQ(c.imu_format.col_accel[0], 5);
  EXPECT_EQ(c.imu_format.col_accel[2], 7);
  EXPECT_EQ(c.imu_format.time_unit, TimeUnit::us);
  EXPECT_EQ(c.imu_format.gyro_unit, GyroUnit::degps);
  EXPECT_EQ(c.imu_format.accel_unit, AccelUnit::g);
  EXPECT_DOUBLE_EQ(c.solver.imu_noise.gyro_noise_density_radps_sqrthz, 1e-3);
  EXPECT_DOUBLE_EQ(c.solver.imu_noise.accel_noise_density_mps2_sqrthz, 3e-2);
  EXPECT_DOUBLE_EQ(c.imu_format.max_gap_periods, 7.0);
  EXPECT_DOUBLE_EQ(c.solver.max_gap_periods, 7.0);

  EXPECT_EQ(c.trajectory_format_name, "generic");
  EXPECT_EQ(c.trajectory_format.kind, TrajectoryFormat::Kind::generic);
  EXPECT_EQ(c.trajectory_format.delimiter, ',');
  EXPECT_EQ(c.trajectory_format.col_t, 2);
  EXPECT_EQ(c.trajectory_format.col_p[0], 3);
  EXPECT_EQ(c.trajectory_format.col_p[2], 5);
  EXPECT_EQ(c.trajectory_format.col_q[0], 6);
  EXPECT_EQ(c.trajectory_format.col_q[3], 9);
  EXPECT_EQ(c.trajectory_format.time_unit, TimeUnit::ms);
  EXPECT_EQ(c.trajectory_format.rotation, PoseRotation::R_cam_world);
  EXPECT_EQ(c.trajectory_format.position, PosePosition::p_cam_world);
  EXPECT_DOUBLE_EQ(c.solver.rotation_noise_deg, 0.2);
  EXPECT_DOUBLE_EQ(c.solver.position_noise_m, 0.003);

  EXPECT_FALSE(c.estimate_full);
  EXPECT_TRUE(c.solver.free_scale);
  EXPECT_DOUBLE_EQ(c.alignment.search_window_s, 0.7);
  ASSERT_TRUE(c.solver.initial_time_offset_s.has_value());
  EXPECT_DOUBLE_EQ(*c.solver.initial_time_offset_s, 0.01);
  EXPECT_TRUE(c.solver.fix_time_offset);
  EXPECT_FALSE(c.alignment.detect_clock_offset);

  ASSERT_TRUE(c.solver.initial_q_imu_cam.has_value());
  EXPECT_NEAR(c.solver.initial_q_imu_cam->angularDistance(Eigen::Quaterniond::Identity()), 0.0, 1e-12);
  ASSERT_TRUE(c.solver.initial_p_imu_cam_m.has_value());
  EXPECT_TRUE(c.solver.initial_p_imu_cam_m->isApprox(Eigen::Vector3d(0.1, 0.2, 0.3)));
  EXPECT_TRUE(c.solver.fix_rotation);
  EXPECT_TRUE(c.solver.fix_translation);
  ASSERT_TRUE(c.solver.initial_gyro_bias_radps.has_value());
  EXPECT_TRUE(c.solver.initial_gyro_bias_radps->isApprox(Eigen::Vector3d(0.1, 0.2, 0.3)));
  EXPECT_TRUE(c.solver.fix_gyro_bias);
  ASSERT_TRUE(c.solver.initial_accel_bias_mps2.has_value());
  EXPECT_TRUE(c.solver.initial_accel_bias_mps2->isApprox(Eigen::Vector3d(0.4, 0.5, 0.6)));
  EXPECT_TRUE(c.solver.fix_accel_bias);
  EXPECT_DOUBLE_EQ(c.solver.gravity_norm_mps2, 9.80665);
  EXPECT_TRUE(c.solver.fix_gravity);

  EXPECT_EQ(c.solver.loss, RobustLoss::cauchy);
  EXPECT_DOUBLE_EQ(c.solver.loss_scale, 2.5);
  EXPECT_EQ(c.solver.max_iterations, 42);
  EXPECT_EQ(c.solver.max_relinearisations, 3);
  EXPECT_EQ(c.solver.num_threads, 2);
  EXPECT_DOUBLE_EQ(c.solver.accel_weight_noise_density_mps2_sqrthz, 0.05);
  EXPECT_FALSE(c.solver.joint_refinement);
  EXPECT_DOUBLE_EQ(c.solver.init_window_s, 0.8);

  EXPECT_DOUBLE_EQ(c.observability.weak, 0.02);
  EXPECT_DOUBLE_EQ(c.observability.unobservable, 0.0002);
  EXPECT_DOUBLE_EQ(c.observability.single_axis_snr, 5.0);

  ASSERT_TRUE(c.gates.max_rotation_residual_deg.has_value());
  EXPECT_DOUBLE_EQ(*c.gates.max_rotation_residual_deg, 0.5);
  ASSERT_TRUE(c.gates.max_sigma_rotation_deg.has_value());
  EXPECT_DOUBLE_EQ(*c.gates.max_sigma_rotation_deg, 0.1);
  ASSERT_TRUE(c.gates.max_sigma_time_offset_s.has_value());
  EXPECT_DOUBLE_EQ(*c.gates.max_sigma_time_offset_s, 0.001);
  ASSERT_TRUE(c.gates.max_sigma_translation_m.has_value());
  EXPECT_DOUBLE_EQ(*c.gates.max_sigma_translation_m, 0.01);
  ASSERT_TRUE(c.gates.expect_T_imu_cam.has_value());
  EXPECT_DOUBLE_EQ((*c.gates.expect_T_imu_cam)(0, 1), -1.0);
  EXPECT_DOUBLE_EQ((*c.gates.expect_T_imu_cam)(2, 3), 0.03);
  ASSERT_TRUE(c.gates.expect_time_offset_s.has_value());
  EXPECT_DOUBLE_EQ(*c.gates.expect_time_offset_s, 0.003);
  EXPECT_DOUBLE_EQ(c.gates.tolerance_deg, 0.2);
  EXPECT_DOUBLE_EQ(c.gates.tolerance_m, 0.02);
  EXPECT_DOUBLE_EQ(c.gates.tolerance_s, 0.004);

  ASSERT_EQ(c.exports.size(), 2u);
  EXPECT_EQ(c.exports[0], "kalibr");
  EXPECT_EQ(c.exports[1], "openvins");
  EXPECT_FALSE(c.report);
  EXPECT_FALSE(c.residuals_csv);
  EXPECT_TRUE(c.allow_degenerate);
}

TEST(Config, AbsolutePathKeptAndParentRelativeResolved) {
  const std::string path =
      write_config("cfg_paths", "imu:\n  path: /abs/imu.csv\ntrajectory:\n  path: ../up/traj.tum\n");
  const CalibrateConfig c = load_calibrate_config(path);
  EXPECT_EQ(c.imu_path, "/abs/imu.csv");
  EXPECT_EQ(c.trajectory_path,
            (fs::path(path).parent_path().parent_path() / "up/traj.tum").lexically_normal().string());
}

TEST(Config, UnknownTopLevelKeyNamesFileLineAndKey) {
  const std::string path = write_config("cfg_unknown", "imu:\n  path: imu.csv\n\nestimat: full\n");
  const std::string what = load_error(path);
  EXPECT_NE(what.find(path + ":4"), std::string::npos) << what;
  EXPECT_NE(what.find("estimat"), std::string::npos) << what;
}

TEST(Config, NestedUnknownKeyNamesFileLineAndKey) {
  const std::string path = write_config("cfg_nested", "imu:\n  path: imu.csv\nsolver: {los: huber}\n");
  const std::string what = load_error(path);
  EXPECT_NE(what.find(path + ":3"), std::string::npos) << what;
  EXPECT_NE(what.find("los"), std::string::npos) << what;

  const std::string path2 = write_config("cfg_nested2", "trajectory:\n  path: t.tum\n  colums: {t: 0}\n");
  const std::string what2 = load_error(path2);
  EXPECT_NE(what2.find(path2 + ":3"), std::string::npos) << what2;
  EXPECT_NE(what2.find("colums"), std::string::npos) << what2;
}

TEST(Config, WrongTypeNamesField) {
  const std::string path = write_config("cfg_type", "solver:\n  max_iterations: many\n");
  const std::string what = load_error(path);
  EXPECT_NE(what.find("solver.max_iterations"), std::string::npos) << what;
  EXPECT_NE(what.find(path + ":2"), std::string::npos) << what;

  const std::string path2 = write_config("cfg_type2", "gyro_bias:\n  initial_radps: [1, 2]\n");
  const std::string what2 = load_error(path2);
  EXPECT_NE(what2.find("gyro_bias.initial_radps"), std::string::npos) << what2;
}

// Column indices are whole numbers >= 0. A float used to be cast to int: -.inf was undefined
// behaviour (found by the config fuzzer), 1.5 silently became column 1.
TEST(Config, ColumnIndexMustBeAWholeNumber) {
  for (const char* bad : {"-.inf", "1.5", "-1"}) {
    const std::string path =
        write_config("cfg_col", std::string("imu:\n  columns: {t: 0, gyro: [1, 2, ") + bad + "], accel: [4, 5, 6]}\n");
    const std::string what = load_error(path);
    EXPECT_NE(what.find("imu.columns.gyro"), std::string::npos) << bad << ": " << what;
    EXPECT_NE(what.find(path + ":2"), std::string::npos) << bad << ": " << what;
  }
  const std::string path =
      write_config("cfg_col_q", "trajectory:\n  columns:\n    quaternion_xyzw: [4, 5, 6, 7.0e300]\n");
  const std::string what = load_error(path);
  EXPECT_NE(what.find("trajectory.columns.quaternion_xyzw"), std::string::npos) << what;
}

TEST(Config, NegativeSingleAxisSnrNamesFileLineAndField) {
  const std::string path = write_config("cfg_snr", "observability:\n  single_axis_snr_below: -1\n");
  const std::string what = load_error(path);
  EXPECT_NE(what.find("observability.single_axis_snr_below"), std::string::npos) << what;
  EXPECT_NE(what.find(path + ":2"), std::string::npos) << what;
}

// solver.step2_interval_s: auto (the default), 0 (consecutive poses) or a length in seconds.
TEST(Config, Step2IntervalAutoSecondsOrError) {
  EXPECT_LT(CalibrateConfig{}.solver.step2_interval_s, 0.0);  // default: chosen from the data
  EXPECT_DOUBLE_EQ(
      load_calibrate_config(write_config("cfg_s2_num", "solver:\n  step2_interval_s: 0.25\n")).solver.step2_interval_s,
      0.25);
  EXPECT_DOUBLE_EQ(
      load_calibrate_config(write_config("cfg_s2_zero", "solver:\n  step2_interval_s: 0\n")).solver.step2_interval_s,
      0.0);
  EXPECT_LT(
      load_calibrate_config(write_config("cfg_s2_auto", "solver:\n  step2_interval_s: auto\n")).solver.step2_interval_s,
      0.0);
  for (const char* bad : {"-0.1", "soon", ".nan"}) {
    const std::string path = write_config("cfg_s2_bad", std::string("solver:\n  step2_interval_s: ") + bad + "\n");
    const std::string what = load_error(path);
    EXPECT_NE(what.find("solver.step2_interval_s"), std::string::npos) << bad << ": " << what;
    EXPECT_NE(what.find(path + ":2"), std::string::npos) << what;
  }
}

TEST(Config, BadEnumValueNamesFieldAndValue) {
  const std::string path = write_config("cfg_enum", "estimate: everything\n");
  const std::string what = load_error(path);
  EXPECT_NE(what.find("estimate"), std::string::npos) << what;
  EXPECT_NE(what.find("everything"), std::string::npos) << what;
  EXPECT_NE(what.find(path + ":1"), std::string::npos) << what;

  const std::string path2 = write_config("cfg_enum2", "imu:\n  format: rosbag\n");
  const std::string what2 = load_error(path2);
  EXPECT_NE(what2.find("imu.format"), std::string::npos) << what2;
  EXPECT_NE(what2.find("rosbag"), std::string::npos) << what2;
  EXPECT_NE(what2.find(path2 + ":2"), std::string::npos) << what2;

  const std::string path3 = write_config("cfg_enum3", "solver: {loss: l1}\n");
  const std::string what3 = load_error(path3);
  EXPECT_NE(what3.find("solver.loss"), std::string::npos) << what3;
}

TEST(Config, InvalidYamlNamesLine) {
  const std::string path = write_config("cfg_yaml", "imu:\n  path: [unclosed\n");
  const std::string what = load_error(path);
  EXPECT_NE(what.find(path + ":"), std::string::npos) << what;
}

TEST(Config, ValidateReportsAllMissingSettingsTogether) {
  CalibrateConfig c;
  c.source = "my.yaml";
  try {
    validate_calibrate_config(c);
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("imu.path"), std::string::npos) << what;
    EXPECT_NE(what.find("trajectory.path"), std::string::npos) << what;
    EXPECT_NE(what.find("output"), std::string::npos) << what;
  }
  c.imu_path = "a.csv";
  c.trajectory_path = "b.tum";
  EXPECT_NO_THROW(validate_calibrate_config(c, false));
  try {
    validate_calibrate_config(c, true);
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.find("imu.path"), std::string::npos) << what;
    EXPECT_NE(what.find("--output-dir"), std::string::npos) << what;
  }
}

// A split IMU (imu.gyro / imu.accel) with its own layout per file, and the per-part pose
// conventions; the phone example configs load and name files that exist when ../shared does.
TEST(Config, SplitImuAndPosePartsApplied) {
  const std::string path = write_config("cfg_split",
                                        "imu:\n"
                                        "  gyro: {path: g.txt, delimiter: space, time_unit: us, unit: degps,\n"
                                        "         columns: {t: 1, xyz: [2, 3, 4]}}\n"
                                        "  accel: {path: a.csv, delimiter: ',', unit: g}\n"
                                        "trajectory:\n"
                                        "  path: p.txt\n"
                                        "  format: generic\n"
                                        "  columns: {quaternion_wxyz: [4, 5, 6, 7]}\n"
                                        "  rotation: R_cam_world\n"
                                        "  position: camera_centre\n");
  const CalibrateConfig c = load_calibrate_config(path);
  const std::string dir = fs::path(path).parent_path().string();
  EXPECT_EQ(c.gyro_path, dir + "/g.txt");
  EXPECT_EQ(c.accel_path, dir + "/a.csv");
  EXPECT_TRUE(c.imu_path.empty());
  EXPECT_EQ(c.imu_format.gyro_stream.delimiter, ' ');
  EXPECT_EQ(c.imu_format.gyro_stream.time_unit, TimeUnit::us);
  EXPECT_EQ(c.imu_format.gyro_stream.col_t, 1);
  EXPECT_EQ(c.imu_format.gyro_stream.col_xyz[2], 4);
  EXPECT_EQ(c.imu_format.accel_stream.delimiter, ',');
  EXPECT_EQ(c.imu_format.accel_stream.time_unit, TimeUnit::ns);  // the default
  EXPECT_EQ(c.imu_format.gyro_unit, GyroUnit::degps);
  EXPECT_EQ(c.imu_format.accel_unit, AccelUnit::g);
  // quaternion_wxyz lists w first; col_q stays x, y, z, w.
  EXPECT_EQ(c.trajectory_format.col_q[0], 5);
  EXPECT_EQ(c.trajectory_format.col_q[3], 4);
  EXPECT_EQ(c.trajectory_format.rotation, PoseRotation::R_cam_world);
  EXPECT_EQ(c.trajectory_format.position, PosePosition::p_world_cam);
  EXPECT_NO_THROW(validate_calibrate_config(c, false));

  // One file and two files together, or half a split, are errors naming the keys.
  CalibrateConfig both = c;
  both.imu_path = "imu.csv";
  try {
    validate_calibrate_config(both, false);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("not both"), std::string::npos) << e.what();
  }
  CalibrateConfig half = c;
  half.accel_path.clear();
  try {
    validate_calibrate_config(half, false);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("imu.accel.path (--accel)"), std::string::npos) << e.what();
  }
  const std::string bad = write_config("cfg_split_bad", "trajectory:\n  position: centroid\n");
  const std::string what = load_error(bad);
  EXPECT_NE(what.find(bad + ":2"), std::string::npos) << what;
  EXPECT_NE(what.find("trajectory.position"), std::string::npos) << what;
  EXPECT_NE(what.find("camera_centre"), std::string::npos) << what;
  const std::string twice = write_config(
      "cfg_q_twice", "trajectory:\n  columns: {quaternion_xyzw: [1, 2, 3, 4], quaternion_wxyz: [4, 1, 2, 3]}\n");
  EXPECT_NE(load_error(twice).find("once"), std::string::npos);

  for (const char* example : {"phone_D1.yaml", "phone_D5.yaml"}) {
    const CalibrateConfig p = load_calibrate_config(test::source_dir() + "/configs/examples/" + example);
    EXPECT_FALSE(p.gyro_path.empty()) << example;
    EXPECT_TRUE(p.solver.free_scale) << example;
    EXPECT_EQ(p.trajectory_format.rotation, PoseRotation::R_cam_world) << example;
    EXPECT_EQ(p.trajectory_format.position, PosePosition::p_world_cam) << example;
  }
}

// A command-line --imu overrides the config's imu.path: the error names the override's file.
TEST(Config, CliOverrideOfConfigPath) {
  const std::string dir = test::make_temp_dir("cfg_cli");
  const std::string missing = dir + "/no_such_imu.csv";
  const std::string out = dir + "/out";
  const std::string err = dir + "/stderr.txt";
  const int code = test::run_command(test::sh_quote(test::camimu_binary()) + " calibrate --config " +
                                         test::sh_quote(test::data_dir() + "/calibrate.yaml") + " --imu " +
                                         test::sh_quote(missing) + " -o " + test::sh_quote(out),
                                     "/dev/null", err);
  const std::string text = test::read_text(err);
  EXPECT_EQ(code, 2) << text;
  EXPECT_NE(text.find(missing), std::string::npos) << text;
  EXPECT_EQ(text.find("imu0.csv"), std::string::npos) << text;  // not the config's own imu path
  EXPECT_FALSE(fs::exists(out));
}

// time_offset.drift is parsed once into DriftMode; a bad value names its line.
TEST(Config, ClockDriftModeIsParsedOnceAndNamesItsLine) {
  const std::string ok =
      write_config("drift_mode", "imu: {path: i.csv}\ntrajectory: {path: t.tum}\ntime_offset:\n  drift: estimate\n");
  EXPECT_EQ(load_calibrate_config(ok).clock_drift, DriftMode::estimate);
  EXPECT_EQ(CalibrateConfig{}.clock_drift, DriftMode::automatic);
  const std::string path = write_config(
      "drift_mode_bad", "imu: {path: i.csv}\ntrajectory: {path: t.tum}\ntime_offset:\n  drift: sometimes\n");
  const std::string what = load_error(path);
  EXPECT_NE(what.find(path + ":4"), std::string::npos) << what;
  EXPECT_NE(what.find("expected auto, estimate or fixed; got 'sometimes'"), std::string::npos) << what;
  for (const DriftMode m : {DriftMode::automatic, DriftMode::estimate, DriftMode::fixed})
    EXPECT_EQ(parse_drift_mode(drift_mode_name(m)), m);
}

// One row per numeric gate (pipeline/gates.hpp): its YAML key sets exactly its limit, and
// check_gates names it when the value is above the limit or not determined.
TEST(GateOptions, EachRowParsesAndChecksItsOwnGate) {
  CalibrationResult over;  // every bounded value 1 (deg, s, m), above a limit of 0.5
  over.rotation_residuals.after.rms = 1;
  over.sigma.rotation_deg = over.sigma.translation_m = Eigen::Vector3d(0.1, 1, 0.2);
  over.sigma.time_offset_s = 1;
  const CalibrationResult undetermined;
  EXPECT_EQ(gate_flag(kGateOptions[1]), "--max-sigma-rotation-deg");
  for (const GateOption& o : kGateOptions) {
    SCOPED_TRACE(o.key);
    const CalibrateConfig c =
        load_calibrate_config(write_config("gate_option", std::string("gates: {") + o.key + ": 0.5}\n"));
    for (const GateOption& other : kGateOptions) EXPECT_EQ((c.gates.*other.limit).has_value(), &other == &o);
    const std::vector<std::string> failed = check_gates(over, c.gates);
    ASSERT_EQ(failed.size(), 1u);
    EXPECT_EQ(failed[0].rfind(std::string("gate ") + o.label + " failed: 1 " + o.unit + " > 0.5 " + o.unit, 0), 0u)
        << failed[0];
    const std::vector<std::string> none = check_gates(undetermined, c.gates);
    if (*o.undetermined) {
      EXPECT_EQ(none, std::vector<std::string>{std::string("gate ") + o.key + " failed: " + o.undetermined});
    }
  }
}

}  // namespace
}  // namespace camimu
