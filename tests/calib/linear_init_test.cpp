// Step 2's linear initialisation (calib/step2.hpp linear_init_step2), free and with |g| fixed,
// on a simulation with a free trajectory scale: both recover the truth the three-frame rows
// carry, and the constrained one has |g| = G exactly.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "camimu/calib/step1.hpp"
#include "camimu/calib/step2.hpp"
#include "camimu/sim/sim_config.hpp"
#include "camimu/sim/simulate.hpp"

namespace camimu {
namespace {

TEST(LinearInit, FreeAndGravityNormFixedRecoverTheTruth) {
  sim::SimConfig s = sim::preset("full");
  s.duration_s = 30.0;
  s.trajectory_world.scale = 0.5;
  s.trajectory_world.rotation_rad = Eigen::Vector3d(0.3, -0.5, 1.0);
  const sim::SimDataset d = sim::simulate(s);
  SolverOptions options;
  options.free_scale = true;
  options.gravity_norm_mps2 = s.gravity_mps2;
  Step1State lin;
  lin.q_imu_cam = d.truth.q_imu_cam;
  lin.gyro_bias_radps = d.truth.gyro_bias_radps;
  lin.time_offset_s = d.truth.clock_offset_s + d.truth.time_offset_s;
  const IntervalSet set = build_intervals(d.imu.samples, d.trajectory.poses, lin, options, true);
  const std::vector<TranslationInterval> iv = make_translation_intervals(set, d.trajectory.poses, options);
  const Eigen::Vector3d g_true = d.truth.gravity_world_mps2;
  const LinearInit free_init = linear_init_step2(iv, set.pose_i, set.pose_j, lin.q_imu_cam, true, 0.3);
  const LinearInit fixed = linear_init_step2(iv, set.pose_i, set.pose_j, lin.q_imu_cam, true, 0.3, s.gravity_mps2,
                                             mean_specific_force_gravity(iv, lin.q_imu_cam));
  EXPECT_FALSE(free_init.gravity_norm_fixed);
  EXPECT_TRUE(fixed.gravity_norm_fixed);
  EXPECT_NEAR(fixed.state.gravity_world_mps2.norm(), s.gravity_mps2, 1e-9 * s.gravity_mps2);
  // The rows assume b_a = 0; the simulated 0.02-0.03 m/s^2 bias and the accelerometer noise
  // leave the linear solutions off by (measured) -0.025 / +0.009 % in scale, 0.09 deg in gravity
  // direction and 2.8 mm in lever arm; bounds of 1 %, 1 deg and 2 cm fail on a wrong constraint
  // or a scale from the wrong unknown.
  for (const LinearInit* li : {&free_init, &fixed}) {
    EXPECT_NEAR(li->state.scale, d.truth.scale, 0.01 * d.truth.scale);
    const double angle_deg =
        std::acos(std::clamp(li->state.gravity_world_mps2.normalized().dot(g_true.normalized()), -1.0, 1.0)) * 180 /
        M_PI;
    EXPECT_LT(angle_deg, 1.0);
    EXPECT_LT((li->state.p_imu_cam_m - d.truth.p_imu_cam_m).norm(), 0.02);
    std::printf("scale %+.3f %%, gravity %.3f deg, lever arm %.1f mm\n", 100 * (li->state.scale / d.truth.scale - 1),
                angle_deg, 1e3 * (li->state.p_imu_cam_m - d.truth.p_imu_cam_m).norm());
  }
}

}  // namespace
}  // namespace camimu
