// Information matrix of the estimated global parameters at the solution, in tangent space:
//   H = J^T J of the whitened (robust-reweighted) residuals, with nuisance blocks (per-frame
//   velocities) marginalised by the Schur complement  H_gg - H_gn H_nn^-1 H_ng.
// Its inverse is the covariance; its eigen-decomposition drives the observability analysis.
#pragma once
#include <ceres/problem.h>

#include <Eigen/Core>
#include <string>
#include <vector>

namespace camimu {

struct Information {
  Eigen::MatrixXd H;                // tangent, over `names`
  std::vector<std::string> names;   // one per tangent dimension, e.g. "rotation.x", "time_offset_s"
  double weighted_sum_sq = 0;       // sum of squared whitened residuals at the solution
  int num_residuals = 0;
  int num_parameters = 0;           // estimated tangent dimensions, nuisance included
};

struct GlobalBlock {
  double* block;
  std::vector<std::string> names;   // size = tangent size of the block
};

// Blocks that are constant in `problem` must not be listed.
Information marginal_information(ceres::Problem& problem, const std::vector<GlobalBlock>& global,
                                 const std::vector<double*>& nuisance);

// Information of two independent problems over disjoint parameters: H = diag(a.H, b.H), names
// and counts concatenated.
Information stack_information(const Information& a, const Information& b);

}  // namespace camimu
