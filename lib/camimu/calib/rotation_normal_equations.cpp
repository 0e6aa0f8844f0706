#include "camimu/calib/rotation_normal_equations.hpp"

#include <Eigen/Geometry>

namespace camimu {

void RotationNormalEquations::evaluate(bool with_jacobians) {
  if (have_cost_ && (!with_jacobians || have_jacobians_)) return;
  const Eigen::Quaterniond q(q_[3], q_[0], q_[1], q_[2]);
  const Eigen::Vector3d bg(bg_);
  const double off = off_[0], drift = drift_[0];
  if (tg_) {
    const Eigen::Matrix3d T_g = Eigen::Map<const Eigen::Matrix3d>(tg_);
    constexpr int N = kRotationDimGyroMatrix;
    sums_tg_ = sum_normal_equations<N>(intervals_.size(), threads_, [&](auto& ne, size_t k) {
      const RotationInterval& m = intervals_[k];
      if (!with_jacobians) {
        ne.template add_cost<3>(m.sqrt_information * rotation_residual_tg(m, q, bg, off, drift, T_g), loss_);
        return;
      }
      const RotationLinearisationTg t = linearise_rotation_tg(m, q, bg, off, drift, T_g);
      ne.template add<3>(t.residual, t.jacobian, loss_);
    });
    have_cost_ = true;
    have_jacobians_ = with_jacobians;
    return;
  }
  sums_ =
      sum_normal_equations<kRotationDim>(intervals_.size(), threads_, [&](auto& ne, size_t k) {
        const RotationInterval& m = intervals_[k];
        if (!with_jacobians) {
          ne.template add_cost<3>(m.sqrt_information * rotation_residual(m, q, bg, off, drift), loss_);
          return;
        }
        const RotationLinearisation t = linearise_rotation(m, q, bg, off, drift);
        ne.template add<3>(t.residual, t.jacobian, loss_);
      });
  have_cost_ = true;
  have_jacobians_ = with_jacobians;
}

void RotationNormalEquations::PrepareForEvaluation(bool evaluate_jacobians, bool new_evaluation_point) {
  if (new_evaluation_point) have_cost_ = have_jacobians_ = false;
  evaluate(evaluate_jacobians);
}

}  // namespace camimu
