// Central-difference Jacobians in a tangent space, for the math unit tests.
//
//   J(:, k) = (f(plus(x, +h e_k)) - f(plus(x, -h e_k))) / (2 h)
//
// f maps a point x (any type) to an Eigen vector; plus(x, d) moves x along the tangent vector d
// (a dynamic-size Eigen vector of length tangent_size). Use e.g.
//   plus = [](const Eigen::Quaterniond& q, const Eigen::VectorXd& d) { return q * lie::exp_q(d); }
// for a right rotation perturbation, or additive_plus for Euclidean blocks.
//
// Error of the estimate: truncation h^2/6 |f'''| plus rounding ~ eps |f| / h. With h = 1e-6 and
// |f| = O(1) that is ~1e-10 absolute, which sets the tolerances the tests use.
#pragma once
#include <Eigen/Core>
#include <cmath>

namespace camimu::test {

template <typename X, typename F, typename Plus>
Eigen::MatrixXd numeric_jacobian(const F& f, const Plus& plus, const X& x, int tangent_size, double h = 1e-6) {
  const Eigen::VectorXd f0 = f(x);
  Eigen::MatrixXd J(f0.size(), tangent_size);
  for (int k = 0; k < tangent_size; ++k) {
    Eigen::VectorXd d = Eigen::VectorXd::Zero(tangent_size);
    d(k) = h;
    const Eigen::VectorXd fp = f(plus(x, d));
    const Eigen::VectorXd fm = f(plus(x, Eigen::VectorXd(-d)));
    J.col(k) = (fp - fm) / (2.0 * h);
  }
  return J;
}

// x + d for Eigen vectors (x of fixed or dynamic size, same length as d).
struct AdditivePlus {
  template <typename V>
  V operator()(const V& x, const Eigen::VectorXd& d) const {
    V out = x;
    for (Eigen::Index i = 0; i < d.size(); ++i) out(i) += d(i);
    return out;
  }
};

// Relative Frobenius error |A - B| / max(|B|, floor). Plain loops over the coefficients: with
// mixed fixed/dynamic operands Eigen's vectorised difference trips GCC 12's -Warray-bounds.
template <typename A, typename B>
double relative_error(const Eigen::MatrixBase<A>& a, const Eigen::MatrixBase<B>& b, double floor = 1e-12) {
  double diff2 = 0.0, norm2 = 0.0;
  for (Eigen::Index r = 0; r < b.rows(); ++r)
    for (Eigen::Index c = 0; c < b.cols(); ++c) {
      const double d = a(r, c) - b(r, c);
      diff2 += d * d;
      norm2 += b(r, c) * b(r, c);
    }
  const double nb = std::sqrt(norm2);
  return std::sqrt(diff2) / (nb > floor ? nb : floor);
}

}  // namespace camimu::test
