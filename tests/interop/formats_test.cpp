// Interop inputs: the files other tools write, read through the format names users type
// (set_imu_format / set_trajectory_format, the same path as the config file and the CLI).
// Every trajectory fixture holds the same two EuRoC MH_01 cam0 poses (T_world_cam0), written in
// that tool's layout, so each must read back to the same stamps, positions and quaternions.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>

#include "camimu/core/errors.hpp"
#include "camimu/core/log.hpp"
#include "camimu/io/imu_csv.hpp"
#include "camimu/io/trajectory_reader.hpp"
#include "camimu/pipeline/config.hpp"
#include "support/paths.hpp"

namespace camimu {
namespace {

class InteropFormatsTest : public ::testing::Test {
 protected:
  void SetUp() override { log::set_level(log::Level::quiet); }
  void TearDown() override { log::set_level(log::Level::warn); }
  std::string write(const std::string& name, const std::string& content) {
    if (dir_.empty()) dir_ = test::make_temp_dir("interop_formats");
    const std::string path = dir_ + "/" + name;
    std::ofstream(path, std::ios::binary) << content;
    return path;
  }
  std::string dir_;
};

TrajectoryFormat trajectory_format(const std::string& name) {
  CalibrateConfig c;
  set_trajectory_format(name, c);
  EXPECT_EQ(c.trajectory_format_name, name);
  return c.trajectory_format;
}
ImuFormat imu_format(const std::string& name) {
  CalibrateConfig c;
  set_imu_format(name, c);
  return c.imu_format;
}

// The canonical poses: EuRoC MH_01 cam0 ground truth (cam0_groundtruth.tum, first two rows).
struct Pose {
  int64_t t_ns;
  double p[3];
  double q_xyzw[4];
};
constexpr Pose kPoses[2] = {
    {1403636580863555670,
     {4.665021177, -1.847214688, 0.781206721},
     {-0.691214847, -0.474366763, 0.307419946, 0.450212379}},
    {1403636580913555622,
     {4.662952210, -1.845372866, 0.820757957},
     {-0.687903754, -0.471703492, 0.305758425, 0.459125284}},
};

// Checks that `t` holds the canonical poses; stamps within `t_tol_ns` (writers that go through a
// double lose up to ~256 ns at epoch-ns magnitudes), values within 1e-9 (after normalisation 1e-8).
void expect_canonical(const Trajectory& t, int64_t t_tol_ns = 0) {
  ASSERT_EQ(t.poses.size(), 2u);
  for (int i = 0; i < 2; ++i) {
    const Pose& e = kPoses[i];
    EXPECT_NEAR(static_cast<double>(t.poses[i].t_ns - e.t_ns), 0.0, static_cast<double>(t_tol_ns)) << "pose " << i;
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(t.poses[i].p_world_cam[k], e.p[k], 1e-9) << "pose " << i;
    const Eigen::Quaterniond q_expect(e.q_xyzw[3], e.q_xyzw[0], e.q_xyzw[1], e.q_xyzw[2]);
    EXPECT_LT(t.poses[i].q_world_cam.angularDistance(q_expect.normalized()), 1e-8) << "pose " << i;
  }
}

// ---------------------------------------------------------------- IMU

TEST_F(InteropFormatsTest, KalibrImuCsvWithKalibrHeader) {
  // Kalibr's imu csv (kalibr_bagcreater / kalibr_bagextractor): ns stamps, omega then alpha.
  const std::string path = write("imu0.csv",
                                 "timestamp,omega_x,omega_y,omega_z,alpha_x,alpha_y,alpha_z\n"
                                 "1403636579758555392,-0.099134701513277898,0.14032447186034408,0.029252196279166521,"
                                 "8.1476917083333333,-0.37592158333333331,-2.4026292499999999\n"
                                 "1403636579763555584,-0.099134701513277898,0.13892820480793552,0.024363572786813326,"
                                 "8.033280791666666,-0.40861041666666664,-2.4026292499999999\n");
  const ImuSeries s = read_imu_csv(path, imu_format("kalibr"));
  ASSERT_EQ(s.samples.size(), 2u);
  EXPECT_EQ(s.samples[0].t_ns, 1403636579758555392);
  EXPECT_EQ(s.samples[1].t_ns, 1403636579763555584);
  EXPECT_DOUBLE_EQ(s.samples[0].gyro_radps.y(), 0.14032447186034408);
  EXPECT_DOUBLE_EQ(s.samples[1].accel_mps2.x(), 8.033280791666666);
}

TEST_F(InteropFormatsTest, KalibrImuCsvWithEurocHeaderAndSpaces) {
  const std::string path = write("imu0_euroc.csv",
                                 "#timestamp [ns],w_RS_S_x [rad s^-1],w_RS_S_y [rad s^-1],w_RS_S_z [rad s^-1],"
                                 "a_RS_S_x [m s^-2],a_RS_S_y [m s^-2],a_RS_S_z [m s^-2]\r\n"
                                 "1403636579758555392, -0.0991, 0.1403, 0.0293, 8.1477, -0.3759, -2.4026\r\n"
                                 "1403636579763555584, -0.0991, 0.1389, 0.0244, 8.0333, -0.4086, -2.4026\r\n");
  const ImuSeries s = read_imu_csv(path, imu_format("kalibr"));
  ASSERT_EQ(s.samples.size(), 2u);
  EXPECT_DOUBLE_EQ(s.samples[1].gyro_radps.z(), 0.0244);
}

// ---------------------------------------------------------------- trajectories

TEST_F(InteropFormatsTest, EurocViconCsv) {
  // ASL vicon0/data.csv: t[ns], p_RS_R xyz, q_RS wxyz (8 fields).
  const std::string path = write(
      "vicon0.csv",
      "#timestamp [ns],p_RS_R_x [m],p_RS_R_y [m],p_RS_R_z [m],q_RS_w [],q_RS_x [],q_RS_y [],q_RS_z []\n"
      "1403636580863555670,4.665021177,-1.847214688,0.781206721,0.450212379,-0.691214847,-0.474366763,0.307419946\n"
      "1403636580913555622,4.662952210,-1.845372866,0.820757957,0.459125284,-0.687903754,-0.471703492,0.305758425\n");
  expect_canonical(read_trajectory(path, trajectory_format("euroc-vicon")));
}

TEST_F(InteropFormatsTest, EurocGroundTruthCsv) {
  // ASL state_groundtruth_estimate0/data.csv: t, p, q wxyz, v, b_w, b_a (17 fields).
  const std::string path = write(
      "state_groundtruth_estimate0.csv",
      "#timestamp, p_RS_R_x [m], p_RS_R_y [m], p_RS_R_z [m], q_RS_w [], q_RS_x [], q_RS_y [], q_RS_z [], v_RS_R_x [m "
      "s^-1], "
      "v_RS_R_y [m s^-1], v_RS_R_z [m s^-1], b_w_RS_S_x [rad s^-1], b_w_RS_S_y [rad s^-1], b_w_RS_S_z [rad s^-1], "
      "b_a_RS_S_x [m s^-2], b_a_RS_S_y [m s^-2], b_a_RS_S_z [m s^-2]\n"
      "1403636580863555670,4.665021177,-1.847214688,0.781206721,0.450212379,-0.691214847,-0.474366763,0.307419946,"
      "-0.036,0.780,0.119,-0.0022,0.0208,0.0762,-0.0128,0.1038,0.0936\n"
      "1403636580913555622,4.662952210,-1.845372866,0.820757957,0.459125284,-0.687903754,-0.471703492,0.305758425,"
      "-0.040,0.790,0.120,-0.0022,0.0208,0.0762,-0.0128,0.1038,0.0936\n");
  expect_canonical(read_trajectory(path, trajectory_format("euroc-groundtruth")));
}

TEST_F(InteropFormatsTest, Orbslam3TumSeconds) {
  // SaveTrajectoryTUM / SaveKeyFrameTrajectoryTUM: fixed, 6 decimals for t, 7 or 9 for the pose.
  const std::string path = write(
      "KeyFrameTrajectory.txt",
      "1403636580.863556 4.665021177 -1.847214688 0.781206721 -0.691214847 -0.474366763 0.307419946 0.450212379\n"
      "1403636580.913556 4.662952210 -1.845372866 0.820757957 -0.687903754 -0.471703492 0.305758425 0.459125284\n");
  expect_canonical(read_trajectory(path, trajectory_format("orbslam3")), 500);
}

TEST_F(InteropFormatsTest, Orbslam3EurocStyleNanoseconds) {
  // SaveTrajectoryEuRoC writes 1e9 * t as a fixed double: ns with a zero fraction.
  const std::string path = write("CameraTrajectory.txt",
                                 "1403636580863555584.000000 4.665021177 -1.847214688 0.781206721 -0.691214847 "
                                 "-0.474366763 0.307419946 0.450212379\n"
                                 "1403636580913555456.000000 4.662952210 -1.845372866 0.820757957 -0.687903754 "
                                 "-0.471703492 0.305758425 0.459125284\n");
  expect_canonical(read_trajectory(path, trajectory_format("orbslam3")), 256);
}

TEST_F(InteropFormatsTest, Orbslam3EurocGroundTruthUndoesTheConjugate) {
  // *_GT.txt: t[ns] p a b c d with quat(w=a, x=b, y=c, z=d) = conj(q_world_cam) (SOURCES.md).
  const std::string path = write("MH01_GT.txt",
                                 "1403636580863555584.0000000000 4.665021177 -1.847214688 0.781206721 0.450212379 "
                                 "0.691214847 0.474366763 -0.307419946\n"
                                 "1403636580913555456.0000000000 4.662952210 -1.845372866 0.820757957 0.459125284 "
                                 "0.687903754 0.471703492 -0.305758425\n");
  expect_canonical(read_trajectory(path, trajectory_format("orbslam3-euroc-gt")), 256);
  // Read as plain wxyz (euroc layout, same columns), the rotation would be the inverse one.
  const Trajectory wrong = read_trajectory(write("MH01_GT.csv",
                                                 "1403636580863555584,4.665021177,-1.847214688,0.781206721,0.450212379,"
                                                 "0.691214847,0.474366763,-0.307419946\n"),
                                           trajectory_format("euroc-csv"));
  const Eigen::Quaterniond q_true(kPoses[0].q_xyzw[3], kPoses[0].q_xyzw[0], kPoses[0].q_xyzw[1], kPoses[0].q_xyzw[2]);
  EXPECT_GT(wrong.poses[0].q_world_cam.angularDistance(q_true.normalized()), 0.1);
}

TEST_F(InteropFormatsTest, Orbslam3EurocGroundTruthMatchesSharedTum) {
  const std::string euroc = test::shared_euroc_dir();
  if (euroc.empty()) GTEST_SKIP() << "../shared/data/euroc not present";
  const Trajectory gt =
      read_trajectory(euroc + "/MH_01_easy/orbslam3_eval/MH01_GT.txt", trajectory_format("orbslam3-euroc-gt"));
  const Trajectory tum = read_trajectory(euroc + "/MH_01_easy/cam0_groundtruth.tum", trajectory_format("tum"));
  ASSERT_GT(gt.poses.size(), 3000u);
  size_t j = 0, matched = 0;
  double worst_angle_rad = 0, worst_p_m = 0;
  for (const auto& a : gt.poses) {
    while (j + 1 < tum.poses.size() &&
           std::llabs(tum.poses[j + 1].t_ns - a.t_ns) <= std::llabs(tum.poses[j].t_ns - a.t_ns))
      ++j;
    if (std::llabs(tum.poses[j].t_ns - a.t_ns) > 1000) continue;  // the .tum keeps EuRoC's exact ns
    ++matched;
    worst_angle_rad = std::max(worst_angle_rad, a.q_world_cam.angularDistance(tum.poses[j].q_world_cam));
    worst_p_m = std::max(worst_p_m, (a.p_world_cam - tum.poses[j].p_world_cam).norm());
  }
  EXPECT_GT(matched, gt.poses.size() * 99 / 100);
  EXPECT_LT(worst_angle_rad * 180 / M_PI, 1e-5);
  EXPECT_LT(worst_p_m, 1e-6);
}

TEST_F(InteropFormatsTest, OpenVinsWithAndWithoutCovarianceColumns) {
  // ov_eval's recorder: "# timestamp(s) tx ty tz qx qy qz qw Pr11 Pr12 Pr13 Pr22 Pr23 Pr33 Pt11 ... Pt33".
  const std::string cov = " 1e-6 0 0 1e-6 0 1e-6 4e-6 0 0 4e-6 0 4e-6";
  const std::string path = write(
      "traj_estimate.txt",
      "# timestamp(s) tx ty tz qx qy qz qw Pr11 Pr12 Pr13 Pr22 Pr23 Pr33 Pt11 Pt12 Pt13 Pt22 Pt23 Pt33\n"
      "1403636580.863555670 4.665021177 -1.847214688 0.781206721 -0.691214847 -0.474366763 0.307419946 0.450212379" +
          cov +
          "\n1403636580.913555622 4.662952210 -1.845372866 0.820757957 -0.687903754 -0.471703492 0.305758425 "
          "0.459125284" +
          cov + "\n");
  expect_canonical(read_trajectory(path, trajectory_format("openvins")));
  const std::string plain = write(
      "traj_plain.txt",
      "# timestamp(s) tx ty tz qx qy qz qw\n"
      "1403636580.863555670 4.665021177 -1.847214688 0.781206721 -0.691214847 -0.474366763 0.307419946 0.450212379\n"
      "1403636580.913555622 4.662952210 -1.845372866 0.820757957 -0.687903754 -0.471703492 0.305758425 0.459125284\n");
  expect_canonical(read_trajectory(plain, trajectory_format("openvins")));
}

TEST_F(InteropFormatsTest, VinsFusionNanosecondsTrailingComma) {
  // vio.csv: t*1e9 with precision 0, then p, q (w first), v, each followed by ','.
  const std::string path = write("vio.csv",
                                 "1403636580863555584,4.665021177,-1.847214688,0.781206721,0.450212379,-0.691214847,-0."
                                 "474366763,0.307419946,-0.03600,0.78000,0.11900,\n"
                                 "1403636580913555456,4.662952210,-1.845372866,0.820757957,0.459125284,-0.687903754,-0."
                                 "471703492,0.305758425,-0.04000,0.79000,0.12000,\n");
  expect_canonical(read_trajectory(path, trajectory_format("vins-fusion")), 256);
}

TEST_F(InteropFormatsTest, VinsFusionSeconds) {
  const std::string path = write("vio_s.csv",
                                 "1403636580.863555670,4.665021177,-1.847214688,0.781206721,0.450212379,-0.691214847,-"
                                 "0.474366763,0.307419946,0,0,0,\n"
                                 "1403636580.913555622,4.662952210,-1.845372866,0.820757957,0.459125284,-0.687903754,-"
                                 "0.471703492,0.305758425,0,0,0,\n");
  expect_canonical(read_trajectory(path, trajectory_format("vins-fusion")));
}

TEST_F(InteropFormatsTest, HandEyeCsv) {
  // ethz-asl/hand_eye_calibration: "t, x, y, z, q_x, q_y, q_z, q_w", t in seconds.
  const std::string path = write("poses_H.csv",
                                 "t, x, y, z, q_x, q_y, q_z, q_w\n"
                                 "1403636580.863555670, 4.665021177, -1.847214688, 0.781206721, -0.691214847, "
                                 "-0.474366763, 0.307419946, 0.450212379\n"
                                 "1403636580.913555622, 4.662952210, -1.845372866, 0.820757957, -0.687903754, "
                                 "-0.471703492, 0.305758425, 0.459125284\n");
  expect_canonical(read_trajectory(path, trajectory_format("hand-eye-csv")));
}

TEST_F(InteropFormatsTest, MocapGenericColumnMapFromConfig) {
  // A motion-capture export (Motive-like): frame, time [ms], qx qy qz qw, x y z; the example of docs/formats.md.
  const std::string csv = write(
      "mocap.csv",
      "Frame,Time (ms),RX,RY,RZ,RW,X,Y,Z\n"
      "1,1403636580863.555670,-0.691214847,-0.474366763,0.307419946,0.450212379,4.665021177,-1.847214688,0.781206721\n"
      "2,1403636580913.555622,-0.687903754,-0.471703492,0.305758425,0.459125284,4.662952210,-1.845372866,0."
      "820757957\n");
  const std::string config = write("mocap.yaml",
                                   "trajectory:\n"
                                   "  path: mocap.csv\n"
                                   "  format: generic\n"
                                   "  delimiter: ','\n"
                                   "  time_unit: ms\n"
                                   "  columns: {t: 1, position: [6, 7, 8], quaternion_xyzw: [2, 3, 4, 5]}\n"
                                   "  poses: T_world_cam\n");
  const CalibrateConfig c = load_calibrate_config(config);
  EXPECT_EQ(c.trajectory_path, csv);
  expect_canonical(read_trajectory(c.trajectory_path, c.trajectory_format));
}

TEST_F(InteropFormatsTest, UnknownFormatNameListsTheKnownOnes) {
  CalibrateConfig c;
  try {
    set_trajectory_format("orbslam2", c);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    const std::string m = e.what();
    for (const char* name : {"orbslam3", "orbslam3-euroc-gt", "openvins", "vins-fusion", "hand-eye-csv", "euroc-vicon"})
      EXPECT_NE(m.find(name), std::string::npos) << m;
  }
}

}  // namespace
}  // namespace camimu
