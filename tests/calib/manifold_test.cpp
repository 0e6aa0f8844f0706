// RightQuaternionManifold (docs/math.md §2, pattern A): q [+] d = q * Exp(d), full angle, right.
//
// The invariants Ceres's EXPECT_THAT_MANIFOLD_INVARIANTS_HOLD checks (ceres/manifold_test_utils.h)
// are re-implemented below, because that header needs gmock (its MATCHER_P macros reference
// testing::internal::FormatMatcherDescription from libgmock), and the test build links only
// gtest. When the build links gmock, define CAMIMU_HAVE_GMOCK to run Ceres's own macro as well.
#include "camimu/calib/right_quaternion_manifold.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>
#include <vector>

#ifdef CAMIMU_HAVE_GMOCK
#include <ceres/manifold_test_utils.h>
#endif

#include "camimu/lie/so3.hpp"
#include "support/numeric_jacobian.hpp"
#include "support/random.hpp"

namespace {

using camimu::RightQuaternionManifold;
using Eigen::Matrix;
using Eigen::Quaterniond;
using Eigen::Vector3d;
using Eigen::Vector4d;
namespace lie = camimu::lie;

using camimu::test::random_vec;

Quaterniond random_quaternion(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Quaterniond q(n(rng), n(rng), n(rng), n(rng));
  return q.normalized();
}

// The test points: identity, near identity, and random quaternions (both hemispheres).
std::vector<Quaterniond> test_points() {
  std::mt19937_64 rng(21);
  std::vector<Quaterniond> pts = {Quaterniond::Identity(), lie::exp_q(Vector3d(1e-7, -2e-7, 3e-8)),
                                  lie::exp_q(Vector3d(1e-3, 2e-3, -1e-3))};
  for (int i = 0; i < 10; ++i) pts.push_back(random_quaternion(rng));
  return pts;
}

Vector4d plus(const RightQuaternionManifold& m, const Vector4d& x, const Vector3d& d) {
  Vector4d out;
  EXPECT_TRUE(m.Plus(x.data(), d.data(), out.data()));
  return out;
}
Vector3d minus(const RightQuaternionManifold& m, const Vector4d& y, const Vector4d& x) {
  Vector3d out;
  EXPECT_TRUE(m.Minus(y.data(), x.data(), out.data()));
  return out;
}

// The same invariants as ceres's EXPECT_THAT_MANIFOLD_INVARIANTS_HOLD(manifold, x, delta, y, tol):
// x [+] 0 = x; x [-] x = 0; PlusJacobian and MinusJacobian equal numeric derivatives of Plus(x, .)
// at 0 and Minus(., x) at x; (x [+] d) [-] x = d; x [+] (y [-] x) = y (up to the quaternion sign);
// MinusJacobian * PlusJacobian = I; RightMultiplyByPlusJacobian equals the product.
void expect_manifold_invariants(const RightQuaternionManifold& m, const Vector4d& x, const Vector3d& delta,
                                const Vector4d& y, double tol) {
  EXPECT_LE((plus(m, x, Vector3d::Zero()) - x).norm(), tol);
  EXPECT_LE(minus(m, x, x).norm(), tol);

  Matrix<double, 4, 3, Eigen::RowMajor> P;
  ASSERT_TRUE(m.PlusJacobian(x.data(), P.data()));
  auto f_plus = [&](const Vector3d& d) -> Eigen::VectorXd { return plus(m, x, d); };
  const Eigen::MatrixXd Pn =
      camimu::test::numeric_jacobian(f_plus, camimu::test::AdditivePlus(), Vector3d::Zero().eval(), 3);
  EXPECT_LE((Pn - P).norm(), tol) << "PlusJacobian";

  Matrix<double, 3, 4, Eigen::RowMajor> Mj;
  ASSERT_TRUE(m.MinusJacobian(x.data(), Mj.data()));
  // Minus(., x) differentiated at y = x in all 4 ambient directions, as ceres does. Minus is
  // invariant to the scale of y, so the radial column is 0, as is 4 P^T x.
  auto f_minus = [&](const Vector4d& yy) -> Eigen::VectorXd { return minus(m, yy, x); };
  const Eigen::MatrixXd Mn = camimu::test::numeric_jacobian(f_minus, camimu::test::AdditivePlus(), x, 4);
  EXPECT_LE((Mn - Mj).norm(), tol) << "MinusJacobian";

  EXPECT_LE((minus(m, plus(m, x, delta), x) - delta).norm(), tol) << "Minus(Plus(x, d), x) = d";
  const Vector4d y2 = plus(m, x, minus(m, y, x));
  EXPECT_LE(std::min((y2 - y).norm(), (y2 + y).norm()), tol) << "Plus(x, Minus(y, x)) = y";
  EXPECT_LE((Mj * P - Eigen::Matrix3d::Identity()).norm(), tol);

  Matrix<double, 2, 4, Eigen::RowMajor> amb;
  amb << 1, 2, 3, 4, -0.5, 0.25, 2, -1;
  Matrix<double, 2, 3, Eigen::RowMajor> tan;
  ASSERT_TRUE(m.RightMultiplyByPlusJacobian(x.data(), 2, amb.data(), tan.data()));
  EXPECT_LE((tan - amb * P).norm(), tol);
}

// Tolerance 1e-9: numeric_jacobian's central differences with h = 1e-6 on unit-size quantities
// err by ~1e-10 (see numeric_jacobian.hpp); the remaining checks are exact to rounding.
TEST(RightQuaternionManifold, InvariantsHoldAtIdentityNearIdentityAndRandom) {
  const RightQuaternionManifold m;
  std::mt19937_64 rng(22);
  for (const Quaterniond& q : test_points()) {
    for (double dscale : {1e-6, 0.1, 1.0}) {
      Vector3d delta = random_vec(rng, dscale);
      // Minus(Plus(x, d), x) = d holds only inside the injectivity radius |d| < pi.
      if (delta.norm() > 3.0) delta *= 3.0 / delta.norm();
      const Vector4d x = q.coeffs();
      const Vector4d y = (q * lie::exp_q(random_vec(rng, 0.7))).coeffs();
      expect_manifold_invariants(m, x, delta, y, 1e-9);
#ifdef CAMIMU_HAVE_GMOCK
      {
        // The macro names its matchers unqualified and expects Eigen-style Vector types.
        using namespace ceres;
        using Vector = Eigen::VectorXd;
        const Vector xv = x, dv = delta, yv = y;
        EXPECT_THAT_MANIFOLD_INVARIANTS_HOLD(m, xv, dv, yv, 1e-9);
      }
#endif
    }
  }
}

TEST(RightQuaternionManifold, PlusIsRightFullAngleExp) {
  const RightQuaternionManifold m;
  std::mt19937_64 rng(23);
  for (const Quaterniond& q : test_points()) {
    for (double dscale : {1e-8, 1e-3, 0.5, 2.0}) {
      const Vector3d d = random_vec(rng, dscale);
      const Vector4d out = plus(m, q.coeffs(), d);
      const Quaterniond qo(out(3), out(0), out(1), out(2));
      // Rotation matrices: q Exp(d) on the RIGHT, full angle (not the stock left half-angle one).
      EXPECT_LE((qo.toRotationMatrix() - q.toRotationMatrix() * lie::exp(d)).norm(), 1e-14);
      EXPECT_NEAR(out.norm(), 1.0, 1e-15);
      // A left perturbation differs (except for rotations commuting with d).
      if (dscale >= 1e-3 && q.vec().norm() > 0.1) {
        EXPECT_GT((qo.toRotationMatrix() - lie::exp(d) * q.toRotationMatrix()).norm(), 1e-6);
      }
    }
  }
}

TEST(RightQuaternionManifold, PlusJacobianTransposeTimesItselfIsQuarterIdentity) {
  const RightQuaternionManifold m;
  for (const Quaterniond& q : test_points()) {
    Matrix<double, 4, 3, Eigen::RowMajor> P;
    ASSERT_TRUE(m.PlusJacobian(q.coeffs().data(), P.data()));
    EXPECT_LE((P.transpose() * P - 0.25 * Eigen::Matrix3d::Identity()).norm(), 1e-15);
    // The columns are orthogonal to q (tangent to the unit sphere).
    EXPECT_LE((q.coeffs().transpose() * P).norm(), 1e-15);
    // lift_quaternion_jacobian: (J_tan 4 P^T) P = J_tan.
    Matrix<double, 2, 3> J;
    J << 1, -2, 0.5, 3, 0.25, -1;
    const auto Jamb = camimu::lift_quaternion_jacobian<2>(J, q.coeffs().data());
    EXPECT_LE((Jamb * P - J).norm(), 1e-14);
  }
}

}  // namespace
