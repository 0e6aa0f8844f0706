#include "camimu/calib/compressed_cost.hpp"

#include <algorithm>
#include <cmath>

#include "camimu/calib/right_quaternion_manifold.hpp"
#include "camimu/calib/rotation_normal_equations.hpp"
#include "camimu/core/symmetric_eigen.hpp"

namespace camimu {

void compress_normal_equations(const Eigen::MatrixXd& H, const Eigen::VectorXd& g, double F, double* residuals,
                               double* jacobian_row_major) {
  // D H D = V diag(lambda) V^T;  J_c = diag(sqrt(lambda)) V^T D^-1;  head = diag(1/sqrt(lambda)) V^T D g.
  const Eigen::Index n = H.rows();
  Eigen::VectorXd d(n);
  for (Eigen::Index i = 0; i < n; ++i) d(i) = H(i, i) > 0 ? 1.0 / std::sqrt(H(i, i)) : 1.0;
  const Eigen::MatrixXd S = d.asDiagonal() * H * d.asDiagonal();
  const SymmetricEigen eig = symmetric_eigen(S);
  const Eigen::VectorXd& lambda = eig.values;
  const Eigen::MatrixXd& V = eig.vectors;
  const double lambda_max = n > 0 ? lambda.maxCoeff() : 0.0;
  Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> J(jacobian_row_major, n + 1, n);
  Eigen::Map<Eigen::VectorXd> r(residuals, n + 1);
  J.setZero();
  r.setZero();
  const Eigen::VectorXd Dg = d.cwiseProduct(g);
  double head_sq = 0;
  for (Eigen::Index i = 0; i < n; ++i) {
    if (!(lambda(i) > 1e-14 * lambda_max)) continue;
    const double root = std::sqrt(lambda(i));
    J.row(i) = root * V.col(i).cwiseQuotient(d).transpose();
    r(i) = V.col(i).dot(Dg) / root;
    head_sq += r(i) * r(i);
  }
  r(n) = std::sqrt(std::max(0.0, F - head_sq));
}

template <int N>
bool CompressedCost<N>::Evaluate(double const* const* parameters, double* residuals, double** jacobians) const {
  const NormalEquations<N>& ne = *source_;
  if (!jacobians) {
    Eigen::Map<Eigen::Matrix<double, N + 1, 1>>(residuals).setZero();
    residuals[N] = std::sqrt(std::max(0.0, ne.F));
    return true;
  }
  Eigen::Matrix<double, N + 1, N, Eigen::RowMajor> J;
  compress_normal_equations(ne.H, ne.g, ne.F, residuals, J.data());
  if (jacobians[0])
    Eigen::Matrix<double, N + 1, 4, Eigen::RowMajor>::Map(jacobians[0]) =
        lift_quaternion_jacobian<N + 1>(Eigen::Matrix<double, N + 1, 3>(J.template leftCols<3>()), parameters[0]);
  int col = 3;
  const std::vector<int32_t>& sizes = parameter_block_sizes();
  for (size_t b = 1; b < sizes.size(); ++b) {
    if (jacobians[b])
      Eigen::Map<Eigen::Matrix<double, N + 1, Eigen::Dynamic, Eigen::RowMajor>>(jacobians[b], N + 1, sizes[b]) =
          J.middleCols(col, sizes[b]);
    col += sizes[b];
  }
  return true;
}

template class CompressedCost<kRotationDim>;
template class CompressedCost<16>;
template class CompressedCost<19>;
template class CompressedCost<kRotationDimGyroMatrix>;
template class CompressedCost<31>;

int represented_residuals(const ceres::CostFunction& cost) {
  if (const auto* c = dynamic_cast<const CompressedCost<kRotationDim>*>(&cost)) return c->represented_residuals();
  if (const auto* c = dynamic_cast<const CompressedCost<16>*>(&cost)) return c->represented_residuals();
  if (const auto* c = dynamic_cast<const CompressedCost<19>*>(&cost)) return c->represented_residuals();
  return cost.num_residuals();
}

}  // namespace camimu
