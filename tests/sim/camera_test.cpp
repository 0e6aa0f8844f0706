// Camera poses: body pose at the shifted IMU instant times T_imu_cam, in the trajectory world
// frame, divided by scale.
#include <gtest/gtest.h>

#include <cmath>

#include "camimu/lie/so3.hpp"
#include "camimu/sim/body_state.hpp"
#include "camimu/sim/simulate.hpp"
#include "sim_test_util.hpp"

namespace camimu::sim {
namespace {

SimConfig shifted_config() {
  SimConfig c = test::noise_free("full", 20.0);
  c.camera.time_offset_s = 0.0137;
  c.camera.clock_offset_s = 1.4e9;  // camera clock starts near 0 while the IMU uses an epoch
  c.trajectory_world.rotation_rad = Eigen::Vector3d(0.3, -1.1, 2.0);
  c.trajectory_world.p_traj_world_m = Eigen::Vector3d(4.0, -2.0, 0.5);
  c.trajectory_world.scale = 2.5;
  return c;
}

TEST(SimCamera, PosesAreBodyPoseTimesExtrinsicAtShiftedTimes) {
  const SimConfig c = shifted_config();
  const SimDataset d = simulate(c);
  ASSERT_GT(d.trajectory.poses.size(), 300u);
  const Eigen::Matrix3d R_tw = lie::exp(c.trajectory_world.rotation_rad);
  for (const auto& pose : d.trajectory.poses) {
    // t_imu = t_cam + clock_offset_s + time_offset_s, computed here independently with integers
    // for the big clock part (1.4e9 s is exactly 1'400'000'000'000'000'000 ns).
    const int64_t t_imu_clock_ns = pose.t_ns + 1'400'000'000'000'000'000;
    const double t_rel_s = static_cast<double>(t_imu_clock_ns - c.imu.start_ns) * 1e-9 + 0.0137;
    const BodyState s = body_state(c, t_rel_s);
    const Eigen::Matrix3d R_tc = R_tw * s.R_world_imu * c.camera.R_imu_cam;
    const Eigen::Vector3d p_tc =
        (R_tw * (s.R_world_imu * c.camera.p_imu_cam_m + s.p_world_imu_m) + c.trajectory_world.p_traj_world_m) / 2.5;
    EXPECT_LT(lie::log(Eigen::Matrix3d(R_tc.transpose() * pose.q_world_cam.toRotationMatrix())).norm(), 1e-12);
    EXPECT_LT((p_tc - pose.p_world_cam).norm(), 1e-12);
  }
  EXPECT_DOUBLE_EQ(d.truth.scale, 2.5);
  EXPECT_DOUBLE_EQ(d.truth.time_offset_s, 0.0137);
  EXPECT_DOUBLE_EQ(d.truth.clock_offset_s, 1.4e9);
  EXPECT_LT(std::abs(static_cast<double>(d.trajectory.poses.front().t_ns)), 1e9);  // camera clock near 0
  EXPECT_LT((d.truth.gravity_world_mps2 - R_tw * Eigen::Vector3d(0, 0, -9.81)).norm(), 1e-12);
  EXPECT_LT(d.truth.q_imu_cam.angularDistance(Eigen::Quaterniond(c.camera.R_imu_cam)), 1e-12);
}

TEST(SimCamera, ShiftedPosesStayInsideImuTime) {
  const SimConfig c = shifted_config();
  const SimDataset d = simulate(c);
  const double first_s = imu_time_of_camera_stamp_s(c, d.trajectory.poses.front().t_ns);
  const double last_s = imu_time_of_camera_stamp_s(c, d.trajectory.poses.back().t_ns);
  const double imu_last_s = static_cast<double>(d.imu.samples.back().t_ns - c.imu.start_ns) * 1e-9;
  EXPECT_GE(first_s, c.camera.margin_s - 1e-9);
  EXPECT_LE(last_s, imu_last_s - c.camera.margin_s + 1e-9);
  // Uniform camera clock at rate_hz.
  for (size_t k = 1; k < d.trajectory.poses.size(); ++k)
    EXPECT_NEAR(static_cast<double>(d.trajectory.poses[k].t_ns - d.trajectory.poses[k - 1].t_ns), 5e7, 1.0);
}

TEST(SimCamera, LargeTimeOffsetWidensMargin) {
  SimConfig c = test::noise_free("full", 10.0);
  c.camera.time_offset_s = -0.8;  // larger than the default 0.5 s margin
  const SimDataset d = simulate(c);
  EXPECT_GE(imu_time_of_camera_stamp_s(c, d.trajectory.poses.front().t_ns), 0.0);
  EXPECT_LE(imu_time_of_camera_stamp_s(c, d.trajectory.poses.back().t_ns), 10.0);
}

TEST(SimCamera, PoseNoiseOutliersAndDrops) {
  SimConfig c = test::noise_free("full", 100.0);
  c.camera.rotation_noise_deg = 0.5;
  c.camera.position_noise_m = 0.01;
  c.camera.outlier_fraction = 0.05;
  c.camera.drop_fraction = 0.1;
  const SimDataset noisy = simulate(c);
  c.camera.rotation_noise_deg = 0.0;
  c.camera.position_noise_m = 0.0;
  c.camera.outlier_fraction = 0.0;
  c.camera.drop_fraction = 0.0;
  const SimDataset clean = simulate(c);
  const size_t n = clean.trajectory.poses.size();
  EXPECT_NEAR(static_cast<double>(noisy.truth.dropped_frames) / static_cast<double>(n), 0.1, 0.02);
  EXPECT_EQ(noisy.trajectory.poses.size() + noisy.truth.dropped_frames, n);
  EXPECT_NEAR(
      static_cast<double>(noisy.truth.outlier_indices.size()) / static_cast<double>(noisy.trajectory.poses.size()),
      0.05, 0.015);
  // Match poses by stamp; inliers differ by noise-sized amounts, outliers by ~10 deg.
  size_t j = 0, outlier_seen = 0;
  double sum_sq_rot = 0.0;
  size_t inliers = 0;
  for (size_t i = 0; i < noisy.trajectory.poses.size(); ++i) {
    const auto& p = noisy.trajectory.poses[i];
    while (clean.trajectory.poses[j].t_ns != p.t_ns) ++j;
    const double rot_deg = p.q_world_cam.angularDistance(clean.trajectory.poses[j].q_world_cam) * 180.0 / M_PI;
    const bool is_outlier = std::find(noisy.truth.outlier_indices.begin(), noisy.truth.outlier_indices.end(), i) !=
                            noisy.truth.outlier_indices.end();
    if (is_outlier) {
      EXPECT_GT(rot_deg, 8.0);
      ++outlier_seen;
    } else {
      EXPECT_LT(rot_deg, 3.0);
      sum_sq_rot += rot_deg * rot_deg;
      ++inliers;
    }
  }
  EXPECT_EQ(outlier_seen, noisy.truth.outlier_indices.size());
  // |n| for n ~ N(0, s^2 I_3) has E|n|^2 = 3 s^2.
  EXPECT_NEAR(std::sqrt(sum_sq_rot / static_cast<double>(inliers) / 3.0), 0.5, 0.05);
}

}  // namespace
}  // namespace camimu::sim
