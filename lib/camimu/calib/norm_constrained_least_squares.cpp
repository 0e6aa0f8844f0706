#include "camimu/calib/norm_constrained_least_squares.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cmath>

#include "camimu/core/errors.hpp"

namespace camimu {

NormConstrainedSolution norm_constrained_least_squares(const Eigen::MatrixXd& N, const Eigen::VectorXd& r, double norm,
                                                       const Eigen::Vector3d& hint) {
  CAMIMU_CHECK(N.rows() == N.cols() && N.rows() >= 3 && r.size() == N.rows(),
               "N must be square over (y, g) with g the last 3 rows, r of the same size");
  const Eigen::Index ny = N.rows() - 3;
  const Eigen::MatrixXd Nyy = N.topLeftCorner(ny, ny);
  const Eigen::MatrixXd Nyg = N.topRightCorner(ny, 3);
  const Eigen::LDLT<Eigen::MatrixXd> Nyy_ldlt(Nyy);
  const Eigen::MatrixXd Nyy_inv_Nyg = ny > 0 ? Eigen::MatrixXd(Nyy_ldlt.solve(Nyg)) : Eigen::MatrixXd(0, 3);
  const Eigen::VectorXd Nyy_inv_ry = ny > 0 ? Eigen::VectorXd(Nyy_ldlt.solve(r.head(ny))) : Eigen::VectorXd(0);
  const Eigen::Matrix3d H = N.bottomRightCorner<3, 3>() - Nyg.transpose() * Nyy_inv_Nyg;
  const Eigen::Vector3d h = r.tail<3>() - Nyg.transpose() * Nyy_inv_ry;

  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(0.5 * (H + H.transpose()));
  const Eigen::Vector3d mu = eig.eigenvalues();  // ascending
  const Eigen::Matrix3d Q = eig.eigenvectors();
  const Eigen::Vector3d c = Q.transpose() * h;
  auto g_at = [&](double lambda) {
    Eigen::Vector3d g = Eigen::Vector3d::Zero();
    for (int i = 0; i < 3; ++i)
      if (mu[i] - lambda > 0) g += c[i] / (mu[i] - lambda) * Q.col(i);
    return g;
  };
  // The hard case: with lambda = mu_1 the other components alone stay inside the sphere.
  const double scale = std::max(std::abs(mu[2]), 1e-300);
  NormConstrainedSolution out;
  const Eigen::Vector3d g_rest = g_at(mu[0]);  // the mu_1 term dropped (mu_1 - lambda = 0)
  if (std::abs(c[0]) <= 1e-12 * std::max(h.norm(), 1e-300) && g_rest.norm() <= norm) {
    const double along = std::sqrt(std::max(0.0, norm * norm - g_rest.squaredNorm()));
    const double side = Q.col(0).dot(hint) >= 0 ? 1.0 : -1.0;
    out.g = g_rest + side * along * Q.col(0);
    out.lambda = mu[0];
  } else {
    double lo = mu[0] - h.norm() / norm, hi = mu[0];
    // |g(lambda)| is monotone on (-inf, mu_1): bisect to the double precision of the bracket.
    for (int it = 0; it < 200 && hi - lo > 1e-15 * scale; ++it) {
      const double mid = 0.5 * (lo + hi);
      (g_at(mid).norm() < norm ? lo : hi) = mid;
    }
    out.lambda = lo;
    out.g = norm * g_at(lo).normalized();
  }
  out.y = ny > 0 ? Eigen::VectorXd(Nyy_inv_ry - Nyy_inv_Nyg * out.g) : Eigen::VectorXd(0);
  return out;
}

}  // namespace camimu
