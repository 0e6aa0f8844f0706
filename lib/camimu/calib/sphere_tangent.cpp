#include "camimu/calib/sphere_tangent.hpp"

#include <ceres/sphere_manifold.h>

namespace camimu {

Eigen::Matrix<double, 3, 2, Eigen::RowMajor> sphere_plus_jacobian(const Eigen::Vector3d& u) {
  ceres::SphereManifold<3> sphere;
  Eigen::Matrix<double, 3, 2, Eigen::RowMajor> J;
  sphere.PlusJacobian(u.data(), J.data());
  return J;
}

}  // namespace camimu
