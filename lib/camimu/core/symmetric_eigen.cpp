#include "camimu/core/symmetric_eigen.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

namespace camimu {

SymmetricEigen symmetric_eigen(const Eigen::MatrixXd& A) {
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(A);
  return {eig.eigenvalues(), eig.eigenvectors()};
}

Eigen::MatrixXd scaled_pseudo_inverse(const Eigen::MatrixXd& A) {
  const Eigen::Index n = A.rows();
  if (n == 0) return A;
  Eigen::VectorXd d(n);
  const double max_diag = std::max(A.diagonal().maxCoeff(), 1e-300);
  for (Eigen::Index i = 0; i < n; ++i) d(i) = A(i, i) > 1e-14 * max_diag ? 1.0 / std::sqrt(A(i, i)) : 0.0;
  const SymmetricEigen eig = symmetric_eigen(d.asDiagonal() * A * d.asDiagonal());
  const double lam_max = std::max(eig.values.maxCoeff(), 1e-300);
  Eigen::VectorXd inv(n);
  for (Eigen::Index k = 0; k < n; ++k)
    inv(k) = eig.values(k) > 1e-12 * lam_max ? 1.0 / eig.values(k) : 0.0;
  return d.asDiagonal() * eig.vectors * inv.asDiagonal() * eig.vectors.transpose() * d.asDiagonal();
}

}  // namespace camimu
