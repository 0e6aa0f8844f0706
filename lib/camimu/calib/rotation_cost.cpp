#include "camimu/calib/rotation_cost.hpp"

#include <Eigen/Geometry>

#include "camimu/calib/right_quaternion_manifold.hpp"

namespace camimu {

using Eigen::Matrix3d;
using Eigen::Vector3d;

bool RotationCost::Evaluate(double const* const* parameters, double* residuals, double** jacobians) const {
  const Eigen::Map<const Eigen::Quaterniond> q(parameters[0]);
  const Eigen::Map<const Vector3d> bg(parameters[1]);
  const double offset = parameters[2][0], drift = parameters[3][0];
  Eigen::Map<Vector3d> r(residuals);
  if (!jacobians) {
    r = m_.sqrt_information * rotation_residual(m_, q, bg, offset, drift);
    return true;
  }
  const RotationLinearisation t = linearise_rotation(m_, q, bg, offset, drift);
  r = t.residual;
  if (jacobians[0])
    Eigen::Matrix<double, 3, 4, Eigen::RowMajor>::Map(jacobians[0]) =
        lift_quaternion_jacobian<3>(Matrix3d(t.jacobian.leftCols<3>()), parameters[0]);
  if (jacobians[1]) Eigen::Matrix<double, 3, 3, Eigen::RowMajor>::Map(jacobians[1]) = t.jacobian.middleCols<3>(3);
  if (jacobians[2]) Vector3d::Map(jacobians[2]) = t.jacobian.col(6);
  if (jacobians[3]) Vector3d::Map(jacobians[3]) = t.jacobian.col(7);
  return true;
}

}  // namespace camimu
