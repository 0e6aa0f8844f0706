// The step-1 rotation residual of one camera interval as a Ceres cost (the residual and its
// Jacobians: calib/rotation_residual.hpp, docs/math.md §1).
//
// A test oracle: the solve does not run it. It sums the same per-interval rows
// (linearise_rotation, rotation_residual.cpp) into one compressed block
// (rotation_normal_equations.hpp); the tests check that block against one RotationCost per
// interval (compressed_cost_test), RotationCost against numeric differences and its AutoDiff
// twin (rotation_cost_test, autodiff_twins_test), and the bench times it against the twin.
#pragma once
#include <ceres/sized_cost_function.h>

#include "camimu/calib/rotation_residual.hpp"

namespace camimu {

// Parameter blocks: q_imu_cam [x,y,z,w] (RightQuaternionManifold), gyro_bias_radps[3], time_offset_s[1],
// clock_drift[1] (dimensionless).
class RotationCost : public ceres::SizedCostFunction<3, 4, 3, 1, 1> {
 public:
  // Refers to `m` (no copy: one block per camera interval); `m` must outlive the cost.
  explicit RotationCost(const RotationInterval& m) : m_(m) {}
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;
  const RotationInterval& interval() const { return m_; }

 private:
  const RotationInterval& m_;
};

}  // namespace camimu
