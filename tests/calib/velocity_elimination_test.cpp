// VelocityElimination (calib/velocity_elimination.hpp): the velocities
// solved out of step 2 must be the least-squares (or robust) optimum, the reduced residual's
// total Jacobian must match central differences (velocities re-solved at every perturbed
// point), and a solve over the globals must land where the full problem with the velocities
// as Ceres parameters lands.
#include "camimu/calib/velocity_elimination.hpp"

#include <ceres/ceres.h>
#include <ceres/sphere_manifold.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <random>
#include <vector>

#include "camimu/calib/right_quaternion_manifold.hpp"
#include "camimu/calib/step1_problem.hpp"
#include "camimu/calib/translation_cost.hpp"
#include "camimu/imu/preintegration.hpp"
#include "camimu/lie/so3.hpp"
#include "support/numeric_jacobian.hpp"
#include "support/random.hpp"

namespace {

using camimu::CompressedCost;
using GlobalJacobian = camimu::GlobalJacobian<camimu::kGlobalDimAccelScale>;
using camimu::Step2Blocks;
using camimu::TranslationCost;
using camimu::TranslationInterval;
using camimu::TranslationState;
using VelocityElimination = camimu::VelocityElimination<camimu::kGlobalDimAccelScale>;
using Eigen::Matrix3d;
using Eigen::Quaterniond;
using Eigen::Vector3d;
using Vec6 = Eigen::Matrix<double, 6, 1>;
namespace lie = camimu::lie;

using camimu::test::random_vec;

// Globals as plain storage the callback points at.
struct Globals {
  double q[4], bg[3], u[3], ls[1], p[3], ba[3], ta[3];
  Step2Blocks blocks() { return Step2Blocks{q, bg, u, ls, p, ba, ta}; }
  TranslationState state() const {
    TranslationState x;
    x.q_imu_cam = Quaterniond(q[3], q[0], q[1], q[2]);
    x.gyro_bias_radps = Vector3d(bg);
    x.gravity_unit = Vector3d(u);
    x.log_scale = ls[0];
    x.p_imu_cam_m = Vector3d(p);
    x.accel_bias_mps2 = Vector3d(ba);
    x.accel_scale = Vector3d(ta);
    return x;
  }
  // Moves along the 19-column layout of GlobalJacobian: q <- q Exp(d_phi), the rest additive.
  void plus(const Eigen::VectorXd& d) {
    const Quaterniond qn = Quaterniond(q[3], q[0], q[1], q[2]) * lie::exp_q(Vector3d(d.segment<3>(camimu::kColPhi)));
    Eigen::Vector4d::Map(q) = qn.coeffs();
    for (int i = 0; i < 3; ++i) {
      bg[i] += d(camimu::kColBg + i);
      u[i] += d(camimu::kColU + i);
      p[i] += d(camimu::kColP + i);
      ba[i] += d(camimu::kColBa + i);
      ta[i] += d(camimu::kColTa + i);
    }
    ls[0] += d(camimu::kColSigma);
  }
};

// A chain of n intervals (poses 0..n) consistent with a true state up to `noise` in dv and dp,
// and the true globals and velocities. Rotations up to ~1 rad per interval, dt 0.05-0.1 s.
struct Chain {
  std::vector<TranslationInterval> iv;
  std::vector<size_t> pose_i, pose_j;
  Globals truth;
  std::vector<Vector3d> v_true;
};

Chain make_chain(std::mt19937_64& rng, int n, double noise, bool free_scale) {
  Chain c;
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  const Quaterniond q = Quaterniond(lie::exp_q(random_vec(rng, 1.0)));
  Eigen::Vector4d::Map(c.truth.q) = q.coeffs();
  Vector3d::Map(c.truth.bg) = random_vec(rng, 0.01);
  Vector3d::Map(c.truth.u) = random_vec(rng, 1.0).normalized();
  c.truth.ls[0] = free_scale ? 0.3 : 0.0;
  Vector3d::Map(c.truth.p) = random_vec(rng, 0.1);
  Vector3d::Map(c.truth.ba) = random_vec(rng, 0.05);
  Vector3d::Map(c.truth.ta) = Vector3d::Ones() + random_vec(rng, 0.03);
  std::vector<Matrix3d> R_wc(n + 1);
  std::vector<Vector3d> P(n + 1);
  R_wc[0] = lie::exp(random_vec(rng, 1.0));
  P[0] = random_vec(rng, 1.0);
  c.v_true.assign(n + 1, Vector3d::Zero());
  for (int k = 0; k <= n; ++k) {
    if (k > 0) {
      R_wc[k] = R_wc[k - 1] * lie::exp(random_vec(rng, 0.5));
      P[k] = P[k - 1] + random_vec(rng, 0.1);
    }
    c.v_true[k] = random_vec(rng, 1.0);
  }
  for (int k = 0; k < n; ++k) {
    TranslationInterval m;
    m.dt_s = 0.05 + 0.05 * uni(rng);
    m.d_dv_d_bg = 0.02 * Matrix3d::Random();
    m.d_dv_d_ba = -m.dt_s * Matrix3d::Identity() + 0.01 * Matrix3d::Random();
    m.d_dp_d_bg = 0.01 * Matrix3d::Random();
    m.d_dp_d_ba = -0.5 * m.dt_s * m.dt_s * Matrix3d::Identity() + 0.001 * Matrix3d::Random();
    m.d_dv_d_sa = 10.0 * m.dt_s * lie::exp(random_vec(rng, 1.0));  // ~ R diag(a) dt, |a| ~ 10 m/s^2
    m.d_dp_d_sa = 5.0 * m.dt_s * m.dt_s * lie::exp(random_vec(rng, 1.0));
    m.gyro_bias_lin_radps = Vector3d(c.truth.bg) + random_vec(rng, 0.005);
    m.accel_bias_lin_mps2 = Vector3d(c.truth.ba) + random_vec(rng, 0.02);
    m.R_world_cam_i = R_wc[k];
    m.R_world_cam_j = R_wc[k + 1];
    m.p_world_cam_i = P[k];
    m.p_world_cam_j = P[k + 1];
    m.position_per_scale = free_scale;
    Eigen::Matrix<double, 6, 6> L = Eigen::Matrix<double, 6, 6>::Zero();
    for (int r = 0; r < 6; ++r)
      for (int col = r; col < 6; ++col) L(r, col) = (r == col ? 10.0 + 40.0 * uni(rng) : 3.0 * (uni(rng) - 0.5));
    m.sqrt_information = L;
    // dv, dp from the true state (zero residual), then noise.
    TranslationState x = c.truth.state();
    x.v_i = c.v_true[k];
    x.v_j = c.v_true[k + 1];
    const Vec6 r0 = camimu::translation_residual(m, x);
    m.dv += r0.head<3>() + random_vec(rng, noise);
    m.dp += r0.tail<3>() + random_vec(rng, noise * m.dt_s);
    c.iv.push_back(m);
    c.pose_i.push_back(static_cast<size_t>(k));
    c.pose_j.push_back(static_cast<size_t>(k) + 1);
  }
  return c;
}

// All reduced residuals stacked, velocities re-solved from a fixed start.
Eigen::VectorXd stacked_residuals(const Chain& c, Globals g, const ceres::LossFunction* loss) {
  std::vector<Vector3d> v(c.iv.size() + 1, Vector3d::Zero());
  VelocityElimination e(c.iv, c.pose_i, c.pose_j, g.blocks(), &v, loss);
  e.evaluate(false);
  Eigen::VectorXd r(6 * c.iv.size());
  for (size_t k = 0; k < c.iv.size(); ++k) r.segment<6>(6 * k) = e.residual(k);
  return r;
}

// Without a loss the velocities are the linear least-squares solution of the stacked problem:
// compared with a dense QR solve of all 6n rows against 3(n+1) velocity unknowns.
TEST(VelocityElimination, VelocitiesAreTheLeastSquaresSolution) {
  std::mt19937_64 rng(7);
  for (bool free_scale : {false, true}) {
    Chain c = make_chain(rng, 15, 0.05, free_scale);
    Globals g = c.truth;
    Eigen::VectorXd d = Eigen::VectorXd::Zero(camimu::kGlobalDimAccelScale);
    for (int i = 0; i < camimu::kGlobalDimAccelScale; ++i) d(i) = 0.02 * std::normal_distribution<double>(0, 1)(rng);
    g.plus(d);
    const size_t n = c.iv.size();
    Eigen::MatrixXd J = Eigen::MatrixXd::Zero(6 * n, 3 * (n + 1));
    Eigen::VectorXd r0(6 * n);
    for (size_t k = 0; k < n; ++k) {
      TranslationState x = g.state();
      x.v_i = x.v_j = Vector3d::Zero();
      const camimu::TranslationLinearisation t =
          camimu::linearise_translation(c.iv[k], x, camimu::TranslationJacobians::velocities);
      J.block<6, 3>(6 * k, 3 * k) = t.d_r_d_vi;
      J.block<6, 3>(6 * k, 3 * (k + 1)) = t.d_r_d_vj;
      r0.segment<6>(6 * k) = t.residual;
    }
    const Eigen::VectorXd v_dense = J.colPivHouseholderQr().solve(-r0);
    std::vector<Vector3d> v(n + 1, random_vec(rng, 3.0));  // any start: one exact step
    VelocityElimination e(c.iv, c.pose_i, c.pose_j, g.blocks(), &v, nullptr);
    e.evaluate(false);
    for (size_t f = 0; f <= n; ++f) EXPECT_LT((v[f] - v_dense.segment<3>(3 * f)).norm(), 1e-9 * (1 + v[f].norm()));
    for (size_t k = 0; k < n; ++k) EXPECT_LT((e.residual(k) - (r0 + J * v_dense).segment<6>(6 * k)).norm(), 1e-9);
  }
}

// Rows over two poses (i -> i + 2, step2_interval.hpp) form two interleaved chains: the poses of
// chain A at 0, 2, 4, ... and of chain B at 1, 3, 5, .... Eliminated together without a loss (one
// exact step), each chain's velocities and residuals equal those of eliminating it alone: the
// chains share no velocity. (With a loss the IRLS steps share one line search over all rows, so
// the iterates differ until converged.)
TEST(VelocityElimination, InterleavedChainsSolveAsSeparateChains) {
  std::mt19937_64 rng(11);
  const Chain a = make_chain(rng, 12, 0.05, false), b = make_chain(rng, 12, 0.05, false);
  const Globals g = a.truth;
  {
    const ceres::LossFunction* loss = nullptr;
    auto alone = [&](const Chain& c, std::vector<Vector3d>& v, std::vector<Vec6>& r) {
      v.assign(c.iv.size() + 1, Vector3d::Zero());
      Globals gc = g;
      VelocityElimination e(c.iv, c.pose_i, c.pose_j, gc.blocks(), &v, loss);
      e.evaluate(false);
      r.clear();
      for (size_t k = 0; k < c.iv.size(); ++k) r.push_back(e.residual(k));
    };
    std::vector<Vector3d> va, vb;
    std::vector<Vec6> ra, rb;
    alone(a, va, ra);
    alone(b, vb, rb);
    std::vector<camimu::TranslationInterval> iv;
    std::vector<size_t> pi, pj;
    for (size_t k = 0; k < a.iv.size(); ++k) {
      iv.push_back(a.iv[k]);
      pi.push_back(2 * k);
      pj.push_back(2 * k + 2);
      iv.push_back(b.iv[k]);
      pi.push_back(2 * k + 1);
      pj.push_back(2 * k + 3);
    }
    std::vector<Vector3d> v(2 * a.iv.size() + 2, Vector3d::Zero());
    Globals gc = g;
    VelocityElimination e(iv, pi, pj, gc.blocks(), &v, loss);
    e.evaluate(false);
    for (size_t f = 0; f <= a.iv.size(); ++f) {
      EXPECT_LT((v[2 * f] - va[f]).norm(), 1e-9 * (1 + va[f].norm()));
      EXPECT_LT((v[2 * f + 1] - vb[f]).norm(), 1e-9 * (1 + vb[f].norm()));
    }
    for (size_t k = 0; k < a.iv.size(); ++k) {
      EXPECT_LT((e.residual(2 * k) - ra[k]).norm(), 1e-9 * (1 + ra[k].norm()));
      EXPECT_LT((e.residual(2 * k + 1) - rb[k]).norm(), 1e-9 * (1 + rb[k].norm()));
    }
  }
}

// The total Jacobian (velocities re-solved) against central differences over all 19 global
// columns, at large residuals (noise 0.3, globals 0.05 off) and small ones (noise 1e-5, at the
// truth), with and without free scale (which exercises the Golub-Pereyra term in sigma).
// Numeric error: h = 1e-6 on residuals O(1-100) gives ~1e-8 absolute, Jacobian entries O(1-1e3):
// relative 1e-6 fails on any missing term (dropping the Golub-Pereyra term, measured: 2.6e-2 to
// 4.8e-2 at large residuals, 1.0e-6 to 1.4e-6 at small ones).
TEST(VelocityElimination, TotalJacobianMatchesCentralDifferences) {
  std::mt19937_64 rng(11);
  double worst = 0;
  for (bool free_scale : {false, true})
    for (double noise : {0.3, 1e-5})
      for (int trial = 0; trial < 3; ++trial) {
        Chain c = make_chain(rng, 12, noise, free_scale);
        Globals g = c.truth;
        if (noise > 0.1) {
          Eigen::VectorXd d(camimu::kGlobalDimAccelScale);
          for (int i = 0; i < camimu::kGlobalDimAccelScale; ++i)
            d(i) = 0.05 * std::normal_distribution<double>(0, 1)(rng);
          g.plus(d);
        }
        std::vector<Vector3d> v(c.iv.size() + 1, Vector3d::Zero());
        VelocityElimination e(c.iv, c.pose_i, c.pose_j, g.blocks(), &v, nullptr);
        e.evaluate(true);
        Eigen::MatrixXd J(6 * c.iv.size(), camimu::kGlobalDimAccelScale);
        for (size_t k = 0; k < c.iv.size(); ++k) J.middleRows<6>(6 * k) = e.jacobian(k);
        auto f = [&](const Globals& x) { return stacked_residuals(c, x, nullptr); };
        auto plus = [](const Globals& x, const Eigen::VectorXd& d) {
          Globals y = x;
          y.plus(d);
          return y;
        };
        const Eigen::MatrixXd Jn = camimu::test::numeric_jacobian(f, plus, g, camimu::kGlobalDimAccelScale);
        const double err = camimu::test::relative_error(J, Jn);
        EXPECT_LT(err, 1e-6) << "free_scale " << free_scale << " noise " << noise;
        worst = std::max(worst, err);
      }
  std::printf("[ info ] reduced step-2 Jacobian vs central differences: max relative error %.2e\n", worst);
}

// With a Huber loss the velocities minimise sum rho(|e|^2): the stationarity condition
// sum_k rho'_k J_kf^T e_k = 0 holds (relative to its terms), and the gradient Ceres forms from
// the reduced blocks, 2 sum_k rho'_k T_k^T e_k, matches central differences of the reduced
// robust cost F(theta) = sum_k rho(|e_k(theta, v*(theta))|^2). Noise 0.3 against a Huber
// threshold of 1 makes most intervals outliers. F is accurate to the inner tolerance (1e-7 of
// F, second order in the velocity error), so with h = 1e-4 the numeric gradient errs by
// ~1e-7 F / h ~ 1e-2 absolute on entries O(1e2-1e4): relative 1e-3.
TEST(VelocityElimination, RobustVelocitiesAreStationaryAndTheGradientIsExact) {
  std::mt19937_64 rng(17);
  ceres::HuberLoss loss(1.0);
  Chain c = make_chain(rng, 20, 0.3, false);
  Globals g = c.truth;
  std::vector<Vector3d> v(c.iv.size() + 1, Vector3d::Zero());
  VelocityElimination e(c.iv, c.pose_i, c.pose_j, g.blocks(), &v, &loss);
  e.evaluate(true);
  size_t outliers = 0;
  std::vector<Vector3d> stationarity(c.iv.size() + 1, Vector3d::Zero());
  double term_scale = 0;
  Eigen::VectorXd grad = Eigen::VectorXd::Zero(camimu::kGlobalDimAccelScale);
  for (size_t k = 0; k < c.iv.size(); ++k) {
    TranslationState x = g.state();
    x.v_i = v[k];
    x.v_j = v[k + 1];
    const camimu::TranslationLinearisation t =
        camimu::linearise_translation(c.iv[k], x, camimu::TranslationJacobians::velocities);
    double rho[3];
    loss.Evaluate(t.residual.squaredNorm(), rho);
    if (rho[1] < 1) ++outliers;
    stationarity[k] += rho[1] * t.d_r_d_vi.transpose() * t.residual;
    stationarity[k + 1] += rho[1] * t.d_r_d_vj.transpose() * t.residual;
    term_scale = std::max(term_scale, (rho[1] * t.d_r_d_vi.transpose() * t.residual).norm());
    grad += 2.0 * rho[1] * e.jacobian(k).transpose() * e.residual(k);
  }
  EXPECT_GT(outliers, c.iv.size() / 2);
  for (const Vector3d& s : stationarity) EXPECT_LT(s.norm(), 1e-3 * term_scale);
  auto F = [&](const Globals& x) {
    const Eigen::VectorXd r = stacked_residuals(c, x, &loss);
    Eigen::VectorXd out(1);
    out(0) = 0;
    for (Eigen::Index k = 0; k < r.size() / 6; ++k) {
      double rho[3];
      loss.Evaluate(r.segment<6>(6 * k).squaredNorm(), rho);
      out(0) += rho[0];
    }
    return out;
  };
  auto plus = [](const Globals& x, const Eigen::VectorXd& d) {
    Globals y = x;
    y.plus(d);
    return y;
  };
  const Eigen::MatrixXd gn = camimu::test::numeric_jacobian(F, plus, g, camimu::kGlobalDimAccelScale, 1e-4);
  EXPECT_LT(camimu::test::relative_error(Eigen::MatrixXd(grad.transpose()), gn), 1e-3);
}

// The reduced problem (velocities solved out, all intervals one compressed block) and the full
// problem (velocities as Ceres parameters, one TranslationCost per interval) minimise the same
// cost, so they reach the same globals: compared to 1e-7 (both converged to
// function tolerance 1e-14 from the same start), least squares and Huber.
TEST(VelocityElimination, ReducedSolveMatchesTheFullProblem) {
  std::mt19937_64 rng(19);
  for (bool robust : {false, true}) {
    Chain c = make_chain(rng, 60, 0.05, false);
    Globals start = c.truth;
    Eigen::VectorXd d(camimu::kGlobalDimAccelScale);
    for (int i = 0; i < camimu::kGlobalDimAccelScale; ++i) d(i) = 0.01 * std::normal_distribution<double>(0, 1)(rng);
    start.plus(d);
    camimu::RightQuaternionManifold qm;
    ceres::SphereManifold<3> sphere;
    ceres::Solver::Options so;
    so.function_tolerance = 1e-14;
    so.gradient_tolerance = 1e-14;
    so.parameter_tolerance = 1e-14;
    so.max_num_iterations = 200;
    auto make_loss = [&]() -> ceres::LossFunction* { return robust ? new ceres::HuberLoss(2.0) : nullptr; };

    Globals full = start;
    std::vector<Vector3d> v_full(c.iv.size() + 1, Vector3d::Zero());
    {
      ceres::Problem::Options po;
      po.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
      ceres::Problem problem(po);
      for (size_t k = 0; k < c.iv.size(); ++k)
        problem.AddResidualBlock(new TranslationCost(c.iv[k]), make_loss(), full.q, full.bg, v_full[k].data(),
                                 v_full[k + 1].data(), full.u, full.ls, full.p, full.ba, full.ta);
      problem.SetManifold(full.q, &qm);
      problem.SetManifold(full.u, &sphere);
      problem.SetParameterBlockConstant(full.ls);
      so.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
      ceres::Solver::Summary summary;
      ceres::Solve(so, &problem, &summary);
      ASSERT_TRUE(summary.IsSolutionUsable());
    }
    Globals reduced = start;
    std::vector<Vector3d> v_red(c.iv.size() + 1, Vector3d::Zero());
    {
      std::unique_ptr<ceres::LossFunction> shared(make_loss());
      VelocityElimination e(c.iv, c.pose_i, c.pose_j, reduced.blocks(), &v_red, shared.get());
      ceres::Problem::Options po;
      po.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
      po.evaluation_callback = &e;
      ceres::Problem problem(po);
      // All intervals as one compressed block (the loss is applied inside the sums).
      problem.AddResidualBlock(
          new CompressedCost<camimu::kGlobalDimAccelScale>(&e.normal_equations(), {4, 3, 3, 1, 3, 3, 3}), nullptr,
          reduced.q, reduced.bg, reduced.u, reduced.ls, reduced.p, reduced.ba, reduced.ta);
      problem.SetManifold(reduced.q, &qm);
      problem.SetManifold(reduced.u, &sphere);
      problem.SetParameterBlockConstant(reduced.ls);
      so.linear_solver_type = ceres::DENSE_NORMAL_CHOLESKY;
      ceres::Solver::Summary summary;
      ceres::Solve(so, &problem, &summary);
      ASSERT_TRUE(summary.IsSolutionUsable());
    }
    const Quaterniond qf(full.q[3], full.q[0], full.q[1], full.q[2]),
        qr(reduced.q[3], reduced.q[0], reduced.q[1], reduced.q[2]);
    EXPECT_LT(qf.angularDistance(qr), 1e-7) << "robust " << robust;
    EXPECT_LT((Vector3d(full.p) - Vector3d(reduced.p)).norm(), 1e-7) << "robust " << robust;
    EXPECT_LT((Vector3d(full.ba) - Vector3d(reduced.ba)).norm(), 1e-7) << "robust " << robust;
    EXPECT_LT((Vector3d(full.ta) - Vector3d(reduced.ta)).norm(), 1e-7) << "robust " << robust;
    EXPECT_LT((Vector3d(full.bg) - Vector3d(reduced.bg)).norm(), 1e-7) << "robust " << robust;
    EXPECT_LT((Vector3d(full.u) - Vector3d(reduced.u)).norm(), 1e-7) << "robust " << robust;
    for (size_t f = 0; f <= c.iv.size(); ++f) EXPECT_LT((v_full[f] - v_red[f]).norm(), 1e-6) << "robust " << robust;
  }
}

}  // namespace

