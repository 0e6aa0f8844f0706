// Unit quaternion with a RIGHT, full-angle perturbation: q [+] d = q * Exp(d) (docs/math.md §2,
// pattern A). Eigen storage order [x, y, z, w]. Tangent d is a rotation vector in radians, so
// cost functions can compute tangent Jacobians d_r_d_phi and hand Ceres the ambient ones
//   d_r_d_q = d_r_d_phi * 4 P(q)^T,   P = PlusJacobian (4x3), P^T P = I/4,
// which reproduce d_r_d_phi exactly after Ceres multiplies by P.
#pragma once
#include <ceres/manifold.h>

#include <Eigen/Core>

namespace camimu {

class RightQuaternionManifold : public ceres::Manifold {
 public:
  int AmbientSize() const override { return 4; }
  int TangentSize() const override { return 3; }
  bool Plus(const double* x, const double* delta, double* x_plus_delta) const override;
  bool PlusJacobian(const double* x, double* jacobian) const override;
  bool Minus(const double* y, const double* x, double* y_minus_x) const override;
  bool MinusJacobian(const double* x, double* jacobian) const override;
};

// 4x3 PlusJacobian at q (rows x, y, z, w): 0.5 * [w -z y; z w -x; -y x w; -x -y -z].
Eigen::Matrix<double, 4, 3> right_quaternion_plus_jacobian(const double* q_xyzw);

// Ambient Jacobian (rows x 4, row-major) from a tangent one (rows x 3): J_tan * 4 P(q)^T.
template <int Rows>
Eigen::Matrix<double, Rows, 4, Eigen::RowMajor> lift_quaternion_jacobian(
    const Eigen::Matrix<double, Rows, 3>& d_r_d_phi, const double* q_xyzw) {
  return d_r_d_phi * 4.0 * right_quaternion_plus_jacobian(q_xyzw).transpose();
}

}  // namespace camimu
