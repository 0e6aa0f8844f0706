#include "camimu/calib/information.hpp"

#include <ceres/crs_matrix.h>

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>

namespace camimu {

Information marginal_information(ceres::Problem& problem, const std::vector<GlobalBlock>& global,
                                 const std::vector<double*>& nuisance) {
  Information out;
  ceres::Problem::EvaluateOptions eo;
  int n_global = 0;
  for (const GlobalBlock& g : global) {
    eo.parameter_blocks.push_back(g.block);
    for (const auto& n : g.names) out.names.push_back(n);
    n_global += static_cast<int>(g.names.size());
  }
  for (double* b : nuisance) eo.parameter_blocks.push_back(b);
  double cost = 0;
  std::vector<double> residuals;
  ceres::CRSMatrix crs;
  problem.Evaluate(eo, &cost, &residuals, nullptr, &crs);
  out.weighted_sum_sq = 2.0 * cost;
  out.num_residuals = crs.num_rows;
  out.num_parameters = crs.num_cols;

  if (nuisance.empty()) {
    // Globals only: accumulate J^T J row by row (no sparse copies of a tall Jacobian).
    out.H = Eigen::MatrixXd::Zero(n_global, n_global);
    Eigen::VectorXd row(n_global);
    for (int r = 0; r < crs.num_rows; ++r) {
      row.setZero();
      for (int k = crs.rows[r]; k < crs.rows[r + 1]; ++k) row(crs.cols[k]) = crs.values[k];
      out.H.selfadjointView<Eigen::Lower>().rankUpdate(row);
    }
    out.H = out.H.selfadjointView<Eigen::Lower>();
    return out;
  }
  using SpMat = Eigen::SparseMatrix<double>;
  std::vector<Eigen::Triplet<double>> trip;
  trip.reserve(crs.values.size());
  for (int r = 0; r < crs.num_rows; ++r)
    for (int k = crs.rows[r]; k < crs.rows[r + 1]; ++k) trip.emplace_back(r, crs.cols[k], crs.values[k]);
  SpMat J(crs.num_rows, crs.num_cols);
  J.setFromTriplets(trip.begin(), trip.end());
  const SpMat Jt = J.transpose();
  const SpMat H = Jt * J;
  const int n_nuis = crs.num_cols - n_global;
  const Eigen::MatrixXd H_gg = Eigen::MatrixXd(H.topLeftCorner(n_global, n_global));
  if (n_nuis <= 0) {
    out.H = H_gg;
    return out;
  }
  const SpMat H_nn = H.bottomRightCorner(n_nuis, n_nuis);
  const Eigen::MatrixXd H_ng = Eigen::MatrixXd(H.bottomLeftCorner(n_nuis, n_global));
  Eigen::SimplicialLDLT<SpMat> ldlt(H_nn);
  if (ldlt.info() != Eigen::Success) {
    out.H = H_gg;  // nuisance singular: report without marginalisation (flagged by the caller)
    return out;
  }
  const Eigen::MatrixXd X = ldlt.solve(H_ng);
  out.H = H_gg - H_ng.transpose() * X;
  out.H = 0.5 * (out.H + out.H.transpose());
  return out;
}

Information stack_information(const Information& a, const Information& b) {
  Information out;
  out.H = Eigen::MatrixXd::Zero(a.H.rows() + b.H.rows(), a.H.cols() + b.H.cols());
  out.H.topLeftCorner(a.H.rows(), a.H.cols()) = a.H;
  out.H.bottomRightCorner(b.H.rows(), b.H.cols()) = b.H;
  out.names = a.names;
  out.names.insert(out.names.end(), b.names.begin(), b.names.end());
  out.weighted_sum_sq = a.weighted_sum_sq + b.weighted_sum_sq;
  out.num_residuals = a.num_residuals + b.num_residuals;
  out.num_parameters = a.num_parameters + b.num_parameters;
  return out;
}

}  // namespace camimu