namespace {

// Threads split the loops into fixed chunks and every reduction stays sequential, so two threads
// give bit-identical residuals, Jacobians, velocities and normal equations (5000 intervals: enough for two chunks).
TEST(VelocityElimination, TwoThreadsGiveIdenticalResults) {
  std::mt19937_64 rng(23);
  ceres::HuberLoss loss(1.0);
  Chain c = make_chain(rng, 5000, 0.3, true);
  Globals g = c.truth;
  std::vector<Vector3d> v1(c.iv.size() + 1, Vector3d::Zero()), v2 = v1;
  VelocityElimination e1(c.iv, c.pose_i, c.pose_j, g.blocks(), &v1, &loss, 1),
      e2(c.iv, c.pose_i, c.pose_j, g.blocks(), &v2, &loss, 2);
  e1.evaluate(true);
  e2.evaluate(true);
  for (size_t k = 0; k < c.iv.size(); ++k) {
    ASSERT_EQ(e1.residual(k), e2.residual(k));
    ASSERT_EQ(e1.jacobian(k), e2.jacobian(k));
  }
  for (size_t f = 0; f < v1.size(); ++f) ASSERT_EQ(v1[f], v2[f]);
  // The sums Ceres sees (fixed groups, summed in order).
  EXPECT_EQ(e1.normal_equations().H, e2.normal_equations().H);
  EXPECT_EQ(e1.normal_equations().g, e2.normal_equations().g);
  EXPECT_EQ(e1.normal_equations().F, e2.normal_equations().F);
}

}  // namespace

