// Linear least squares with the norm of part of the unknowns fixed: the gravity-norm constrained
// linear initialisation of step 2 (docs/math.md §4a).
#pragma once
#include <Eigen/Core>

namespace camimu {

struct NormConstrainedSolution {
  Eigen::VectorXd y;  // the free unknowns
  Eigen::Vector3d g;  // the constrained ones, |g| = norm
  double lambda = 0;  // the Lagrange multiplier (<= the smallest eigenvalue of the reduced matrix)
};

// Minimises || A [y; g] - b ||^2 subject to |g| = norm, given the normal equations
// N = A^T A and r = A^T b with g the last three unknowns. Eliminating y (N_yy invertible),
//   y(g) = N_yy^-1 (r_y - N_yg g),  cost(g) = g^T H g - 2 h^T g + const,
//   H = N_gg - N_gy N_yy^-1 N_yg,   h = r_g - N_gy N_yy^-1 r_y.
// The global minimum on the sphere solves (H - lambda I) g = h with H - lambda I positive
// semi-definite (the trust-region subproblem's optimality condition, More & Sorensen 1983): in
// H's eigenbasis (mu_1 <= mu_2 <= mu_3, c = Q^T h) g(lambda) = sum_i c_i / (mu_i - lambda) q_i,
// and |g(lambda)| rises monotonically from 0 to infinity on (-inf, mu_1), so the root of
// |g(lambda)| = norm is found by bisection on [mu_1 - |h| / norm, mu_1] (at the lower end each
// term is at most |h| / (|h| / norm)). When c_1 vanishes (the "hard case") g adds along q_1 what
// makes up the norm, on the side of `hint` (any direction the caller trusts, e.g. the mean
// specific force's gravity).
NormConstrainedSolution norm_constrained_least_squares(const Eigen::MatrixXd& N, const Eigen::VectorXd& r, double norm,
                                                       const Eigen::Vector3d& hint);

}  // namespace camimu
