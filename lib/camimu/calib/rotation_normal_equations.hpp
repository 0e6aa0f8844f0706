// The step-1 rotation residuals of all camera intervals as one Ceres block: a CompressedCost<8>
// (columns: R_imu_cam tangent 3, gyro bias 3, time offset 1, clock drift 1) fed by this EvaluationCallback,
// which sums the intervals' robust normal equations at every new evaluation point
// (compressed_cost.hpp). Per interval: r = L e, d_r_d_x = L d_e_d_x (rotation_residual.hpp).
#pragma once
#include <ceres/evaluation_callback.h>
#include <ceres/loss_function.h>

#include <vector>

#include "camimu/calib/compressed_cost.hpp"
#include "camimu/calib/rotation_residual.hpp"

namespace camimu {

constexpr int kRotationDim = 8;  // RotationLinearisation's columns

class RotationNormalEquations : public ceres::EvaluationCallback {
 public:
  // All pointers must outlive the callback; `loss` (may be null) applies per interval.
  RotationNormalEquations(const std::vector<RotationInterval>& intervals, const double* q_xyzw, const double* gyro_bias,
                          const double* time_offset, const double* clock_drift, const ceres::LossFunction* loss,
                          int threads = 1)
      : intervals_(intervals),
        q_(q_xyzw),
        bg_(gyro_bias),
        off_(time_offset),
        drift_(clock_drift),
        loss_(loss),
        threads_(threads) {}

  void PrepareForEvaluation(bool evaluate_jacobians, bool new_evaluation_point) override;
  // Sums at the current parameter values.
  void evaluate(bool with_jacobians);
  const NormalEquations<kRotationDim>& normal_equations() const { return sums_; }
  // With the gyro correction T_g (9 doubles, column-major) free too: the sums then have its
  // columns after the 8 (rotation_residual.hpp) and normal_equations() is not filled.
  void set_gyro_correction(const double* T_g) { tg_ = T_g; }
  const double* gyro_correction() const { return tg_; }
  const NormalEquations<kRotationDimGyroMatrix>& normal_equations_tg() const { return sums_tg_; }

 private:
  const std::vector<RotationInterval>& intervals_;
  const double *q_, *bg_, *off_, *drift_;
  const ceres::LossFunction* loss_;
  int threads_;
  const double* tg_ = nullptr;
  NormalEquations<kRotationDim> sums_;
  NormalEquations<kRotationDimGyroMatrix> sums_tg_;
  bool have_cost_ = false, have_jacobians_ = false;
};

}  // namespace camimu