namespace {

// Without the accelerometer scale the elimination runs on 16 columns (velocity_elimination.hpp):
// its residuals, velocities, Jacobians and sums are the first 16 columns of the 19-column one at
// the same point (the velocity solve and the chain rule do not mix columns), here with t_a != 1
// held (its residual effect is kept) and a robust loss, so a column shift or a dropped term fails.
TEST(VelocityElimination, SixteenColumnsAreTheNineteenWithoutTheAccelScale) {
  std::mt19937_64 rng(29);
  ceres::HuberLoss loss(1.0);
  Chain c = make_chain(rng, 40, 0.3, true);
  Globals g = c.truth;
  g.ta[0] = 1.02;
  g.ta[2] = 0.97;
  std::vector<Vector3d> v19(c.iv.size() + 1, Vector3d::Zero()), v16 = v19;
  VelocityElimination e19(c.iv, c.pose_i, c.pose_j, g.blocks(), &v19, &loss);
  camimu::VelocityElimination<camimu::kGlobalDim> e16(c.iv, c.pose_i, c.pose_j, g.blocks(), &v16, &loss);
  e19.evaluate(true);
  e16.evaluate(true);
  EXPECT_EQ(e16.columns(), 16);
  for (size_t k = 0; k < c.iv.size(); ++k) {
    EXPECT_LT((e19.residual(k) - e16.residual(k)).norm(), 1e-12 * (1 + e19.residual(k).norm()));
    EXPECT_LT((e19.jacobian(k).leftCols<16>() - e16.jacobian(k)).norm(), 1e-10 * (1 + e19.jacobian(k).norm()));
  }
  for (size_t f = 0; f < v16.size(); ++f) EXPECT_LT((v19[f] - v16[f]).norm(), 1e-10);
  const auto& n19 = e19.normal_equations();
  const auto& n16 = e16.normal_equations();
  EXPECT_LT((n19.H.topLeftCorner<16, 16>() - n16.H).norm(), 1e-9 * n19.H.norm());
  EXPECT_LT((n19.g.head<16>() - n16.g).norm(), 1e-9 * (1 + n19.g.norm()));
  EXPECT_NEAR(n19.F, n16.F, 1e-12 * n19.F);
}

// The IMU intrinsics' columns (19-30: the accelerometer's off-diagonal m, then T_g column-major):
// a chain whose intervals carry intrinsics Jacobians (sizes as the preintegration's: R [a]x G dt
// ~ 10 dt per entry), with m and T_g away from their linearisation; the 31-column total Jacobian
// against central differences (bound as TotalJacobianMatchesCentralDifferences), and without
// intrinsics on the intervals the first 19 columns are the 19-column elimination's, the rest zero.
struct Globals31 : Globals {
  double ma[3] = {0, 0, 0};
  double tg[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  Step2Blocks blocks() { return Step2Blocks{q, bg, u, ls, p, ba, ta, ma, tg}; }
  void plus(const Eigen::VectorXd& d) {
    Globals::plus(d.head<camimu::kGlobalDimAccelScale>());
    for (int i = 0; i < 3; ++i) ma[i] += d(camimu::kColMa + i);
    for (int i = 0; i < 9; ++i) tg[i] += d(camimu::kColTg + i);
  }
};

TEST(VelocityElimination, IntrinsicsColumnsMatchCentralDifferences) {
  std::mt19937_64 rng(31);
  constexpr int N = camimu::kGlobalDimIntrinsics;
  for (bool free_scale : {false, true}) {
    Chain c = make_chain(rng, 12, 0.3, free_scale);
    Globals31 g;
    static_cast<Globals&>(g) = c.truth;
    // Without intrinsics on the intervals: the 19 columns, and zeros after them.
    {
      std::vector<Vector3d> v19(c.iv.size() + 1, Vector3d::Zero()), v31 = v19;
      VelocityElimination e19(c.iv, c.pose_i, c.pose_j, g.blocks(), &v19, nullptr);
      camimu::VelocityElimination<N> e31(c.iv, c.pose_i, c.pose_j, g.blocks(), &v31, nullptr);
      e19.evaluate(true);
      e31.evaluate(true);
      for (size_t k = 0; k < c.iv.size(); ++k) {
        EXPECT_LT((e19.jacobian(k) - e31.jacobian(k).leftCols<19>()).norm(), 1e-10 * (1 + e19.jacobian(k).norm()));
        EXPECT_EQ(e31.jacobian(k).rightCols<12>().norm(), 0.0);
      }
    }
    for (TranslationInterval& m : c.iv) {
      auto ij = std::make_shared<camimu::IntrinsicsJacobians>();
      ij->gyro_correction_lin = Matrix3d::Identity() + 0.02 * Matrix3d::Random();
      ij->d_dv_d_tg = 10.0 * m.dt_s * Eigen::Matrix<double, 3, 9>::Random();
      ij->d_dp_d_tg = 5.0 * m.dt_s * m.dt_s * Eigen::Matrix<double, 3, 9>::Random();
      ij->d_dv_d_ma = 10.0 * m.dt_s * Matrix3d::Random();
      ij->d_dp_d_ma = 5.0 * m.dt_s * m.dt_s * Matrix3d::Random();
      m.intrinsics = ij;
    }
    Eigen::VectorXd d(N);
    for (int i = 0; i < N; ++i) d(i) = 0.02 * std::normal_distribution<double>(0, 1)(rng);
    g.plus(d);
    auto stacked = [&](Globals31 x) {
      std::vector<Vector3d> v(c.iv.size() + 1, Vector3d::Zero());
      camimu::VelocityElimination<N> e(c.iv, c.pose_i, c.pose_j, x.blocks(), &v, nullptr);
      e.evaluate(false);
      Eigen::VectorXd r(6 * c.iv.size());
      for (size_t k = 0; k < c.iv.size(); ++k) r.segment<6>(6 * k) = e.residual(k);
      return r;
    };
    std::vector<Vector3d> v(c.iv.size() + 1, Vector3d::Zero());
    camimu::VelocityElimination<N> e(c.iv, c.pose_i, c.pose_j, g.blocks(), &v, nullptr);
    e.evaluate(true);
    Eigen::MatrixXd J(6 * c.iv.size(), N);
    for (size_t k = 0; k < c.iv.size(); ++k) J.middleRows<6>(6 * k) = e.jacobian(k);
    auto plus = [](const Globals31& x, const Eigen::VectorXd& dd) {
      Globals31 y = x;
      y.plus(dd);
      return y;
    };
    const Eigen::MatrixXd Jn = camimu::test::numeric_jacobian(stacked, plus, g, N);
    const double err = camimu::test::relative_error(J, Jn);
    EXPECT_LT(err, 1e-6) << "free_scale " << free_scale;
    EXPECT_GT(J.rightCols<12>().norm(), 1.0);  // the columns are exercised
    std::printf("[ info ] reduced step-2 Jacobian with intrinsics (31 columns): relative error %.2e\n", err);
  }
}

}  // namespace
