// The eigen-decomposition of a symmetric matrix: Eigen's SelfAdjointEigenSolver on MatrixXd,
// compiled in this one unit. Instantiated in each unit that used it, it cost about 5 s of CPU per
// unit in a clean build (docs/performance.md, thirteenth round).
#pragma once
#include <Eigen/Core>

namespace camimu {

struct SymmetricEigen {
  Eigen::VectorXd values;   // ascending
  Eigen::MatrixXd vectors;  // column k is the unit eigenvector of values(k)
};

SymmetricEigen symmetric_eigen(const Eigen::MatrixXd& A);

// Pseudo-inverse of a symmetric positive semi-definite matrix, Jacobi-scaled (D A D, D =
// diag(A)^-1/2) so that the relative eigenvalue cutoff (1e-12 of the largest) is independent of
// the units.
Eigen::MatrixXd scaled_pseudo_inverse(const Eigen::MatrixXd& A);

}  // namespace camimu
