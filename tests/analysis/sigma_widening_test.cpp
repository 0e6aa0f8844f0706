// Step 2's length-check widening (analysis/sigma_widening.hpp add_length_sensitivity) on numbers
// small enough to check by hand.
#include <gtest/gtest.h>

#include <cmath>

#include "camimu/analysis/sigma_widening.hpp"

namespace camimu {
namespace {

CalibrationResult result_with(const Eigen::Vector3d& p, const Eigen::Vector3d& sigma) {
  CalibrationResult r;
  r.p_imu_cam_m = p;
  r.sigma.translation_m = sigma;
  return r;
}

NeighbourLength neighbour(const Eigen::Vector3d& p, const Eigen::Vector3d& sigma) {
  NeighbourLength nb;
  nb.p_imu_cam_m = p;
  nb.sigma_p_m = sigma;
  return nb;
}

// s_i^2 = mean_n max(0, d^2 - sigma^2 - tau sigma_n^2): axis x differs by 5 against sigmas 1 and 2
// (s^2 = 25 - 1 - 4 = 20 from one neighbour, 0 from the other: mean 10); y and z agree within them.
TEST(SigmaWidening, LengthSensitivityIsTheSpreadBeyondBothSigmas) {
  CalibrationResult r = result_with(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 1, 1));
  Step2Interval chosen;
  chosen.neighbours = {neighbour(Eigen::Vector3d(5, 1, -2), Eigen::Vector3d(2, 2, 2)),
                       neighbour(Eigen::Vector3d(-1, 0, 0), Eigen::Vector3d(2, 2, 2))};
  add_length_sensitivity(chosen, r);
  EXPECT_NEAR(r.step2.length_sensitivity_m.x(), std::sqrt(10.0), 1e-12);
  EXPECT_EQ(r.step2.length_sensitivity_m.y(), 0.0);
  EXPECT_EQ(r.step2.length_sensitivity_m.z(), 0.0);
  EXPECT_NEAR(r.sigma.translation_m->x(), std::sqrt(11.0), 1e-12);
  EXPECT_EQ(r.sigma.translation_m->y(), 1.0);
}

// The neighbours' sigmas carry the chosen solve's correlation time: with tau = 4 on x the
// neighbour's 2 counts as 4, and d = 5 leaves 25 - 1 - 16 = 8.
TEST(SigmaWidening, NeighbourSigmasCarryTheCorrelationTime) {
  CalibrationResult r = result_with(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 1, 1));
  r.sigma.correlation_time["translation_m.x"] = 4.0;
  Step2Interval chosen;
  chosen.neighbours = {neighbour(Eigen::Vector3d(5, 0, 0), Eigen::Vector3d(2, 2, 2))};
  add_length_sensitivity(chosen, r);
  EXPECT_NEAR(r.step2.length_sensitivity_m.x(), std::sqrt(8.0), 1e-12);
}

// Free scale: the same on the scale; no neighbours (a configured length): nothing changes.
TEST(SigmaWidening, ScaleAndNoNeighbours) {
  CalibrationResult r = result_with(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 1, 1));
  r.scale = 1.0;
  r.sigma.scale = 0.01;
  Step2Interval chosen;
  NeighbourLength nb = neighbour(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 1, 1));
  nb.scale = 1.05;
  nb.sigma_scale = 0.02;
  chosen.neighbours = {nb};
  add_length_sensitivity(chosen, r);
  EXPECT_NEAR(r.step2.length_sensitivity_scale, std::sqrt(0.05 * 0.05 - 0.01 * 0.01 - 0.02 * 0.02), 1e-12);
  EXPECT_NEAR(*r.sigma.scale, std::sqrt(0.05 * 0.05 - 0.02 * 0.02), 1e-12);

  CalibrationResult q = result_with(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 2, 3));
  add_length_sensitivity(Step2Interval{}, q);
  EXPECT_EQ(*q.sigma.translation_m, Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(q.step2.length_sensitivity_m, Eigen::Vector3d::Zero());
}

}  // namespace
}  // namespace camimu
