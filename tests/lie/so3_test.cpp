// SO(3) helpers (lib/camimu/lie/so3.hpp) against closed forms, series, numeric derivatives and the
// identities of docs/math.md §0.
#include "camimu/lie/so3.hpp"

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include "support/numeric_jacobian.hpp"

namespace {

using camimu::lie::Mat3;
using camimu::lie::Vec3;
namespace lie = camimu::lie;
using camimu::test::numeric_jacobian;
using camimu::test::relative_error;

constexpr double kPi = 3.14159265358979323846;

Vec3 random_unit(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Vec3 v(n(rng), n(rng), n(rng));
  return v.normalized();
}

// Taylor series sum_n (-K)^n / (n+1)!  = J_r(phi), summed to convergence (|phi| <= 2 here).
Mat3 right_jacobian_series(const Vec3& phi) {
  const Mat3 K = lie::hat(phi);
  Mat3 sum = Mat3::Identity(), term = Mat3::Identity();
  for (int n = 1; n < 40; ++n) {
    term = term * (-K) / static_cast<double>(n + 1);
    sum += term;
  }
  return sum;
}

// Series of Exp: sum K^n / n!.
Mat3 exp_series(const Vec3& phi) {
  const Mat3 K = lie::hat(phi);
  Mat3 sum = Mat3::Identity(), term = Mat3::Identity();
  for (int n = 1; n < 40; ++n) {
    term = term * K / static_cast<double>(n);
    sum += term;
  }
  return sum;
}

// Series of J_r^-1 to 6th order: I + K/2 + K^2/12 - K^4/720 + K^6/30240 (Bernoulli numbers).
Mat3 right_jacobian_inverse_series(const Vec3& phi) {
  const Mat3 K = lie::hat(phi);
  const Mat3 K2 = K * K;
  return Mat3::Identity() + 0.5 * K + K2 / 12.0 - K2 * K2 / 720.0 + K2 * K2 * K2 / 30240.0;
}

TEST(So3, ExpLogRoundTripOverAngles) {
  std::mt19937_64 rng(11);
  const std::vector<double> angles = {0.0, 1e-9, 1e-6, 1e-3, 1.0, kPi - 1e-6};
  for (double theta : angles) {
    for (int trial = 0; trial < 20; ++trial) {
      const Vec3 phi = theta * random_unit(rng);
      const Vec3 back = lie::log(lie::exp(phi));
      const Vec3 back_q = lie::log_q(lie::exp_q(phi));
      // Relative accuracy: the quaternion route loses nothing at small angles (vec part ~ phi/2 is
      // exact to eps); near pi the matrix->quaternion step has ~eps/|w| error in the axis part, with
      // |w| = sin(1e-6/2) that is 2e-10 relative, so 1e-9 there and 1e-12 elsewhere.
      const double tol = (theta > 3.0 ? 1e-9 : 1e-12) * std::max(theta, 1e-300);
      EXPECT_LE((back - phi).norm(), tol) << "theta " << theta;
      EXPECT_LE((back_q - phi).norm(), 1e-12 * std::max(theta, 1e-300)) << "theta " << theta;
      // And back again.
      EXPECT_LE((lie::exp(back) - lie::exp(phi)).norm(), 1e-14);
    }
  }
}

TEST(So3, LogOfPiRotationHasAnglePiAndEitherAxisSign) {
  std::mt19937_64 rng(12);
  for (int trial = 0; trial < 50; ++trial) {
    const Vec3 n = random_unit(rng);
    const Mat3 R = lie::exp(kPi * n);
    const Vec3 phi = lie::log(R);
    // Angle pi to rounding (cos/sin of pi evaluated in double: error ~1e-15).
    EXPECT_NEAR(phi.norm(), kPi, 1e-9);
    // Axis +n or -n (both are valid logs of a pi rotation).
    const double err = std::min((phi.normalized() - n).norm(), (phi.normalized() + n).norm());
    EXPECT_LE(err, 1e-7);
    EXPECT_LE((lie::exp(phi) - R).norm(), 1e-12);
    const Vec3 phi_q = lie::log_q(lie::exp_q(kPi * n));
    EXPECT_NEAR(phi_q.norm(), kPi, 1e-12);
  }
}

TEST(So3, ExpQMatchesExp) {
  std::mt19937_64 rng(13);
  for (double theta : {0.0, 1e-9, 1e-7, 1e-3, 0.5, 2.0, kPi}) {
    for (int trial = 0; trial < 10; ++trial) {
      const Vec3 phi = theta * random_unit(rng);
      // Both are evaluated from cos/sin to rounding: 1e-14 absolute on unit-norm entries.
      EXPECT_LE((lie::exp_q(phi).toRotationMatrix() - lie::exp(phi)).norm(), 1e-14) << theta;
      EXPECT_NEAR(lie::exp_q(phi).norm(), 1.0, 1e-15);
      EXPECT_LE((lie::exp(phi) - exp_series(phi)).norm(), 1e-13) << theta;
    }
  }
}

TEST(So3, RightJacobianMatchesSeriesAndNumericDerivative) {
  std::mt19937_64 rng(14);
  for (double theta : {1e-7, 1e-4, 0.1, 1.0, 2.0, 3.0}) {
    for (int trial = 0; trial < 10; ++trial) {
      const Vec3 phi = theta * random_unit(rng);
      const Mat3 Jr = lie::right_jacobian(phi);
      // Series converges to rounding for |phi| <= 3 (40 terms: 3^40/41! ~ 1e-31).
      EXPECT_LE((Jr - right_jacobian_series(phi)).norm(), 1e-12) << theta;
      // Exp(phi + d) = Exp(phi) Exp(J_r(phi) d) + O(d^2): J_r is the derivative of
      // g(d) = Log(Exp(phi)^T Exp(phi + d)) at 0. Central differences with h = 1e-6: error ~1e-10.
      const Mat3 R0t = lie::exp(phi).transpose();
      auto g = [&](const Vec3& p) -> Eigen::VectorXd { return lie::log(R0t * lie::exp(p)); };
      const Eigen::MatrixXd Jn = numeric_jacobian(g, camimu::test::AdditivePlus(), phi, 3);
      EXPECT_LE((Jn - Jr).norm(), 1e-8) << theta;
    }
  }
}

TEST(So3, InverseAndLeftJacobians) {
  std::mt19937_64 rng(15);
  for (double theta : {0.0, 1e-8, 1e-5, 1e-3, 0.3, 1.0, 2.5, 3.0}) {
    for (int trial = 0; trial < 10; ++trial) {
      const Vec3 phi = theta * random_unit(rng);
      const Mat3 Jr = lie::right_jacobian(phi), Jr_inv = lie::right_jacobian_inverse(phi);
      // cond(J_r) <= ~ theta / (2 sin(theta/2)) = 1.5 at theta 3: products exact to ~1e-13.
      EXPECT_LE((Jr * Jr_inv - Mat3::Identity()).norm(), 1e-12) << theta;
      EXPECT_LE((Jr_inv * Jr - Mat3::Identity()).norm(), 1e-12) << theta;
      EXPECT_LE((lie::left_jacobian(phi) - Jr.transpose()).norm(), 1e-15) << theta;
      EXPECT_LE((lie::left_jacobian_inverse(phi) - Jr_inv.transpose()).norm(), 1e-15) << theta;
      // J_r phi = phi, Exp(-phi) - I = -J_r phi^ (docs/math.md §0).
      EXPECT_LE((Jr * phi - phi).norm(), 1e-15);
      EXPECT_LE((-Jr * lie::hat(phi) - (lie::exp(-phi) - Mat3::Identity())).norm(), 1e-14);
    }
  }
}

// Log(Exp(phi) Exp(d)) = phi + J_r^-1(phi) d + O(|d|^2): the remainder shrinks 100x when d
// shrinks 10x. The seed's J_r(phi)^T in place of J_r^-1 leaves a first-order remainder instead.
TEST(So3, LogOfProductIsFirstOrderInJrInverse) {
  std::mt19937_64 rng(16);
  for (double theta : {0.3, 1.0, 2.0}) {
    const Vec3 phi = theta * random_unit(rng);
    const Vec3 dir = random_unit(rng);
    auto remainder = [&](double eps, const Mat3& J) {
      const Vec3 d = eps * dir;
      return (lie::log(lie::exp(phi) * lie::exp(d)) - phi - J * d).norm();
    };
    const Mat3 Jr_inv = lie::right_jacobian_inverse(phi);
    const double r3 = remainder(1e-3, Jr_inv), r4 = remainder(1e-4, Jr_inv);
    EXPECT_LE(r3, 1e-6);  // O(d^2) with a coefficient < 1 at these angles
    EXPECT_GT(r3 / r4, 50.0);
    EXPECT_LT(r3 / r4, 200.0);
    const Mat3 JrT = lie::right_jacobian(phi).transpose();
    const double s3 = remainder(1e-3, JrT), s4 = remainder(1e-4, JrT);
    EXPECT_GT(s3 / s4, 5.0);  // first order: ratio 10
    EXPECT_LT(s3 / s4, 20.0);
    // Left version: Log(Exp(d) Exp(phi)) = phi + J_l^-1(phi) d.
    const Vec3 d = 1e-4 * dir;
    EXPECT_LE((lie::log(lie::exp(d) * lie::exp(phi)) - phi - lie::left_jacobian_inverse(phi) * d).norm(), 1e-7);
  }
}

// Closed forms in long double (64-bit mantissa): their cancellation at t = 1e-3 costs
// ~1e-19 / t^2 relative on the t^2 terms, i.e. < 1e-16 absolute on the matrices.
using Mat3L = Eigen::Matrix<long double, 3, 3>;
Mat3L hat_ld(const Vec3& v) {
  Mat3L m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}
Eigen::Matrix3d exp_ld(const Vec3& phi) {
  const long double t = std::sqrt(static_cast<long double>(phi.squaredNorm()));
  const Mat3L K = hat_ld(phi);
  return (Mat3L::Identity() + std::sin(t) / t * K + (1 - std::cos(t)) / (t * t) * K * K).cast<double>();
}
Eigen::Matrix3d right_jacobian_ld(const Vec3& phi) {
  const long double t = std::sqrt(static_cast<long double>(phi.squaredNorm()));
  const Mat3L K = hat_ld(phi);
  return (Mat3L::Identity() - (1 - std::cos(t)) / (t * t) * K + (t - std::sin(t)) / (t * t * t) * K * K).cast<double>();
}
Eigen::Matrix3d right_jacobian_inverse_ld(const Vec3& phi) {
  const long double t = std::sqrt(static_cast<long double>(phi.squaredNorm()));
  const Mat3L K = hat_ld(phi);
  const long double c = 1 / (t * t) - (1 + std::cos(t)) / (2 * t * std::sin(t));
  return (Mat3L::Identity() + 0.5L * K + c * K * K).cast<double>();
}

// Below theta = 0.01 exp, exp_q, J_r and J_r^-1 use their series through theta^6 (truncation
// < 1e-21 relative); above, the double closed forms, whose cancellation in t - sin t at 0.01
// (measured: 2e-15 absolute on J_r) is what the series avoid. Points inside the series range must
// match long-double closed forms to 1e-15 (a few eps on entries <= 1), points above to 1e-14, so
// the branch is exact and continuous. log_q switches at |q.vec| = 1e-8 (theta = 2e-8).
TEST(So3, SmallAngleBranchesAreContinuousWithClosedForms) {
  std::mt19937_64 rng(17);
  for (int trial = 0; trial < 10; ++trial) {
    const Vec3 n = random_unit(rng);
    for (double theta : {1e-3, 4e-3, 0.01 * (1.0 - 1e-6), 0.01 * (1.0 + 1e-6), 0.03}) {
      const Vec3 phi = theta * n;
      const double tol = theta < 0.01 ? 1e-15 : 1e-14;
      EXPECT_LE((lie::exp(phi) - exp_ld(phi)).cwiseAbs().maxCoeff(), tol) << theta;
      EXPECT_LE((lie::right_jacobian(phi) - right_jacobian_ld(phi)).cwiseAbs().maxCoeff(), tol) << theta;
      EXPECT_LE((lie::right_jacobian_inverse(phi) - right_jacobian_inverse_ld(phi)).cwiseAbs().maxCoeff(), tol)
          << theta;
      const Eigen::Quaterniond q = lie::exp_q(phi);
      const long double h = 0.5L * static_cast<long double>(theta);
      EXPECT_NEAR(q.w(), static_cast<double>(std::cos(h)), 1e-16) << theta;
      EXPECT_LE((q.vec() - static_cast<double>(std::sin(h) / static_cast<long double>(theta)) * phi).norm(), 1e-17)
          << theta;
    }
    // Tiny angles: the series still give the first-order forms.
    const Vec3 tiny = 1e-9 * n;
    EXPECT_LE((lie::exp(tiny) - exp_series(tiny)).norm(), 1e-18);
    EXPECT_LE((lie::right_jacobian(tiny) - right_jacobian_series(tiny)).norm(), 1e-18);
    EXPECT_LE((lie::right_jacobian_inverse(tiny) - right_jacobian_inverse_series(tiny)).norm(), 1e-18);
    EXPECT_NEAR(lie::exp_q(tiny).w(), std::cos(0.5e-9), 1e-16);
    EXPECT_LE((lie::exp_q(tiny).vec() - 0.5 * tiny).norm(), 1e-22);  // sin(t/2)/t - 1/2 ~ t^2/48
    // log_q switches at |vec| = 1e-8: compare against 2 atan2(s, w) / s * vec on both sides.
    for (double f : {1.0 - 1e-6, 1.0 + 1e-6}) {
      const double s = 1e-8 * f;
      const double theta = 2.0 * std::atan2(s, std::sqrt(1.0 - s * s));
      Eigen::Quaterniond q(std::sqrt(1.0 - s * s), s * n.x(), s * n.y(), s * n.z());
      EXPECT_LE((lie::log_q(q) - theta * n).norm(), 1e-22);
    }
  }
}

TEST(So3, AdjointIdentities) {
  std::mt19937_64 rng(18);
  for (int trial = 0; trial < 20; ++trial) {
    const Mat3 R = lie::exp(2.0 * random_unit(rng));
    const Vec3 phi = 1.3 * random_unit(rng);
    EXPECT_LE((R * lie::exp(phi) * R.transpose() - lie::exp(R * phi)).norm(), 1e-14);
    EXPECT_LE((lie::right_jacobian(R * phi) - R * lie::right_jacobian(phi) * R.transpose()).norm(), 1e-14);
  }
}

// The templated functions (for ceres::Jet) against the double overloads the library runs: the
// double instantiation returns the same bits, in the series branches (|phi| < 0.01, log_q's
// |vec| < 1e-8) and the closed forms, at random axes. The overloads forward to the templates
// now; this keeps a double path written apart from them (as before 2026-12-24) from drifting.
template <typename A, typename B>
bool same_bits(const A& a, const B& b) {
  return sizeof(a) == sizeof(b) && std::memcmp(&a, &b, sizeof(a)) == 0;
}

TEST(So3, DoubleInstantiationOfTheTemplatesGivesTheSameBits) {
  std::mt19937_64 rng(19);
  int checked = 0;
  for (double theta : {0.0, 1e-12, 3e-9, 1e-6, 5e-3, 0.0099999, 0.01, 0.3, 2.0, kPi - 1e-7}) {
    for (int trial = 0; trial < 8; ++trial) {
      const Vec3 phi = theta * random_unit(rng);
      const Mat3 R = lie::exp(phi);
      EXPECT_TRUE(same_bits(lie::hat<double>(phi), lie::hat(phi)));
      EXPECT_TRUE(same_bits(lie::vee<double>(R), lie::vee(R)));
      EXPECT_TRUE(same_bits(lie::exp_q<double>(phi).coeffs(), lie::exp_q(phi).coeffs())) << theta;
      EXPECT_TRUE(same_bits(lie::exp<double>(phi), R)) << theta;
      EXPECT_TRUE(same_bits(lie::log<double>(R), lie::log(R))) << theta;
      EXPECT_TRUE(same_bits(lie::log_q<double>(lie::exp_q(phi)), lie::log_q(lie::exp_q(phi)))) << theta;
      EXPECT_TRUE(same_bits(lie::right_jacobian<double>(phi), lie::right_jacobian(phi))) << theta;
      EXPECT_TRUE(same_bits(lie::right_jacobian_inverse<double>(phi), lie::right_jacobian_inverse(phi))) << theta;
      EXPECT_TRUE(same_bits(lie::left_jacobian<double>(phi), lie::left_jacobian(phi))) << theta;
      EXPECT_TRUE(same_bits(lie::left_jacobian_inverse<double>(phi), lie::left_jacobian_inverse(phi))) << theta;
      ++checked;
    }
  }
  EXPECT_EQ(checked, 80);
}

// Jets through the templates, in both branches and at exactly zero angle (no sqrt there, so the
// derivatives stay finite): with R(phi) = Exp(phi), R^T dR/dphi_k = (J_r(phi) e_k)^ (docs/math.md
// §0), and Log(Exp(phi)) = phi has the identity as its derivative (|phi| < pi).
TEST(So3, JetsDifferentiateExpAndLogInBothBranches) {
  using J = ceres::Jet<double, 3>;
  std::mt19937_64 rng(20);
  for (double theta : {0.0, 1e-9, 1e-4, 5e-3, 0.02, 0.7, 2.5}) {
    const Vec3 phi = theta * random_unit(rng);
    lie::Vec3T<J> phi_j;
    for (int k = 0; k < 3; ++k) phi_j(k) = J(phi(k), k);
    const lie::Mat3T<J> R_j = lie::exp<J>(phi_j);
    const lie::Vec3T<J> log_j = lie::log<J>(R_j);
    Mat3 R, d_log_d_phi, d_exp_d_phi;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) R(r, c) = R_j(r, c).a;
    for (int k = 0; k < 3; ++k) {
      Mat3 dR;
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) dR(r, c) = R_j(r, c).v(k);
      d_exp_d_phi.col(k) = lie::vee(Mat3(R.transpose() * dR));
      for (int r = 0; r < 3; ++r) d_log_d_phi(r, k) = log_j(r).v(k);
    }
    EXPECT_TRUE(same_bits(R, lie::exp(phi))) << theta;
    EXPECT_LE((d_exp_d_phi - lie::right_jacobian(phi)).cwiseAbs().maxCoeff(), 1e-13) << theta;
    EXPECT_LE((d_log_d_phi - Mat3::Identity()).cwiseAbs().maxCoeff(), 1e-9) << theta;
  }
}

}  // namespace
