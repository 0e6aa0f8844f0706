// Rows over several poses composed from the consecutive preintegrations
// (calib/composed_intervals.hpp) against build_intervals() integrating the IMU samples again: the
// same rows, chains and values when the poses fall on IMU sample times (200 Hz IMU, 20 Hz poses,
// "full" preset), and the same rows left out around an IMU gap.
#include "camimu/calib/composed_intervals.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "camimu/sim/body_state.hpp"
#include "camimu/sim/sim_config.hpp"

namespace camimu {
namespace {

struct Recording {
  std::vector<ImuSample> imu;
  std::vector<StampedPose> poses;
};

// 4 s: IMU every 5 ms, a pose every 10th sample (the poses are the IMU's: identity extrinsic).
Recording record(const sim::SimConfig& cfg) {
  Recording out;
  for (int64_t k = 0; k <= 800; ++k) {
    const int64_t t_ns = 1'000'000'000 + k * 5'000'000;
    const sim::BodyState b = sim::body_state(cfg, 1e-9 * static_cast<double>(t_ns));
    out.imu.push_back({t_ns, b.omega_imu_radps, b.specific_force_imu_mps2});
    if (k % 10 == 5) out.poses.push_back({t_ns, Eigen::Quaterniond(b.R_world_imu), b.p_world_imu_m});
  }
  return out;
}

void expect_same_rows(const IntervalSet& composed, const IntervalSet& direct) {
  ASSERT_EQ(composed.pose_i, direct.pose_i);
  ASSERT_EQ(composed.pose_j, direct.pose_j);
  ASSERT_EQ(composed.preintegrated.size(), direct.preintegrated.size());
  auto rel = [](const auto& x, const auto& y) { return (x - y).norm() / std::max(1e-12, y.norm()); };
  for (size_t k = 0; k < direct.preintegrated.size(); ++k) {
    const Preintegrated &c = composed.preintegrated[k], &d = direct.preintegrated[k];
    // Rounding only (see Preintegration.ComposedPiecesMatchOneIntegrationOverTheUnion).
    EXPECT_LT(rel(c.dR, d.dR), 1e-9) << k;
    EXPECT_LT(rel(c.dv, d.dv), 1e-9) << k;
    EXPECT_LT(rel(c.dp, d.dp), 1e-9) << k;
    EXPECT_LT(rel(c.d_dp_d_bg, d.d_dp_d_bg), 1e-9) << k;
    EXPECT_LT(rel(c.covariance, d.covariance), 1e-9) << k;
  }
}

TEST(ComposedIntervals, MatchIntegratingTheSamplesAgain) {
  const Recording rec = record(sim::preset("full"));
  const SolverOptions options;
  const Step1State lin;
  const IntervalSet consecutive = build_intervals(rec.imu, rec.poses, lin, options, true);
  for (const size_t stride : {size_t{1}, size_t{3}, size_t{6}})
    for (const size_t chains : {size_t{1}, size_t{2}, size_t{4}}) {
      SCOPED_TRACE(::testing::Message() << "stride " << stride << ", chains " << chains);
      expect_same_rows(compose_intervals(consecutive, stride, chains, 2),
                       build_intervals(rec.imu, rec.poses, lin, options, true, stride, chains));
    }
}

TEST(ComposedIntervals, RowsAcrossAnImuGapAreLeftOut) {
  Recording rec = record(sim::preset("full"));
  // 30 ms without samples inside the pose interval 20 -> 21.
  const int64_t t0 = rec.poses[20].t_ns + 10'000'000, t1 = t0 + 30'000'000;
  rec.imu.erase(
      std::remove_if(rec.imu.begin(), rec.imu.end(), [&](const ImuSample& s) { return s.t_ns > t0 && s.t_ns < t1; }),
      rec.imu.end());
  const SolverOptions options;
  const Step1State lin;
  const IntervalSet consecutive = build_intervals(rec.imu, rec.poses, lin, options, true);
  ASSERT_EQ(consecutive.dropped_gap, 1u);
  const IntervalSet composed = compose_intervals(consecutive, 3, 3, 1);
  expect_same_rows(composed, build_intervals(rec.imu, rec.poses, lin, options, true, 3, 3));
  for (size_t i : {size_t{18}, size_t{19}, size_t{20}})
    EXPECT_EQ(std::count(composed.pose_i.begin(), composed.pose_i.end(), i), 0) << i;
}


// Step 2's composed rows (compose_rows) carry the rotation rows build_intervals gives the same
// rows: the rotation, its bias Jacobian, the camera rotation, the weight, the offset-coupling
// rates (at a rotated R_imu_cam) and the drift's lever tau, to rounding.
TEST(ComposedIntervals, RowsCarryTheRotationRowsOfIntegratingAgain) {
  const Recording rec = record(sim::preset("full"));
  SolverOptions options;
  options.time_reference_ns = rec.poses[rec.poses.size() / 2].t_ns;
  Step1State lin;
  lin.q_imu_cam = Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()));
  lin.gyro_bias_radps = Eigen::Vector3d(0.01, -0.02, 0.005);
  const IntervalSet consecutive = build_intervals(rec.imu, rec.poses, lin, options, true);
  auto rel = [](const auto& x, const auto& y) { return (x - y).norm() / std::max(1e-12, y.norm()); };
  for (const size_t stride : {size_t{3}, size_t{6}}) {
    SCOPED_TRACE(::testing::Message() << "stride " << stride);
    const IntervalSet composed = compose_rows(consecutive, rec.poses, lin, options, stride, 4);
    const IntervalSet direct = build_intervals(rec.imu, rec.poses, lin, options, true, stride, 4);
    expect_same_rows(composed, direct);
    ASSERT_EQ(composed.rotation.size(), direct.rotation.size());
    for (size_t k = 0; k < direct.rotation.size(); ++k) {
      const RotationInterval &c = composed.rotation[k], &d = direct.rotation[k];
      EXPECT_LT(rel(c.dR, d.dR), 1e-9) << k;
      EXPECT_LT(rel(c.d_dR_d_bg, d.d_dR_d_bg), 1e-9) << k;
      EXPECT_LT(rel(c.R_cam_i_cam_j, d.R_cam_i_cam_j), 1e-12) << k;
      EXPECT_LT(rel(c.sqrt_information, d.sqrt_information), 1e-9) << k;
      EXPECT_LT(rel(c.w_i_radps, d.w_i_radps), 1e-12) << k;
      EXPECT_LT(rel(c.w_j_radps, d.w_j_radps), 1e-12) << k;
      EXPECT_EQ(c.gyro_bias_lin_radps, d.gyro_bias_lin_radps) << k;
      EXPECT_DOUBLE_EQ(c.tau_i_s, d.tau_i_s) << k;
      EXPECT_DOUBLE_EQ(c.tau_j_s, d.tau_j_s) << k;
    }
  }
}

