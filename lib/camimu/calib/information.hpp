// Information matrix of the estimated global parameters at the solution, in tangent space:
//   H = J^T J of the whitened (robust-reweighted) residuals. Step 2's per-frame velocities never
//   appear: they are solved out exactly (velocity_elimination.hpp), so its J^T J already is the
//   Schur complement H_gg - H_gv H_vv^-1 H_vg.
// Its inverse is the covariance; its eigen-decomposition drives the observability analysis.
#pragma once
#include <Eigen/Core>
#include <algorithm>
#include <string>
#include <vector>

namespace ceres {
class Problem;
}  // namespace ceres

namespace camimu {

struct Information {
  Eigen::MatrixXd H;               // tangent, over `names`
  Eigen::VectorXd gradient;        // J^T r (tangent, robustified as H): -H^+ gradient is the Gauss-Newton step
  std::vector<std::string> names;  // one per tangent dimension, e.g. "rotation.x", "time_offset_s"
  double weighted_sum_sq = 0;      // sum of squared whitened residuals at the solution
  int num_residuals = 0;
  int num_parameters = 0;  // estimated tangent dimensions, eliminated velocities included
};

struct GlobalBlock {
  double* block;
  std::vector<std::string> names;  // size = tangent size of the block
};

// Every free parameter block of `problem` must be listed; constant ones must not be.
Information information_at_solution(ceres::Problem& problem, const std::vector<GlobalBlock>& global);

// The variance factor f = max(1, chi^2 / dof): the whitened residuals' level over the expected
// one (1 without redundancy); sigmas are sqrt(f (H^+)_ii).
inline double variance_factor(const Information& info) {
  const int dof = info.num_residuals - info.num_parameters;
  return dof > 0 ? std::max(1.0, info.weighted_sum_sq / dof) : 1.0;
}

// Information of two independent problems over disjoint parameters: H = diag(a.H, b.H), names
// and counts concatenated.
Information stack_information(const Information& a, const Information& b);

}  // namespace camimu
