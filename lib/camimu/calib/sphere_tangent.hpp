// The tangent basis of the gravity direction as the solver parametrises it (ceres::SphereManifold<3>,
// step 2's gravity block), for the analysis that expresses directions in that tangent.
#pragma once
#include <Eigen/Core>

namespace camimu {

// d Plus(u, delta) / d delta at delta = 0: 3 x 2, for a unit vector u.
Eigen::Matrix<double, 3, 2, Eigen::RowMajor> sphere_plus_jacobian(const Eigen::Vector3d& u);

}  // namespace camimu