// Rotation-only sets (step 1) keep no preintegrations: each rotation row carries its IMU window
// (ends, length, end rates), the same values as the preintegration of a full build.
TEST(RotationRows, CarryTheirImuWindowWithoutPreintegrations) {
  const Recording rec = record(sim::preset("full"));
  const SolverOptions options;
  const Step1State lin;
  const IntervalSet rotation_only = build_intervals(rec.imu, rec.poses, lin, options, false);
  const IntervalSet full = build_intervals(rec.imu, rec.poses, lin, options, true);
  EXPECT_TRUE(rotation_only.preintegrated.empty());
  ASSERT_EQ(rotation_only.rotation.size(), full.preintegrated.size());
  ASSERT_GT(full.preintegrated.size(), 50u);
  for (size_t k = 0; k < full.preintegrated.size(); ++k) {
    const RotationInterval& m = rotation_only.rotation[k];
    const Preintegrated& p = full.preintegrated[k];
    EXPECT_EQ(m.t_i_ns, p.t_i_ns);
    EXPECT_EQ(m.t_j_ns, p.t_j_ns);
    EXPECT_EQ(m.dt_s, p.dt_s);
    EXPECT_EQ(m.omega_i_radps, p.omega_i_radps);
    EXPECT_EQ(m.omega_j_radps, p.omega_j_radps);
    EXPECT_EQ(full.rotation[k].dt_s, p.dt_s);
  }
}

}  // namespace
}  // namespace camimu
