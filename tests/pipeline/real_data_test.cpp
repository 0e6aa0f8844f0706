// Real data: the bundled EuRoC V1_01 sample (always), and the ../shared EuRoC sequences (skipped
// when absent). Expected extrinsic: EuRoC cam0 T_BS; expected offset 0 (hardware-synchronised).
// Tolerances are the project's accuracy targets per trajectory source (ground truth < VIO < noisy
// VIO); the measured numbers are printed by every test.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <set>

#include "camimu/core/errors.hpp"
#include "camimu/core/parallel.hpp"
#include "camimu/io/imu_csv.hpp"
#include "camimu/io/trajectory_reader.hpp"
#include "camimu/lie/so3.hpp"
#include "camimu/pipeline/calibrate.hpp"
#include "support/paths.hpp"
#include "support/sim_helpers.hpp"

namespace camimu {
namespace {

namespace fs = std::filesystem;

struct Measured {
  double rot_deg = 0, offset_ms = 0, trans_mm = NAN;
};

Measured measure(const std::string& name, const CalibrationResult& r) {
  Measured m;
  m.rot_deg = test::rotation_error_deg(test::euroc_R_imu_cam0(), r.q_imu_cam);
  m.offset_ms = r.time_offset_s * 1e3;
  if (r.p_imu_cam_m) m.trans_mm = (*r.p_imu_cam_m - test::euroc_p_imu_cam0_m()).norm() * 1e3;
  std::cout << "[" << name << "] status " << status_name(r.status) << ", rot err " << m.rot_deg << " deg, offset "
            << m.offset_ms << " ms, trans err " << m.trans_mm << " mm, scale " << r.scale << std::endl;
  ::testing::Test::RecordProperty("rot_err_deg", std::to_string(m.rot_deg));
  ::testing::Test::RecordProperty("offset_ms", std::to_string(m.offset_ms));
  ::testing::Test::RecordProperty("trans_err_mm", std::to_string(m.trans_mm));
  return m;
}

// Every estimated parameter must be judged "observable" on well-excited data. Parameters the run
// does not estimate carry the verdict "fixed" (scale with a metric trajectory) or "not_estimated";
// those are not judgements of the motion, so they are allowed, but the core parameters must be
// present and observable. A parameter whose note names `weak_cause` may be weak instead.
void expect_all_observable(const CalibrationResult& r, const char* weak_cause = nullptr) {
  ASSERT_TRUE(r.observability.analysed);
  ASSERT_FALSE(r.observability.parameters.empty());
  std::set<std::string> observable;
  for (const auto& p : r.observability.parameters) {
    std::cout << "  observability " << p.name << ": " << verdict_name(p.verdict) << " (score " << p.score << ")"
              << std::endl;
    if (p.verdict == Verdict::fixed || p.verdict == Verdict::not_estimated) continue;
    if (weak_cause && p.verdict == Verdict::weak && p.note.find(weak_cause) != std::string::npos) continue;
    EXPECT_EQ(p.verdict, Verdict::observable) << p.name << " " << p.note;
    if (p.verdict == Verdict::observable) observable.insert(p.name);
  }
  for (const char* name : {"rotation.x", "rotation.y", "rotation.z", "time_offset_s", "gyro_bias.x", "translation_m.x",
                           "translation_m.y", "translation_m.z", "accel_bias_mps2.x"})
    EXPECT_TRUE(observable.count(name) || weak_cause) << name << " not judged observable";
  // Hand-held flight is far from the single-axis symmetry (analysis/single_axis.hpp; it fires
  // below 3). Measured on the 7 EuRoC trajectories: off-axis rate 145-520 times the gyro noise
  // (cross-axis acceleration, computed with the threshold raised, 27-92); 10 leaves room.
  if (r.observability.single_axis_analysed) {
    EXPECT_GT(r.observability.off_axis_rate_snr, 10.0);
    EXPECT_FALSE(r.observability.cross_axis_accel_snr.has_value());  // a second axis: not needed
  }
}

// Default options, as `camimu calibrate --imu ... --trajectory ...` would use them.
CalibrateConfig shared_config(const std::string& seq, const std::string& file) {
  CalibrateConfig c;
  const fs::path dir = fs::path(test::shared_euroc_dir()) / seq;
  c.imu_path = (dir / "mav0" / "imu0" / "data.csv").string();
  c.trajectory_path = (dir / file).string();
  return c;
}

#define SKIP_WITHOUT_SHARED()                                                            \
  do {                                                                                   \
    if (test::shared_euroc_dir().empty()) GTEST_SKIP() << "../shared EuRoC data absent"; \
  } while (0)

// Every test on ../shared skips itself when the data is absent, and a skipped test passes in ctest:
// a clone placed where ../shared does not resolve passed `make test` while skipping 50 of them
// (session 22). Under CI (.ci/run sets CI=true) their absence is a failure, named here once.
TEST(RealData, SharedDataPresentUnderCi) {
  const char* ci = std::getenv("CI");
  const bool under_ci = ci && std::string(ci) == "true";
  const std::string euroc = test::shared_euroc_dir();
  if (!under_ci && euroc.empty()) GTEST_SKIP() << "../shared data absent (not under CI)";
  ASSERT_FALSE(euroc.empty()) << "CI=true but ../shared/data/euroc is absent next to " << test::source_dir()
                              << " (or set CAMIMU_SHARED_DATA): every shared-data test would skip";
  const fs::path root = fs::path(euroc).parent_path();
  for (const char* sub : {"euroc/MH_01_easy", "tumvi/room1", "tumvi/room2", "phone", "cases.json"})
    EXPECT_TRUE(fs::exists(root / sub)) << (root / sub).string() << " is missing";
}

// --- bundled sample ---------------------------------------------------------------------------

TEST(RealData, BundledSample) {
  // On a job's worker pool, as `camimu calibrate` runs it (pipeline/run_job.cpp): under make tsan
  // this is the whole calibration on the pool (the length check and finalise share its worker).
  WorkerPool workers(1);
  const WorkerPool::Use use(&workers);
  const CalibrationResult r = calibrate(load_calibrate_config("data/calibrate.yaml"));
  const Measured m = measure("bundled V1_01 sample (OpenVINS, 50 s)", r);
  EXPECT_EQ(r.status, Status::ok);
  EXPECT_LE(m.rot_deg, 0.1);
  EXPECT_LE(std::abs(m.offset_ms), 2.0);
  ASSERT_TRUE(r.p_imu_cam_m.has_value());
  EXPECT_LE(m.trans_mm, 15.0);
  EXPECT_EQ(r.clock_offset_s, 0.0);
  EXPECT_FALSE(r.imu.sha256.empty());
  expect_all_observable(r);
  // A calibrated IMU whose accelerometer scale this motion does not determine: held at 1 and
  // said in the note only (it reads gravity at its size), no warning for a newcomer.
  EXPECT_NE(r.imu_intrinsics.note.find("held at 1"), std::string::npos) << r.imu_intrinsics.note;
  for (const std::string& w : r.warnings) EXPECT_EQ(w.find("imu_intrinsics"), std::string::npos) << w;
}

// --- ../shared EuRoC ----------------------------------------------------------------------------

TEST(RealDataShared, MH01GroundTruth) {
  SKIP_WITHOUT_SHARED();
  const CalibrationResult r = calibrate(shared_config("MH_01_easy", "cam0_groundtruth.tum"));
  const Measured m = measure("MH_01_easy cam0_groundtruth", r);
  EXPECT_EQ(r.status, Status::ok);
  EXPECT_LE(m.rot_deg, 0.01);
  EXPECT_LE(std::abs(m.offset_ms), 0.2);
  ASSERT_TRUE(r.p_imu_cam_m.has_value());
  EXPECT_LE(m.trans_mm, 3.0);
  expect_all_observable(r);
}

TEST(RealDataShared, MH01VioStereo) {
  SKIP_WITHOUT_SHARED();
  const CalibrationResult r = calibrate(shared_config("MH_01_easy", "cam0_vio_stereo.tum"));
  const Measured m = measure("MH_01_easy cam0_vio_stereo", r);
  EXPECT_EQ(r.status, Status::ok);
  EXPECT_LE(m.rot_deg, 0.2);
  EXPECT_LE(std::abs(m.offset_ms), 2.0);
  // The VIO's lever arm moves with the row length (-12.6 mm in x at 0.05 s, -39 mm at 0.1 s), which
  // no single solve's sigma shows (6.9 sigma before the length check): the check's spread must
  // cover the 14 mm error within 3 sigma (measured 1.7).
  ASSERT_TRUE(r.p_imu_cam_m && r.sigma.translation_m);
  EXPECT_FALSE(r.step2.neighbours.empty());
  EXPECT_GT(r.step2.length_sensitivity_m.maxCoeff(), 0.0);
  EXPECT_TRUE(test::within_sigma(*r.p_imu_cam_m - test::euroc_p_imu_cam0_m(), *r.sigma.translation_m, 3.0))
      << (*r.p_imu_cam_m - test::euroc_p_imu_cam0_m()).transpose() << " sigma " << r.sigma.translation_m->transpose();
}

TEST(RealDataShared, V101VioOpenvins) {
  SKIP_WITHOUT_SHARED();
  const CalibrationResult r = calibrate(shared_config("V1_01_easy", "cam0_vio_openvins.tum"));
  const Measured m = measure("V1_01_easy cam0_vio_openvins", r);
  EXPECT_EQ(r.status, Status::ok);
  EXPECT_LE(m.rot_deg, 0.1);
  EXPECT_LE(std::abs(m.offset_ms), 2.0);
  ASSERT_TRUE(r.p_imu_cam_m.has_value());
  EXPECT_LE(m.trans_mm, 15.0);
  // The VIO poses step the accelerometer's common factor to 1.036 at 5 sigma with a bias beyond
  // its prior, so auto holds it (inseparable) and its cost joins the sigmas: the bias along gravity
  // is then weak (0.32 m/s^2 on x), named as such (calib/step2_intrinsics.cpp).
  expect_all_observable(r, "the accelerometer scale held at 1");
}

TEST(RealDataShared, V102VioEvo) {
  SKIP_WITHOUT_SHARED();
  // cam0_vio_evo.tum repeats 4 timestamps; the trajectory reader keeps the later pose of each
  // exact duplicate with a warning (commit e3d5837), so this row is enabled.
  const CalibrationResult r = calibrate(shared_config("V1_02_medium", "cam0_vio_evo.tum"));
  const Measured m = measure("V1_02_medium cam0_vio_evo", r);
  EXPECT_EQ(r.status, Status::ok);
  EXPECT_LE(m.rot_deg, 0.3);
  EXPECT_LE(std::abs(m.offset_ms), 3.0);
}

// MH_01 ground truth made monocular-like: positions / 2.7 in a rotated, shifted world frame.
// Expected: scale = 2.7 (metric = scale * units), translation as with the metric trajectory.
TEST(RealDataShared, MH01GroundTruthScaledRotatedWorldFreeScale) {
  SKIP_WITHOUT_SHARED();
  CalibrateConfig c = shared_config("MH_01_easy", "cam0_groundtruth.tum");
  c.solver.free_scale = true;
  const ImuSeries imu = read_imu_csv(c.imu_path, c.imu_format);
  Trajectory traj = read_trajectory(c.trajectory_path, c.trajectory_format);
  const double scale = 2.7;
  const Eigen::Quaterniond q_new_old = lie::exp_q(Eigen::Vector3d(0.3, -1.1, 2.4));
  const Eigen::Vector3d p_new_old(4.0, -2.0, 1.5);
  for (auto& p : traj.poses) {
    p.q_world_cam = (q_new_old * p.q_world_cam).normalized();
    p.p_world_cam = (q_new_old * p.p_world_cam + p_new_old) / scale;
  }
  const CalibrationResult r = calibrate_data(imu, traj, c);
  const Measured m = measure("MH_01_easy GT / 2.7, rotated world, free scale", r);
  EXPECT_EQ(r.status, Status::ok);
  EXPECT_NEAR(r.scale, scale, 0.004 * scale);
  ASSERT_TRUE(r.p_imu_cam_m.has_value());
  EXPECT_LE(m.trans_mm, 3.0);
  EXPECT_LE(m.rot_deg, 0.01);  // rotation does not depend on the world frame or the scale
}

// --- other rigs and pose sources (../shared/data, "Added 2026-12-18"; issue 17) ----------------
std::string shared_data_dir() {
  const std::string euroc = test::shared_euroc_dir();
  return euroc.empty() ? "" : fs::path(euroc).parent_path().string();
}

// TUM-VI room N: the raw BMI160 IMU against motion capture of the IMU pose (identity, offset 0).
CalibrationResult tumvi(int room, bool full) {
  CalibrateConfig c;
  const fs::path dir = fs::path(shared_data_dir()) / "tumvi" / ("room" + std::to_string(room));
  c.imu_path = (dir / "imu0.csv").string();
  c.trajectory_path = (dir / "gt_imu.csv").string();
  set_trajectory_format("euroc-csv", c);
  c.estimate_full = full;
  return calibrate(c);
}

// The phone's raw files (two `t[ns] x y z` files; poses t[ns] x y z qw qx qy qz of R_cam_world
// and the camera centre) read through the documented example config, configs/examples/
// phone_<name>.yaml (issue 19), with the files taken from wherever the shared data is.
CalibrateConfig phone(const std::string& name) {
  CalibrateConfig c = load_calibrate_config(test::source_dir() + "/configs/examples/phone_" + name + ".yaml");
  const fs::path dir = fs::path(shared_data_dir()) / "phone" / name;
  c.gyro_path = (dir / fs::path(c.gyro_path).filename()).string();
  c.accel_path = (dir / fs::path(c.accel_path).filename()).string();
  c.trajectory_path = (dir / fs::path(c.trajectory_path).filename()).string();
  c.solver.free_scale = false;  // each test sets the scale mode it checks
  return c;
}

// 120 Hz motion capture was refused by the per-interval rule tuned on 20 Hz poses; the noise-based
// acceptance takes it. Rotation-only at the native rate: room1 0.13 deg, room2 0.50 deg measured
// (the ground truth itself is good to ~0.1 deg; a gyro fit over 120 Hz intervals is biased, 0.27
// deg in SOURCES.md; step-1 rows over 6 poses gave 0.20 deg in an experiment, not yet default).
// The full run, the target, is within 0.2 deg (TumviMocapFull). Offset: measured -0.04 /
// -0.21 ms, target within 1 ms.
TEST(RealDataShared, TumviMocapRotationOnlyAccepted) {
  SKIP_WITHOUT_SHARED();
  for (int room : {1, 2}) {
    const CalibrationResult r = tumvi(room, false);
    const double rot = test::rotation_error_deg(Eigen::Matrix3d::Identity(), r.q_imu_cam);
    std::cout << "[TUM-VI room" << room << " rotation-only] status " << status_name(r.status) << ", rot err " << rot
              << " deg, offset " << r.time_offset_s * 1e3 << " ms, acceptance window " << r.acceptance.window_s
              << " s, excess " << r.acceptance.excess_ratio << std::endl;
    EXPECT_EQ(r.status, Status::ok);
    EXPECT_TRUE(r.acceptance.agree);
    EXPECT_LE(rot, room == 1 ? 0.2 : 0.6);
    EXPECT_LE(std::abs(r.time_offset_s), 1e-3);
  }
}

// Full estimation on 120 Hz mocap (issues 17, 18). At the native rate the doubly differenced
// position noise swamped the accelerometer (26-44 mm, R pulled 0.75-1.7 deg); step 2's rows are
// now chosen from the data (measured: 158 / 108 ms) and give 0.66 / 1.68 mm, 0.080 / 0.119 deg,
// offset -0.02 / -0.04 ms. Targets: lever arm <= 4 mm, rotation <= 0.2 deg, offset within 1 ms.
TEST(RealDataShared, TumviMocapFull) {
  SKIP_WITHOUT_SHARED();
  for (int room : {1, 2}) {
    const CalibrationResult r = tumvi(room, true);
    ASSERT_TRUE(r.p_imu_cam_m.has_value());
    const double rot = test::rotation_error_deg(Eigen::Matrix3d::Identity(), r.q_imu_cam);
    std::cout << "[TUM-VI room" << room << " full] status " << status_name(r.status) << ", |p| "
              << r.p_imu_cam_m->norm() * 1e3 << " mm, rot err " << rot << " deg, offset " << r.time_offset_s * 1e3
              << " ms, step 2 interval " << r.step2.interval_s << " s" << std::endl;
    EXPECT_EQ(r.status, Status::ok);
    EXPECT_TRUE(r.gyro_only.consistent);
    EXPECT_LE(r.p_imu_cam_m->norm(), 0.004);
    EXPECT_LE(rot, 0.2);
    EXPECT_LE(std::abs(r.time_offset_s), 1e-3);
    EXPECT_GT(r.step2.poses_per_interval, 1u);  // 120 Hz: longer rows than one pose step
    ASSERT_TRUE(r.sigma.translation_m.has_value());
    EXPECT_TRUE(test::within_sigma(*r.p_imu_cam_m, *r.sigma.translation_m, 3.0)) << r.sigma.translation_m->transpose();
  }
}

// A phone: 30 Hz SfM poses, 100 Hz IMU. Expected R ~ [[0,-1,0],[-1,0,0],[0,0,-1]] (within ~2 deg
// from independent fits) and offsets +63 / +29.5 ms; the targets are 3 deg and 5 ms.
TEST(RealDataShared, PhoneRotationOnlyAccepted) {
  SKIP_WITHOUT_SHARED();
  const Eigen::Matrix3d R_expected = (Eigen::Matrix3d() << 0, -1, 0, -1, 0, 0, 0, 0, -1).finished();
  for (const auto& [name, offset_s] : {std::pair<std::string, double>{"D1", 0.063}, {"D5", 0.0295}}) {
    CalibrateConfig c = phone(name);
    c.estimate_full = false;
    const CalibrationResult r = calibrate(c);
    const double rot = test::rotation_error_deg(R_expected, r.q_imu_cam);
    std::cout << "[phone " << name << " rotation-only] status " << status_name(r.status) << ", rot err " << rot
              << " deg, offset " << r.time_offset_s * 1e3 << " ms" << std::endl;
    EXPECT_EQ(r.status, Status::ok);
    EXPECT_LE(rot, 3.0);
    EXPECT_NEAR(r.time_offset_s, offset_s, 5e-3);
  }
}

// Free scale on the phones' SfM poses (issues 18, 27): the scale within 2 % of groundtruth.txt and
// within 3 sigma. Their position noise is correlated over frames: the scale's attenuation over
// the row lengths shows 0.055 and 0.034 units per axis against 0.022 and 0.017 from fourth
// differences (calib/step2_interval.cpp), so the rows are 0.43 s instead of 0.3 s. Measured
// -1.24 % at 1.0 sigma (D1) and -0.25 % at 0.26 sigma (D5); with the white estimate's 0.3 s rows
// they were -2.95 % and -2.24 %.
TEST(RealDataShared, PhoneFreeScale) {
  SKIP_WITHOUT_SHARED();
  for (const auto& [name, scale] : {std::pair<std::string, double>{"D1", 0.025718505971}, {"D5", 0.033319427983}}) {
    CalibrateConfig c = phone(name);
    c.solver.free_scale = true;
    const CalibrationResult r = calibrate(c);
    const double rel = r.scale / scale - 1;
    std::cout << "[phone " << name << " free scale] status " << status_name(r.status) << ", scale error " << 100 * rel
              << " %, sigma " << (r.sigma.scale ? 100 * *r.sigma.scale / scale : NAN) << " %, step 2 interval "
              << r.step2.interval_s << " s" << std::endl;
    EXPECT_EQ(r.status, Status::ok);
    EXPECT_LE(std::abs(rel), 0.02);
    EXPECT_GT(r.step2.pose_position_noise_attenuation, r.step2.pose_position_noise);
    ASSERT_TRUE(r.sigma.scale.has_value());
    EXPECT_LE(std::abs(r.scale - scale), 3 * *r.sigma.scale);
    // The accelerometer reads gravity about 4 % low (calib/step2_intrinsics.cpp; median |a| 9.42
    // m/s^2): the held scale's warning says so, since that error passes into the free scale.
    bool warned = false;
    for (const std::string& w : r.warnings)
      warned =
          warned || (w.find("imu_intrinsics") != std::string::npos && w.find("reads gravity") != std::string::npos);
    EXPECT_TRUE(warned) << r.imu_intrinsics.note;
  }
}

// Phone D1 with its positions rewritten as the translation of T_cam_world (t = -R_cam_world c,
// what COLMAP's images.txt holds) and read as the camera centre, free scale: step 2's linear start
// finds the scale negative at every window, free or with |g| fixed (measured -0.0086 to -0.0132),
// and the refusal names the reading that fits (issue 32); following it, --pose-position
// p_cam_world, gives the as-given run's scale and lever arm (to the solver's tolerance: measured
// 2e-8 relative, 2e-8 m).
TEST(RealDataShared, PhoneTranslationOfTcamWorldIsRefusedAndNamed) {
  SKIP_WITHOUT_SHARED();
  CalibrateConfig c = phone("D1");
  c.solver.free_scale = true;
  const ImuSeries imu = read_imu_input(c);
  const Trajectory traj = read_trajectory_input(c);
  const CalibrationResult as_given = calibrate_data(imu, traj, c);
  // The same layout (t[ns] x y z qw qx qy qz, the quaternion R_cam_world) with t_cam_world.
  const fs::path misread = fs::temp_directory_path() / "camimu_phone_D1_t_cam_world.txt";
  {
    std::ofstream out(misread);
    out.precision(17);
    for (const StampedPose& p : traj.poses) {
      const Eigen::Quaterniond q_cam_world = p.q_world_cam.conjugate();
      const Eigen::Vector3d t = -(q_cam_world * p.p_world_cam);
      out << p.t_ns << " " << t.x() << " " << t.y() << " " << t.z() << " " << q_cam_world.w() << " " << q_cam_world.x()
          << " " << q_cam_world.y() << " " << q_cam_world.z() << "\n";
    }
  }
  c.trajectory_path = misread.string();
  try {
    calibrate_data(imu, read_trajectory_input(c), c);
    ADD_FAILURE() << "the misread positions were calibrated";
  } catch (const NegativeScaleError& e) {
    EXPECT_NE(std::string(e.what()).find("trajectory.position: t_cam_world"), std::string::npos) << e.what();
  }
  c.trajectory_format.position = PosePosition::p_cam_world;  // the printed advice
  const CalibrationResult followed = calibrate_data(imu, read_trajectory_input(c), c);
  fs::remove(misread);
  EXPECT_EQ(followed.status, Status::ok);
  EXPECT_NEAR(followed.scale, as_given.scale, 1e-6 * as_given.scale);
  ASSERT_TRUE(followed.p_imu_cam_m && as_given.p_imu_cam_m);
  EXPECT_LT((*followed.p_imu_cam_m - *as_given.p_imu_cam_m).norm(), 1e-6);
}

// The phones' pose stamps shifted by +-20 s (two sensor clocks seconds apart, as on 6 of 13
// held-back phones), with no option set: the whole-overlap search finds the shift, so the total
// offset is the unshifted run's plus the shift within 1 ms (the bound), status ok.
TEST(RealDataShared, PhoneClockShiftedBySecondsIsFound) {
  SKIP_WITHOUT_SHARED();
  for (const std::string name : {"D1", "D5"}) {
    CalibrateConfig c = phone(name);
    c.estimate_full = false;
    const ImuSeries imu = read_imu_input(c);
    const Trajectory trajectory = read_trajectory_input(c);
    const CalibrationResult base = calibrate_data(imu, trajectory, c);
    ASSERT_EQ(base.status, Status::ok);
    for (double shift_s : {20.0, -20.0}) {
      Trajectory shifted = trajectory;
      // t_imu = t_cam + offset: camera stamps moved by -shift need +shift more offset.
      for (auto& p : shifted.poses) p.t_ns -= static_cast<int64_t>(shift_s * 1e9);
      const CalibrationResult r = calibrate_data(imu, shifted, c);
      const double total = r.clock_offset_s + r.time_offset_s, expected = base.time_offset_s + shift_s;
      std::cout << "[phone " << name << " shifted " << shift_s << " s] status " << status_name(r.status) << ", offset "
                << total << " s (expected " << expected << ")" << std::endl;
      EXPECT_EQ(r.status, Status::ok);
      EXPECT_NEAR(total, expected, 1e-3);
      EXPECT_EQ(r.clock_offset_s, shift_s);
    }
  }
}

// The phone's poses with a column map that keeps TUM's x-first order and the default direction:
// that reading is exactly rotation-equivalent to the right one (pipeline/readings.hpp), so the
// gyro test passes, and was calibrated with status ok (scale 0.0038 for 0.0257). The positions
// tell: calibrate now refuses it and names the reading that fits.
TEST(RealDataShared, PhoneColumnMapMisreadingIsRefused) {
  SKIP_WITHOUT_SHARED();
  CalibrateConfig c = phone("D1");
  c.solver.free_scale = true;
  set_trajectory_format("generic", c);
  c.trajectory_format.col_q[0] = 4, c.trajectory_format.col_q[1] = 5, c.trajectory_format.col_q[2] = 6,
  c.trajectory_format.col_q[3] = 7;  // qw qx qy qz read as x y z w
  c.trajectory_format.rotation = PoseRotation::R_world_cam;
  const CalibrationResult r = calibrate(c);
  EXPECT_EQ(r.status, Status::failed);
  bool named = false;
  for (const std::string& w : r.warnings)
    named |= w.find("w-first, R_cam_world, position = camera centre") != std::string::npos;
  EXPECT_TRUE(named);
}

// V2_01's IMU with one of the rpg VIO estimates of the IMU pose.
CalibrateConfig v201_rpg(const std::string& file) {
  CalibrateConfig c;
  const fs::path dir = fs::path(shared_data_dir()) / "euroc" / "V2_01_easy";
  c.imu_path = (dir / "imu0.csv").string();
  c.trajectory_path = (dir / "rpg" / file).string();
  return c;
}

// Real visual-inertial SLAM stamped one frame late: t_imu = t_pose - 50 ms (independent fits
// -47..-53 ms); the target is -50 +- 1 ms.
TEST(RealDataShared, V201VislamOffset) {
  SKIP_WITHOUT_SHARED();
  const CalibrationResult r = calibrate(v201_rpg("laptop_vislam_rp_V2_01.txt"));
  std::cout << "[V2_01 vislam_rp] status " << status_name(r.status) << ", offset " << r.time_offset_s * 1e3 << " ms"
            << std::endl;
  EXPECT_EQ(r.status, Status::ok);
  EXPECT_NEAR(r.time_offset_s, -0.050, 1e-3);
  // The poses are the IMU's (p = 0 up to the estimator's own errors, 1-3 cm): the lever arm
  // error within 3 sigma once the sigmas count the residuals' correlation (measured 84 mm, 2.6).
  ASSERT_TRUE(r.p_imu_cam_m && r.sigma.translation_m);
  EXPECT_TRUE(test::within_sigma(*r.p_imu_cam_m, *r.sigma.translation_m, 3.0))
      << r.p_imu_cam_m->transpose() << " sigma " << r.sigma.translation_m->transpose();
}

// Real VIO of the IMU pose (p = 0 up to the estimator's own errors, 1-3 cm). Its lever arm is
// -12 mm in x with 0.05 s rows and -38 to -44 mm with 0.1 s rows (11 sigma before the length
// check); the check's spread must cover the error within 3 sigma. Measured: with 0.1 s rows
// chosen, 1.9 sigma; since the glitch check also judges poses next to dropped frames (two more
// poses of the estimator's failure at 108-109 s left out) the 0.05 s rows are chosen, with one
// neighbour (0.1 s): -12 mm, 0.35 sigma.
TEST(RealDataShared, V201VioStereoLeverArmWithinItsSigma) {
  SKIP_WITHOUT_SHARED();
  const CalibrationResult r = calibrate(v201_rpg("laptop_vio_stereo_V2_01.txt"));
  EXPECT_EQ(r.status, Status::ok);
  ASSERT_TRUE(r.p_imu_cam_m && r.sigma.translation_m);
  std::cout << "[V2_01 vio_stereo] lever arm " << r.p_imu_cam_m->transpose() * 1e3 << " mm, sigma "
            << r.sigma.translation_m->transpose() * 1e3 << " mm, length sensitivity "
            << r.step2.length_sensitivity_m.transpose() * 1e3 << " mm" << std::endl;
  // The length check re-solves at every candidate length next to the chosen one.
  const std::vector<IntervalCandidate>& lengths = r.step2.candidates;
  size_t at = lengths.size();
  for (size_t k = 0; k < lengths.size(); ++k)
    if (lengths[k].poses_per_interval == r.step2.poses_per_interval) at = k;
  ASSERT_LT(at, lengths.size());
  const size_t adjacent = (at > 0 ? 1u : 0u) + (at + 1 < lengths.size() ? 1u : 0u);
  ASSERT_GE(adjacent, 1u);
  EXPECT_EQ(r.step2.neighbours.size(), adjacent);
  EXPECT_TRUE(test::within_sigma(*r.p_imu_cam_m, *r.sigma.translation_m, 3.0))
      << r.p_imu_cam_m->transpose() << " sigma " << r.sigma.translation_m->transpose();
}

}  // namespace
}  // namespace camimu
