// Tests of read_trajectory: TUM, EuRoC CSV and generic layouts, time units, T_cam_world inversion,
// quaternion normalisation / sign continuity, bad input with exact file:line and field, and the
// real EuRoC sample trajectories.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>

#include "camimu/core/errors.hpp"
#include "camimu/core/log.hpp"
#include "camimu/io/trajectory_reader.hpp"
#include "support/paths.hpp"
#include "support/sim_helpers.hpp"

namespace camimu {
namespace {

class TrajectoryReaderTest : public ::testing::Test {
 protected:
  void SetUp() override { log::set_level(log::Level::quiet); }
  void TearDown() override { log::set_level(log::Level::warn); }
  std::string write(const std::string& name, const std::string& content) {
    if (dir_.empty()) dir_ = test::make_temp_dir("io_traj");
    const std::string path = dir_ + "/" + name;
    std::ofstream(path, std::ios::binary) << content;
    return path;
  }
  InputError read_error(const std::string& path, const TrajectoryFormat& format = {}) {
    try {
      read_trajectory(path, format);
    } catch (const InputError& e) {
      return e;
    }
    ADD_FAILURE() << "expected InputError for " << path;
    return InputError("none");
  }
  std::string dir_;
};

using test::contains;

TrajectoryFormat euroc_csv() {
  TrajectoryFormat f;
  f.kind = TrajectoryFormat::Kind::euroc_csv;
  return f;
}

const char* kTum =
    "# timestamp[s] tx ty tz qx qy qz qw\n"
    "1403636580.863555670 4.665021177 -1.847214688 0.781206721 -0.691214847 -0.474366763 0.307419946 0.450212379\n"
    "1403636580.913555622 4.662952210 -1.845372866 0.820757957 -0.687903754 -0.471703492 0.305758425 0.459125284\n";

TEST_F(TrajectoryReaderTest, ReadsTum) {
  const std::string path = write("traj.tum", kTum);
  const Trajectory t = read_trajectory(path, TrajectoryFormat{});
  EXPECT_EQ(t.path, path);
  ASSERT_EQ(t.poses.size(), 2u);
  EXPECT_EQ(t.poses[0].t_ns, 1403636580863555670);
  EXPECT_EQ(t.poses[1].t_ns, 1403636580913555622);
  EXPECT_DOUBLE_EQ(t.poses[0].p_world_cam.x(), 4.665021177);
  EXPECT_DOUBLE_EQ(t.poses[0].p_world_cam.y(), -1.847214688);
  EXPECT_DOUBLE_EQ(t.poses[0].p_world_cam.z(), 0.781206721);
  const Eigen::Quaterniond q = t.poses[0].q_world_cam;
  EXPECT_NEAR(q.norm(), 1.0, 1e-15);
  // The file's quaternion is unit to ~1e-9, so normalising changes it only at that level.
  EXPECT_NEAR(q.x(), -0.691214847, 1e-8);
  EXPECT_NEAR(q.y(), -0.474366763, 1e-8);
  EXPECT_NEAR(q.z(), 0.307419946, 1e-8);
  EXPECT_NEAR(q.w(), 0.450212379, 1e-8);
  EXPECT_TRUE(t.warnings.empty());
}

TEST_F(TrajectoryReaderTest, TumAcceptsBomCrlfTabsBlanksAndScientific) {
  const Trajectory t = read_trajectory(write("messy.tum",
                                             "\xEF\xBB\xBF# header\r\n"
                                             "\r\n"
                                             " 1.5\t1e0  2 3   0 0 0 1 \r\n"
                                             "# mid comment\r\n"
                                             "1.6E0 1 2 3 0 0 0 1"),
                                       TrajectoryFormat{});
  ASSERT_EQ(t.poses.size(), 2u);
  EXPECT_EQ(t.poses[0].t_ns, 1500000000);
  EXPECT_EQ(t.poses[1].t_ns, 1600000000);
  EXPECT_DOUBLE_EQ(t.poses[0].p_world_cam.x(), 1.0);
}

TEST_F(TrajectoryReaderTest, ReadsEurocCsvWxyzWithExtraColumns) {
  const std::string path = write("gt.csv",
                                 "#time(ns),px,py,pz,qw,qx,qy,qz,vx,vy,vz,bwx,bwy,bwz,bax,bay,baz\n"
                                 "1403715273262142976,0.878895,2.1834,0.948427,0.5,0.5,-0.5,0.5,0.00157587,0.00179383,"
                                 "-0.00231615,-0.00224703,0.0215352,0.0770299,-0.0180115,0.0659796,0.0309774,\n"
                                 "1403715273312143104,0.878973,2.18348,0.948329,1,0,0,0\n");
  const Trajectory t = read_trajectory(path, euroc_csv());
  ASSERT_EQ(t.poses.size(), 2u);
  EXPECT_EQ(t.poses[0].t_ns, 1403715273262142976);
  EXPECT_DOUBLE_EQ(t.poses[0].p_world_cam.z(), 0.948427);
  EXPECT_DOUBLE_EQ(t.poses[0].q_world_cam.w(), 0.5);
  EXPECT_DOUBLE_EQ(t.poses[0].q_world_cam.x(), 0.5);
  EXPECT_DOUBLE_EQ(t.poses[0].q_world_cam.y(), -0.5);
  EXPECT_DOUBLE_EQ(t.poses[0].q_world_cam.z(), 0.5);
  EXPECT_DOUBLE_EQ(t.poses[1].q_world_cam.w(), 1.0);
}

TEST_F(TrajectoryReaderTest, GenericCommaWxyzMilliseconds) {
  TrajectoryFormat f;
  f.kind = TrajectoryFormat::Kind::generic;
  f.delimiter = ',';
  f.col_t = 0;
  f.col_q[0] = 2, f.col_q[1] = 3, f.col_q[2] = 4, f.col_q[3] = 1;  // file: t, qw, qx, qy, qz, x, y, z
  f.col_p[0] = 5, f.col_p[1] = 6, f.col_p[2] = 7;
  f.time_unit = TimeUnit::ms;
  const Trajectory t = read_trajectory(write("gen.csv",
                                             "t_ms,qw,qx,qy,qz,x,y,z\n"
                                             "100.25,0,0,0,1,7,8,9\n"
                                             "150.25,0,1,0,0,7,8,9\n"),
                                       f);
  ASSERT_EQ(t.poses.size(), 2u);
  EXPECT_EQ(t.poses[0].t_ns, 100250000);
  EXPECT_EQ(t.poses[1].t_ns, 150250000);
  EXPECT_DOUBLE_EQ(t.poses[0].q_world_cam.z(), 1.0);
  EXPECT_DOUBLE_EQ(t.poses[0].q_world_cam.w(), 0.0);
  EXPECT_DOUBLE_EQ(t.poses[1].q_world_cam.x(), 1.0);
  EXPECT_EQ(t.poses[0].p_world_cam, Eigen::Vector3d(7, 8, 9));
}

TEST_F(TrajectoryReaderTest, GenericWhitespaceMicrosecondsAndNanoseconds) {
  TrajectoryFormat f;
  f.kind = TrajectoryFormat::Kind::generic;
  f.time_unit = TimeUnit::us;
  Trajectory t = read_trajectory(write("us.txt", "1000000 0 0 0 0 0 0 1\n1050000.5 0 0 0 0 0 0 1\n"), f);
  EXPECT_EQ(t.poses[0].t_ns, 1000000000);
  EXPECT_EQ(t.poses[1].t_ns, 1050000500);
  f.time_unit = TimeUnit::ns;
  t = read_trajectory(write("ns.txt", "1403636580863555670 0 0 0 0 0 0 1\n1403636580913555622 0 0 0 0 0 0 1\n"), f);
  EXPECT_EQ(t.poses[1].t_ns, 1403636580913555622);
}

TEST_F(TrajectoryReaderTest, InvertsTCamWorld) {
  // T_world_cam: rotation 90 deg about z, camera at (1, 2, 3).
  const Eigen::Quaterniond q_wc(Eigen::AngleAxisd(3.14159265358979323846 / 2, Eigen::Vector3d::UnitZ()));
  const Eigen::Vector3d p_wc(1, 2, 3);
  const Eigen::Quaterniond q_cw = q_wc.conjugate();
  const Eigen::Vector3d p_cw = -(q_cw * p_wc);
  char line[256];
  std::snprintf(line, sizeof line, "1.0 %.17g %.17g %.17g %.17g %.17g %.17g %.17g\n", p_cw.x(), p_cw.y(), p_cw.z(),
                q_cw.x(), q_cw.y(), q_cw.z(), q_cw.w());
  TrajectoryFormat f;
  f.rotation = PoseRotation::R_cam_world;
  f.position = PosePosition::p_cam_world;
  const Trajectory t = read_trajectory(write("tcw.tum", line), f);
  ASSERT_EQ(t.poses.size(), 1u);
  EXPECT_NEAR(t.poses[0].p_world_cam.x(), 1.0, 1e-12);
  EXPECT_NEAR(t.poses[0].p_world_cam.y(), 2.0, 1e-12);
  EXPECT_NEAR(t.poses[0].p_world_cam.z(), 3.0, 1e-12);
  EXPECT_NEAR(std::abs(t.poses[0].q_world_cam.dot(q_wc)), 1.0, 1e-12);
  // A camera-frame point lands where T_world_cam says.
  const Eigen::Vector3d p_cam(0.5, -1, 2);
  EXPECT_TRUE((t.poses[0].q_world_cam * p_cam + t.poses[0].p_world_cam).isApprox(q_wc * p_cam + p_wc, 1e-12));
}

// The SfM convention of the phone recordings: the quaternion is R_cam_world, the position the
// camera centre in the world (formats.hpp). Only the rotation is inverted.
TEST_F(TrajectoryReaderTest, RotationCamWorldWithCameraCentre) {
  const Eigen::Quaterniond q_wc(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()));
  const Eigen::Vector3d centre(1, -2, 0.5);
  const Eigen::Quaterniond q_cw = q_wc.conjugate();
  char line[256];  // t[ns] x y z qw qx qy qz, as phone/D1/poses.txt
  std::snprintf(line, sizeof line, "1218946934000 %.17g %.17g %.17g %.17g %.17g %.17g %.17g\n", centre.x(), centre.y(),
                centre.z(), q_cw.w(), q_cw.x(), q_cw.y(), q_cw.z());
  TrajectoryFormat f;
  f.kind = TrajectoryFormat::Kind::generic;
  f.time_unit = TimeUnit::ns;
  f.col_q[0] = 5, f.col_q[1] = 6, f.col_q[2] = 7, f.col_q[3] = 4;
  f.rotation = PoseRotation::R_cam_world;
  f.position = PosePosition::p_world_cam;
  const Trajectory t = read_trajectory(write("sfm.txt", line), f);
  ASSERT_EQ(t.poses.size(), 1u);
  EXPECT_EQ(t.poses[0].t_ns, 1218946934000LL);
  EXPECT_TRUE(t.poses[0].p_world_cam.isApprox(centre, 1e-15));
  EXPECT_NEAR(std::abs(t.poses[0].q_world_cam.dot(q_wc)), 1.0, 1e-15);
  // Read as a whole T_cam_world instead, the centre is taken for a translation: a different
  // position (this is the silent misreading the per-part setting avoids).
  f.position = PosePosition::p_cam_world;
  const Trajectory wrong = read_trajectory(write("sfm2.txt", line), f);
  EXPECT_GT((wrong.poses[0].p_world_cam - centre).norm(), 0.5);
}

TEST_F(TrajectoryReaderTest, QuaternionSignIsMadeContinuous) {
  const Trajectory t = read_trajectory(write("sign.tum",
                                             "1 0 0 0 0 0 0.1 0.995\n"
                                             "2 0 0 0 0 0 -0.1 -0.995\n"
                                             "3 0 0 0 0 0 0.12 0.993\n"),
                                       TrajectoryFormat{});
  ASSERT_EQ(t.poses.size(), 3u);
  EXPECT_GT(t.poses[1].q_world_cam.w(), 0.0);
  EXPECT_GT(t.poses[1].q_world_cam.z(), 0.0);
  EXPECT_GT(t.poses[2].q_world_cam.w(), 0.0);
}

TEST_F(TrajectoryReaderTest, QuaternionNormTolerances) {
  // 1.0005: silent; 1.05 and 0.96: normalised with one summary warning.
  const Trajectory t = read_trajectory(write("norm.tum",
                                             "1 0 0 0 0 0 0 1.0005\n"
                                             "2 0 0 0 0 0 0 1.05\n"
                                             "3 0 0 0 0 0 0 0.96\n"
                                             "4 0 0 0 0 0 0 1\n"),
                                       TrajectoryFormat{});
  ASSERT_EQ(t.poses.size(), 4u);
  for (const StampedPose& p : t.poses) EXPECT_NEAR(p.q_world_cam.norm(), 1.0, 1e-15);
  ASSERT_EQ(t.warnings.size(), 1u);
  EXPECT_TRUE(contains(t.warnings[0], "2 quaternion(s)")) << t.warnings[0];
  EXPECT_TRUE(contains(t.warnings[0], "line 2")) << t.warnings[0];

  const Trajectory silent = read_trajectory(write("norm_ok.tum", "1 0 0 0 0 0 0 1.0009\n"), TrajectoryFormat{});
  EXPECT_TRUE(silent.warnings.empty());
}

TEST_F(TrajectoryReaderTest, QuaternionNormTooFarIsAnError) {
  const std::string path = write("badnorm.tum", "1 0 0 0 0 0 0 1\n2 0 0 0 0.5 0 0 1.2\n");
  const InputError e = read_error(path);
  EXPECT_EQ(e.path(), path);
  EXPECT_EQ(e.line(), 2u);
  EXPECT_EQ(e.field(), "quaternion");
  EXPECT_TRUE(contains(e.message(), "too far from 1")) << e.message();
}

TEST_F(TrajectoryReaderTest, ZeroQuaternionIsAnError) {
  const InputError e = read_error(write("zero.tum", "# h\n1 0 0 0 0 0 0 0\n"));
  EXPECT_EQ(e.line(), 2u);
  EXPECT_EQ(e.field(), "quaternion");
  EXPECT_EQ(e.message(), "zero quaternion");
}

// ---- bad input: exact file:line and field ----

TEST_F(TrajectoryReaderTest, CannotOpen) {
  const InputError e = read_error("/nonexistent/traj.tum");
  EXPECT_EQ(e.path(), "/nonexistent/traj.tum");
  EXPECT_EQ(e.line(), 0u);
  EXPECT_EQ(e.field(), "");
  EXPECT_EQ(e.message(), "cannot open file");
}

TEST_F(TrajectoryReaderTest, TumNeedsExactlyEightFields) {
  std::string path = write("seven.tum", std::string(kTum) + "1403636581 1 2 3 0 0 0\n");
  InputError e = read_error(path);
  EXPECT_EQ(e.line(), 4u);
  EXPECT_EQ(e.field(), "");
  EXPECT_EQ(e.message(), "expected 8 space-separated fields, got 7");
  EXPECT_EQ(std::string(e.what()), path + ":4: expected 8 space-separated fields, got 7");
  e = read_error(write("nine.tum", "1 1 2 3 0 0 0 1 5\n"));
  EXPECT_EQ(e.line(), 1u);
  EXPECT_EQ(e.message(), "expected 8 space-separated fields, got 9");
}

TEST_F(TrajectoryReaderTest, EurocCsvNeedsAtLeastEightFields) {
  const InputError e =
      read_error(write("short.csv", "#t,px,py,pz,qw,qx,qy,qz\n1,0,0,0,1,0,0,0\n2,0,0,0,1,0,0\n"), euroc_csv());
  EXPECT_EQ(e.line(), 3u);
  EXPECT_EQ(e.field(), "");
  EXPECT_EQ(e.message(), "expected at least 8 comma-separated fields, got 7");
}

TEST_F(TrajectoryReaderTest, NotANumberNamesTheField) {
  std::string path = write("qw.tum", std::string(kTum) + "1403636581 1 2 3 0 0 0 one\n");
  InputError e = read_error(path);
  EXPECT_EQ(e.line(), 4u);
  EXPECT_EQ(e.field(), "qw");
  EXPECT_EQ(std::string(e.what()), path + ":4: field 'qw': not a number: 'one'");
  // euroc_csv: qw is the 5th column.
  e = read_error(write("qw.csv", "1,0,0,0,x,0,0,0\n"), euroc_csv());
  EXPECT_EQ(e.line(), 1u);
  EXPECT_EQ(e.field(), "qw");
  e = read_error(write("py.tum", "1 0 NaN 0 0 0 0 1\n"));
  EXPECT_EQ(e.field(), "py");
  EXPECT_EQ(e.message(), "not a finite number: 'NaN'");
  e = read_error(write("t.tum", "1 0 0 0 0 0 0 1\n2x 0 0 0 0 0 0 1\n"));
  EXPECT_EQ(e.line(), 2u);
  EXPECT_EQ(e.field(), "timestamp");
}

TEST_F(TrajectoryReaderTest, EmptyAndHeaderOnly) {
  for (const std::string& content : {std::string(), std::string("# timestamp tx ty tz qx qy qz qw\n"),
                                     std::string("timestamp tx ty tz qx qy qz qw\n\n")}) {
    const InputError e = read_error(write("empty.tum", content));
    EXPECT_EQ(e.line(), 0u);
    EXPECT_EQ(e.field(), "");
    EXPECT_TRUE(contains(e.message(), "no data lines")) << e.message();
  }
}

TEST_F(TrajectoryReaderTest, DuplicateAndDecreasingTimestamps) {
  // An exact duplicate keeps the later pose, with one warning naming the first repeated line
  // (SLAM/VIO outputs re-publish updated poses; V1_02's real VIO file has four).
  const Trajectory t = read_trajectory(write("dup.tum", "1.5 0 0 0 0 0 0 1\n1.5 1 0 0 0 0 0 1\n1.6 0 0 0 0 0 0 1\n"),
                                       TrajectoryFormat{});
  ASSERT_EQ(t.poses.size(), 2u);
  EXPECT_DOUBLE_EQ(t.poses[0].p_world_cam.x(), 1.0);
  ASSERT_EQ(t.warnings.size(), 1u);
  EXPECT_NE(t.warnings[0].find("first on line 2"), std::string::npos) << t.warnings[0];
  InputError e = read_error(write("back.tum", "# h\n1.5 0 0 0 0 0 0 1\n\n1.4 0 0 0 0 0 0 1\n"));
  EXPECT_EQ(e.line(), 4u);
  EXPECT_EQ(e.message(), "timestamp goes backwards: 1400000000 ns on line 4 is not after 1500000000 ns on line 2");
}

TEST_F(TrajectoryReaderTest, BinaryGarbage) {
  std::string garbage("\x89PNG\r\n\x1a\n\0\0\0\rIHDR", 16);
  const InputError e = read_error(write("img.png", garbage));
  EXPECT_EQ(e.field(), "");
  EXPECT_TRUE(contains(e.message(), "binary data")) << e.message();
  EXPECT_GE(e.line(), 1u);
}

TEST_F(TrajectoryReaderTest, NanosecondStampsInTumAreAnErrorWithHint) {
  // TUM expects seconds; ns stamps cannot be represented (x 1e9 overflows int64).
  const InputError e = read_error(write("ns.tum", "1403636580863555670 0 0 0 0 0 0 1\n"));
  EXPECT_EQ(e.line(), 1u);
  EXPECT_EQ(e.field(), "timestamp");
  EXPECT_TRUE(contains(e.message(), "look like nanoseconds")) << e.message();
}

TEST_F(TrajectoryReaderTest, SecondsInEurocCsvAreAnError) {
  const InputError e = read_error(write("s.csv", "1403715273.262142976,0,0,0,1,0,0,0\n"), euroc_csv());
  EXPECT_EQ(e.line(), 1u);
  EXPECT_EQ(e.field(), "timestamp");
  EXPECT_TRUE(contains(e.message(), "look like seconds")) << e.message();
}

TEST_F(TrajectoryReaderTest, IntegerSecondsDeclaredNsWarn) {
  const Trajectory t =
      read_trajectory(write("int_s.csv", "100,0,0,0,1,0,0,0\n101,0,0,0,1,0,0,0\n102,0,0,0,1,0,0,0\n"), euroc_csv());
  ASSERT_EQ(t.warnings.size(), 1u);
  EXPECT_TRUE(contains(t.warnings[0], "look like seconds")) << t.warnings[0];
}

// ---- real EuRoC sample data ----

TEST_F(TrajectoryReaderTest, RealEurocTrajectories) {
  const std::string root = test::shared_euroc_dir();
  if (root.empty()) GTEST_SKIP() << "shared EuRoC data not found";
  const Trajectory gt = read_trajectory(root + "/MH_01_easy/cam0_groundtruth.tum", TrajectoryFormat{});
  ASSERT_EQ(gt.poses.size(), 3638u);
  EXPECT_EQ(gt.poses.front().t_ns, 1403636580863555670);
  EXPECT_EQ(gt.poses.back().t_ns, 1403636762713555574);
  EXPECT_TRUE(gt.warnings.empty());

  const Trajectory ov = read_trajectory(root + "/V1_01_easy/openvins_ov_data/V1_01_easy.csv", euroc_csv());
  ASSERT_EQ(ov.poses.size(), 2895u);
  EXPECT_EQ(ov.poses.front().t_ns, 1403715273262142976);
  EXPECT_NEAR(ov.poses.front().q_world_cam.w(), 0.069433, 1e-5);
  EXPECT_NEAR(ov.poses.front().q_world_cam.x(), -0.824237, 1e-5);
  EXPECT_TRUE(ov.warnings.empty());
  for (size_t i = 1; i < ov.poses.size(); ++i)
    ASSERT_GE(ov.poses[i].q_world_cam.dot(ov.poses[i - 1].q_world_cam), 0.0) << i;
}

}  // namespace
}  // namespace camimu
