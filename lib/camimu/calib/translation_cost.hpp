// The step-2 translation residual of one camera interval as a Ceres cost (the residual and its
// Jacobians: calib/translation_residual.hpp, docs/math.md §4).
//
// A test oracle: the solve does not run it. It solves the velocities out and sums the reduced
// rows of linearise_translation (translation_residual.cpp) into one compressed block
// (velocity_elimination.hpp); the tests check that against a problem of one TranslationCost per
// interval with the velocities as parameters (velocity_elimination_test), TranslationCost against
// Ceres's GradientChecker and its AutoDiff twin (translation_cost_test, autodiff_twins_test), and
// the bench times it against the twin.
#pragma once
#include <ceres/sized_cost_function.h>

#include "camimu/calib/translation_residual.hpp"

namespace camimu {

// Blocks: q_imu_cam[4] (RightQuaternionManifold), gyro_bias[3], v_i[3], v_j[3],
// gravity_unit[3] (SphereManifold<3>), log_scale[1], p_imu_cam_m[3], accel_bias_mps2[3],
// accel_scale[3] (t_a, translation_residual.hpp).
class TranslationCost : public ceres::SizedCostFunction<6, 4, 3, 3, 3, 3, 1, 3, 3, 3> {
 public:
  explicit TranslationCost(const TranslationInterval& m) : m_(m) {}
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;

 private:
  TranslationInterval m_;
};

}  // namespace camimu
