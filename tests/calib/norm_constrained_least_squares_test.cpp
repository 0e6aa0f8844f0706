// calib/norm_constrained_least_squares.hpp: least squares with |g| fixed, against a dense search
// over the sphere and the optimality conditions.
#include <gtest/gtest.h>

#include <Eigen/QR>
#include <cmath>
#include <random>

#include "camimu/calib/information.hpp"
#include "camimu/calib/norm_constrained_least_squares.hpp"
#include "camimu/core/errors.hpp"

namespace camimu {
namespace {

double cost(const Eigen::MatrixXd& A, const Eigen::VectorXd& b, const Eigen::VectorXd& y, const Eigen::Vector3d& g) {
  Eigen::VectorXd x(y.size() + 3);
  x << y, g;
  return (A * x - b).squaredNorm();
}

// The best cost over the sphere by a dense grid of directions, each refined by projected
// gradient steps on the reduced problem (y solved for every g).
double sphere_search(const Eigen::MatrixXd& A, const Eigen::VectorXd& b, double norm) {
  const Eigen::Index ny = A.cols() - 3;
  auto best_y = [&](const Eigen::Vector3d& g) {
    const Eigen::VectorXd rhs = b - A.rightCols(3) * g;
    return Eigen::VectorXd(A.leftCols(ny).colPivHouseholderQr().solve(rhs));
  };
  double best = INFINITY;
  for (int i = 0; i < 24; ++i)
    for (int j = 0; j < 48; ++j) {
      const double th = M_PI * (i + 0.5) / 24, ph = 2 * M_PI * j / 48;
      Eigen::Vector3d g =
          norm * Eigen::Vector3d(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th));
      for (int it = 0; it < 50; ++it) {
        const Eigen::VectorXd y = best_y(g);
        Eigen::VectorXd x(ny + 3);
        x << y, g;
        const Eigen::Vector3d grad = 2.0 * A.rightCols(3).transpose() * (A * x - b);
        const Eigen::Vector3d tangent = grad - grad.dot(g) / (norm * norm) * g;
        const double step = 0.5 / (A.rightCols(3).squaredNorm() + 1e-12);
        const Eigen::Vector3d next = norm * (g - step * tangent).normalized();
        if (cost(A, b, best_y(next), next) >= cost(A, b, y, g)) break;
        g = next;
      }
      best = std::min(best, cost(A, b, best_y(g), g));
    }
  return best;
}

TEST(NormConstrainedLeastSquares, GlobalMinimumOnTheSphere) {
  std::mt19937 rng(7);
  std::normal_distribution<double> n01(0.0, 1.0);
  for (int trial = 0; trial < 6; ++trial) {
    const int ny = 1 + trial % 4, rows = 30;
    Eigen::MatrixXd A(rows, ny + 3);
    Eigen::VectorXd b(rows);
    for (int r = 0; r < rows; ++r) {
      for (int c = 0; c < ny + 3; ++c) A(r, c) = n01(rng);
      b(r) = 5.0 * n01(rng);
    }
    const double norm = 9.81;
    const NormConstrainedSolution s =
        norm_constrained_least_squares(A.transpose() * A, A.transpose() * b, norm, Eigen::Vector3d(0, 0, -1));
    EXPECT_NEAR(s.g.norm(), norm, 1e-9 * norm);
    const double found = cost(A, b, s.y, s.g), searched = sphere_search(A, b, norm);
    // The search's refinement stops at a local minimum near each grid point; it can only be
    // worse than the global minimum, by its stopping tolerance at most.
    EXPECT_LE(found, searched * (1 + 1e-6) + 1e-9) << "trial " << trial;
    // y is optimal for the found g: the free unknowns' gradient vanishes.
    Eigen::VectorXd x(ny + 3);
    x << s.y, s.g;
    EXPECT_LT((A.leftCols(ny).transpose() * (A * x - b)).norm(), 1e-8 * (A.norm() * b.norm()));
  }
}

TEST(NormConstrainedLeastSquares, ExactDataGiveTheTruth) {
  // Consistent data with |g_true| = norm: the constrained and the free solution coincide (lambda 0).
  std::mt19937 rng(11);
  std::normal_distribution<double> n01(0.0, 1.0);
  Eigen::MatrixXd A(40, 7);
  for (int r = 0; r < 40; ++r)
    for (int c = 0; c < 7; ++c) A(r, c) = n01(rng);
  Eigen::VectorXd x_true(7);
  x_true << 0.7, 0.1, -0.2, 0.05, 0.3, -1.0, -9.75;
  x_true.tail<3>() *= 9.81 / x_true.tail<3>().norm();
  const Eigen::VectorXd b = A * x_true;
  const NormConstrainedSolution s =
      norm_constrained_least_squares(A.transpose() * A, A.transpose() * b, 9.81, Eigen::Vector3d(0, 0, -1));
  EXPECT_LT((s.g - x_true.tail<3>()).norm(), 1e-8);
  EXPECT_LT((s.y - x_true.head<4>()).norm(), 1e-8);
  EXPECT_NEAR(s.lambda, 0.0, 1e-6 * A.squaredNorm());
}

TEST(NormConstrainedLeastSquares, HardCaseFollowsTheHint) {
  // No y; H = diag(1, 2, 3), h along the second and third axes only and small: the minimum lies
  // at lambda = mu_1 with the first component making up the norm, on the hint's side.
  Eigen::MatrixXd N = Eigen::Vector3d(1, 2, 3).asDiagonal();
  Eigen::VectorXd r(3);
  r << 0, 0.5, 0.3;
  for (double side : {1.0, -1.0}) {
    const NormConstrainedSolution s = norm_constrained_least_squares(N, r, 2.0, Eigen::Vector3d(side, 0, 0));
    EXPECT_NEAR(s.g.norm(), 2.0, 1e-12);
    EXPECT_NEAR(s.lambda, 1.0, 1e-12);
    EXPECT_NEAR(s.g[1], 0.5 / (2 - 1), 1e-12);
    EXPECT_NEAR(s.g[2], 0.3 / (3 - 1), 1e-12);
    EXPECT_GT(side * s.g[0], 0);
  }
}

// Sizes that do not fit are a caller's bug (CAMIMU_CHECK, InternalError), not a wrong answer.
TEST(NormConstrainedLeastSquares, MismatchedSizesAreInternalErrors) {
  EXPECT_THROW(norm_constrained_least_squares(Eigen::MatrixXd::Identity(5, 4), Eigen::VectorXd::Zero(5), 9.81,
                                              Eigen::Vector3d::UnitZ()),
               InternalError);
  EXPECT_THROW(norm_constrained_least_squares(Eigen::MatrixXd::Identity(5, 5), Eigen::VectorXd::Zero(4), 9.81,
                                              Eigen::Vector3d::UnitZ()),
               InternalError);
  Information a, b;
  a.H = Eigen::MatrixXd::Identity(2, 2);
  a.names = {"x"};  // one name for two columns
  b.H = Eigen::MatrixXd::Identity(1, 1);
  b.names = {"y"};
  EXPECT_THROW(stack_information(a, b), InternalError);
  a.names.push_back("z");
  EXPECT_EQ(stack_information(a, b).names.size(), 3u);
}

}  // namespace
}  // namespace camimu
