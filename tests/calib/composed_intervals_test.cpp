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

}  // namespace
}  // namespace camimu
