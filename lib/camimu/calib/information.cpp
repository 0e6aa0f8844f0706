#include "camimu/calib/information.hpp"

#include "camimu/calib/compressed_cost.hpp"

#include <ceres/cost_function.h>
#include <ceres/problem.h>

#include <map>
#include <stdexcept>

#include "camimu/core/errors.hpp"

namespace camimu {

// H = sum over residual blocks of J^T J (tangent, robustified, as Problem::Evaluate would give),
// accumulated block by block without forming the tall Jacobian.
Information information_at_solution(ceres::Problem& problem, const std::vector<GlobalBlock>& global) {
  Information out;
  std::map<const double*, int> column, width;  // a block's first column and its names
  int n = 0;
  for (const GlobalBlock& g : global) {
    column[g.block] = n;
    width[g.block] = static_cast<int>(g.names.size());
    for (const auto& name : g.names) out.names.push_back(name);
    n += static_cast<int>(g.names.size());
  }
  out.H = Eigen::MatrixXd::Zero(n, n);
  out.gradient = Eigen::VectorXd::Zero(n);
  out.num_parameters = n;
  std::vector<ceres::ResidualBlockId> ids;
  problem.GetResidualBlocks(&ids);
  std::vector<double*> blocks;
  std::vector<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> J_block;
  std::vector<double*> J_ptr;
  Eigen::MatrixXd J_row;
  std::vector<double> residuals;
  for (size_t r = 0; r < ids.size(); ++r) {
    problem.GetParameterBlocksForResidualBlock(ids[r], &blocks);
    const int m = problem.GetCostFunctionForResidualBlock(ids[r])->num_residuals();
    J_block.resize(blocks.size());
    J_ptr.assign(blocks.size(), nullptr);
    for (size_t b = 0; b < blocks.size(); ++b) {
      if (problem.IsParameterBlockConstant(blocks[b])) continue;
      CAMIMU_CHECK(column.count(blocks[b]), "a free parameter block is not listed");
      // The block's Jacobian fills exactly the columns its names label.
      CAMIMU_CHECK(problem.ParameterBlockTangentSize(blocks[b]) == width[blocks[b]],
                   "a block's tangent size differs from its names (" + std::to_string(width[blocks[b]]) + ")");
      J_block[b].resize(m, problem.ParameterBlockTangentSize(blocks[b]));
      J_ptr[b] = J_block[b].data();
    }
    residuals.resize(static_cast<size_t>(m));
    double cost = 0;
    // The first call runs the problem's evaluation callback (if any) at the current point.
    const bool ok = r == 0 ? problem.EvaluateResidualBlock(ids[r], true, &cost, residuals.data(), J_ptr.data())
                           : problem.EvaluateResidualBlockAssumingParametersUnchanged(ids[r], true, &cost,
                                                                                      residuals.data(), J_ptr.data());
    if (!ok) throw std::runtime_error("information_at_solution: a residual block failed to evaluate");
    J_row.setZero(m, n);
    for (size_t b = 0; b < blocks.size(); ++b)
      if (J_ptr[b]) J_row.middleCols(column[blocks[b]], J_block[b].cols()) = J_block[b];
    out.H.selfadjointView<Eigen::Lower>().rankUpdate(J_row.transpose());
    out.gradient += J_row.transpose() * Eigen::Map<const Eigen::VectorXd>(residuals.data(), m);
    out.weighted_sum_sq += 2.0 * cost;
    out.num_residuals += represented_residuals(*problem.GetCostFunctionForResidualBlock(ids[r]));
  }
  out.H = out.H.selfadjointView<Eigen::Lower>();
  return out;
}

Information stack_information(const Information& a, const Information& b) {
  for (const Information* x : {&a, &b})
    CAMIMU_CHECK(x->H.rows() == x->H.cols() && x->H.rows() == static_cast<Eigen::Index>(x->names.size()),
                 "an information block's H and names differ in size");
  Information out;
  out.H = Eigen::MatrixXd::Zero(a.H.rows() + b.H.rows(), a.H.cols() + b.H.cols());
  out.H.topLeftCorner(a.H.rows(), a.H.cols()) = a.H;
  out.H.bottomRightCorner(b.H.rows(), b.H.cols()) = b.H;
  out.gradient = Eigen::VectorXd::Zero(a.gradient.size() + b.gradient.size());
  out.gradient << a.gradient, b.gradient;
  out.names = a.names;
  out.names.insert(out.names.end(), b.names.begin(), b.names.end());
  out.weighted_sum_sq = a.weighted_sum_sq + b.weighted_sum_sq;
  out.num_residuals = a.num_residuals + b.num_residuals;
  out.num_parameters = a.num_parameters + b.num_parameters;
  return out;
}

}  // namespace camimu
