// snapshot_solution (calib/step2_solve.hpp) copies every estimate of step 2's state: the length
// check and the held gyro stage start from it, so a block left behind starts them elsewhere
// (the IMU intrinsics' off-diagonal and gyro matrix were once left at identity).
#include <gtest/gtest.h>

#include <vector>

#include "camimu/calib/step2_solve.hpp"

namespace camimu {
namespace {

TEST(Step2Snapshot, CopiesEveryEstimate) {
  const std::vector<ImuSample> imu;
  const std::vector<StampedPose> poses;
  const Step1Result step1;
  const SolverOptions options;
  Step2Solve s(imu, poses, step1, options), t(imu, poses, step1, options);
  s.q[0] = 0.1, s.q[3] = 0.99, s.bg[1] = 0.002, s.off[0] = 0.01, s.drift[0] = 1e-5, s.log_scale[0] = -0.03;
  s.u = Eigen::Vector3d(0, 0.6, -0.8), s.p_bc = Eigen::Vector3d(0.1, 0.2, 0.3), s.ba = Eigen::Vector3d(0.01, 0, 0);
  s.ta = Eigen::Vector3d(1.02, 0.98, 1.0), s.ma = Eigen::Vector3d(0.004, -0.006, 0.005);
  s.tg << 0.99, 0.004, -0.003, -0.005, 1.015, 0.006, 0.007, -0.004, 1.02;
  s.v = {Eigen::Vector3d(1, 2, 3)};
  snapshot_solution(s, t);
  for (int k = 0; k < 4; ++k) EXPECT_EQ(t.q[k], s.q[k]);
  for (int k = 0; k < 3; ++k) EXPECT_EQ(t.bg[k], s.bg[k]);
  EXPECT_EQ(t.off[0], s.off[0]);
  EXPECT_EQ(t.drift[0], s.drift[0]);
  EXPECT_EQ(t.log_scale[0], s.log_scale[0]);
  EXPECT_EQ(t.u, s.u);
  EXPECT_EQ(t.p_bc, s.p_bc);
  EXPECT_EQ(t.ba, s.ba);
  EXPECT_EQ(t.ta, s.ta);
  EXPECT_EQ(t.ma, s.ma);
  EXPECT_EQ(t.tg, s.tg);
  EXPECT_EQ(t.v, s.v);
}

}  // namespace
}  // namespace camimu
