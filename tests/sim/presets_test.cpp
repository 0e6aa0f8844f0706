// Each preset has the motion character its name promises.
#include <gtest/gtest.h>

#include "camimu/core/errors.hpp"
#include "camimu/lie/so3.hpp"
#include "camimu/sim/body_state.hpp"

namespace camimu::sim {
namespace {

template <typename F>
void for_times(const SimConfig& c, F f) {
  for (double t = 0.0; t < c.duration_s; t += 0.05) f(t, body_state(c, t));
}

TEST(SimPresets, PlanarHasNoRollPitchAndConstantHeight) {
  const SimConfig c = preset("planar");
  const double z0 = body_state(c, 0.0).p_world_imu_m.z();
  double max_xy_move = 0.0, max_yaw_rate = 0.0;
  for_times(c, [&](double, const BodyState& s) {
    EXPECT_LT((s.R_world_imu * Eigen::Vector3d::UnitZ() - Eigen::Vector3d::UnitZ()).norm(), 1e-12);  // no roll/pitch
    EXPECT_NEAR(s.p_world_imu_m.z(), z0, 1e-12);
    EXPECT_NEAR(s.a_world_mps2.z(), 0.0, 1e-12);
    max_xy_move = std::max(max_xy_move, s.p_world_imu_m.head<2>().norm());
    max_yaw_rate = std::max(max_yaw_rate, std::abs(s.omega_imu_radps.z()));
  });
  EXPECT_GT(max_xy_move, 1.0);
  EXPECT_GT(max_yaw_rate, 1.0);
}

TEST(SimPresets, YawOnlyRotatesAboutWorldZ) {
  const SimConfig c = preset("yaw-only");
  double z_range = 0.0;
  const double z0 = body_state(c, 0.0).p_world_imu_m.z();
  for_times(c, [&](double, const BodyState& s) {
    // omega_world = R omega_body is parallel to world z.
    const Eigen::Vector3d w_world = s.R_world_imu * s.omega_imu_radps;
    EXPECT_LT(w_world.head<2>().norm(), 1e-12);
    z_range = std::max(z_range, std::abs(s.p_world_imu_m.z() - z0));
  });
  EXPECT_GT(z_range, 0.1);  // unlike planar, it translates in 3-D
}

TEST(SimPresets, SingleAxisRotatesAboutConfiguredBodyAxis) {
  for (const Eigen::Vector3d& axis :
       {Eigen::Vector3d(1, 0, 1), Eigen::Vector3d(0, 1, 0), Eigen::Vector3d(0.2, -0.5, 1)}) {
    SimConfig c = preset("single-axis");
    c.motion.axis = axis;
    align_rotation_to_axis(c.motion);
    const Eigen::Vector3d n = axis.normalized();
    double max_rate = 0.0;
    for_times(c, [&](double, const BodyState& s) {
      EXPECT_LT((s.omega_imu_radps - s.omega_imu_radps.dot(n) * n).norm(), 1e-12);
      max_rate = std::max(max_rate, s.omega_imu_radps.norm());
    });
    EXPECT_GT(max_rate, 1.0);
  }
}

TEST(SimPresets, ConstantRateHasConstantOmega) {
  const SimConfig c = preset("constant-rate");
  const Eigen::Vector3d w0 = body_state(c, 0.0).omega_imu_radps;
  EXPECT_GT(w0.norm(), 0.5);
  for_times(c, [&](double, const BodyState& s) { EXPECT_LT((s.omega_imu_radps - w0).norm(), 1e-12); });
}

TEST(SimPresets, StillHasNoMotion) {
  const SimConfig c = preset("still");
  const BodyState s0 = body_state(c, 0.0);
  const Eigen::Vector3d g(0, 0, -9.81);
  for_times(c, [&](double, const BodyState& s) {
    EXPECT_EQ(s.omega_imu_radps.norm(), 0.0);
    EXPECT_LT((s.specific_force_imu_mps2 + s.R_world_imu.transpose() * g).norm(), 1e-12);  // accel = -R^T g
    EXPECT_EQ(s.p_world_imu_m, s0.p_world_imu_m);
  });
}

TEST(SimPresets, FullRotatesAboutAllAxes) {
  const SimConfig c = preset("full");
  Eigen::Array3d peak = Eigen::Array3d::Zero();
  for_times(c, [&](double, const BodyState& s) { peak = peak.max(s.omega_imu_radps.array().abs()); });
  for (int i = 0; i < 3; ++i) EXPECT_GT(peak[i], 1.0) << i;
}

TEST(SimPresets, UnknownNameIsUsageError) { EXPECT_THROW(preset("loop-de-loop"), UsageError); }

TEST(SimPresets, ConfigurableGravityNorm) {
  SimConfig c = preset("still");
  c.gravity_mps2 = 9.80665;
  EXPECT_DOUBLE_EQ(gravity_world_mps2(c).z(), -9.80665);
}

}  // namespace
}  // namespace camimu::sim
