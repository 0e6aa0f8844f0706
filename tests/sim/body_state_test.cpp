// The analytic derivatives of body_state against central finite differences.
#include <gtest/gtest.h>

#include "camimu/lie/so3.hpp"
#include "camimu/sim/body_state.hpp"

namespace camimu::sim {
namespace {

class BodyStatePreset : public ::testing::TestWithParam<std::string> {};

// omega = J_r(phi) phi_dot must equal Log(R(t-h)^T R(t+h)) / (2h); a must equal (v(t+h)-v(t-h))/(2h);
// v must equal (p(t+h)-p(t-h))/(2h). Central differences with h = 1e-5 s have truncation error
// ~h^2 |third derivative| (< 1e-8 here) and round-off ~1e-16 / h ~ 1e-11, so 1e-7 is a safe bound.
TEST_P(BodyStatePreset, DerivativesMatchFiniteDifferences) {
  const SimConfig c = preset(GetParam());
  const double h = 1e-5;
  for (double t : {0.0, 0.37, 1.9, 4.2, 13.7, 42.0}) {
    const BodyState s = body_state(c, t), sm = body_state(c, t - h), sp = body_state(c, t + h);
    const Eigen::Vector3d omega_fd = lie::log(Eigen::Matrix3d(sm.R_world_imu.transpose() * sp.R_world_imu)) / (2 * h);
    EXPECT_LT((omega_fd - s.omega_imu_radps).norm(), 1e-7) << GetParam() << " t=" << t;
    EXPECT_LT(((sp.v_world_mps - sm.v_world_mps) / (2 * h) - s.a_world_mps2).norm(), 1e-7) << t;
    EXPECT_LT(((sp.p_world_imu_m - sm.p_world_imu_m) / (2 * h) - s.v_world_mps).norm(), 1e-7) << t;
    // specific force f = R^T (a - g)
    const Eigen::Vector3d f = s.R_world_imu.transpose() * (s.a_world_mps2 - gravity_world_mps2(c));
    EXPECT_LT((f - s.specific_force_imu_mps2).norm(), 1e-12);
    EXPECT_LT((s.R_world_imu.transpose() * s.R_world_imu - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  }
}

INSTANTIATE_TEST_SUITE_P(AllPresets, BodyStatePreset, ::testing::ValuesIn(preset_names()), [](const auto& info) {
  std::string n = info.param;
  for (auto& ch : n)
    if (ch == '-') ch = '_';
  return n;
});

TEST(BodyState, FullPresetIsHandheldLike) {
  // Rotation amplitudes ~0.5-1 rad and rates up to ~2-3 rad/s; translation ~0.5-1 m.
  const SimConfig c = preset("full");
  double max_rate = 0.0, max_accel = 0.0;
  Eigen::Vector3d p_min = Eigen::Vector3d::Constant(1e9), p_max = -p_min;
  for (double t = 0.0; t < 120.0; t += 0.01) {
    const BodyState s = body_state(c, t);
    max_rate = std::max(max_rate, s.omega_imu_radps.norm());
    max_accel = std::max(max_accel, s.a_world_mps2.norm());
    p_min = p_min.cwiseMin(s.p_world_imu_m);
    p_max = p_max.cwiseMax(s.p_world_imu_m);
  }
  EXPECT_GT(max_rate, 1.5);
  EXPECT_LT(max_rate, 4.5);
  EXPECT_LT(max_accel, 6.0);
  for (int i = 0; i < 3; ++i) {
    EXPECT_GT(p_max[i] - p_min[i], 0.7) << i;
    EXPECT_LT(p_max[i] - p_min[i], 2.5) << i;
  }
}

}  // namespace
}  // namespace camimu::sim
