// TranslationCost / translation_residual (docs/math.md §4 (b); quaternion through pattern A,
// gravity unit through ceres::SphereManifold<3>).
#include "camimu/calib/translation_cost.hpp"

#include <ceres/gradient_checker.h>
#include <ceres/manifold.h>
#include <ceres/sphere_manifold.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <cstdio>
#include <random>
#include <vector>

#include "camimu/calib/right_quaternion_manifold.hpp"
#include "camimu/imu/preintegration.hpp"
#include "camimu/lie/so3.hpp"
#include "camimu/sim/body_state.hpp"
#include "camimu/sim/sim_config.hpp"
#include "support/numeric_jacobian.hpp"
#include "support/random.hpp"

namespace {

using camimu::translation_residual;
using camimu::TranslationCost;
using camimu::TranslationInterval;
using camimu::TranslationState;
using Eigen::Matrix3d;
using Eigen::Quaterniond;
using Eigen::Vector3d;
using Mat6 = Eigen::Matrix<double, 6, 6>;
namespace lie = camimu::lie;

using camimu::test::random_vec;
using camimu::test::uniform;

// Random interval data and a random, non-optimal state (residuals O(0.1-1)).
void make_case(std::mt19937_64& rng, TranslationInterval& m, TranslationState& x) {
  std::normal_distribution<double> n(0.0, 1.0);
  m.dt_s = uniform(rng, 0.05, 0.2);
  m.dv = random_vec(rng, 1.0);
  m.dp = random_vec(rng, 0.1);
  m.d_dv_d_bg = random_vec(rng, 0.05).asDiagonal();
  m.d_dv_d_bg += 0.02 * Matrix3d::Random();
  m.d_dv_d_ba = -m.dt_s * Matrix3d::Identity() + 0.01 * Matrix3d::Random();
  m.d_dp_d_bg = 0.01 * Matrix3d::Random();
  m.d_dp_d_ba = -0.5 * m.dt_s * m.dt_s * Matrix3d::Identity() + 0.001 * Matrix3d::Random();
  // Accelerometer scale Jacobians ~ R diag(a) dt, |a| ~ 10 m/s^2.
  m.d_dv_d_sa = 10.0 * m.dt_s * lie::exp(random_vec(rng, 1.0));
  m.d_dp_d_sa = 5.0 * m.dt_s * m.dt_s * lie::exp(random_vec(rng, 1.0));
  m.gyro_bias_lin_radps = random_vec(rng, 0.01);
  m.accel_bias_lin_mps2 = random_vec(rng, 0.05);
  m.R_world_cam_i = lie::exp(random_vec(rng, 1.5));
  m.R_world_cam_j = m.R_world_cam_i * lie::exp(random_vec(rng, 0.3));
  m.p_world_cam_i = random_vec(rng, 1.0);
  m.p_world_cam_j = m.p_world_cam_i + random_vec(rng, 0.2);
  Mat6 L = Mat6::Zero();
  for (int r = 0; r < 6; ++r)
    for (int k = r; k < 6; ++k) L(r, k) = (r == k ? uniform(rng, 5.0, 50.0) : uniform(rng, -3.0, 3.0));
  m.sqrt_information = L;

  x.q_imu_cam = Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized();
  x.gyro_bias_radps = m.gyro_bias_lin_radps + random_vec(rng, 0.02);
  x.v_i = random_vec(rng, 1.0);
  x.v_j = random_vec(rng, 1.0);
  x.gravity_unit = random_vec(rng, 1.0).normalized();
  x.p_imu_cam_m = random_vec(rng, 0.1);
  x.accel_bias_mps2 = m.accel_bias_lin_mps2 + random_vec(rng, 0.05);
  x.log_scale = uniform(rng, -0.3, 0.3);
  x.accel_scale = Vector3d::Ones() + random_vec(rng, 0.05);
}

struct Blocks {
  double q[4], bg[3], vi[3], vj[3], u[3], ls[1], p[3], ba[3], ta[3];
  explicit Blocks(const TranslationState& x) {
    Eigen::Vector4d::Map(q) = x.q_imu_cam.coeffs();
    Vector3d::Map(bg) = x.gyro_bias_radps;
    Vector3d::Map(vi) = x.v_i;
    Vector3d::Map(vj) = x.v_j;
    Vector3d::Map(u) = x.gravity_unit;
    ls[0] = x.log_scale;
    Vector3d::Map(p) = x.p_imu_cam_m;
    Vector3d::Map(ba) = x.accel_bias_mps2;
    Vector3d::Map(ta) = x.accel_scale;
  }
  std::vector<const double*> params() const { return {q, bg, vi, vj, u, ls, p, ba, ta}; }
};

// All 9 blocks through the solver's own lifting (RightQuaternionManifold on q, SphereManifold<3>
// on u). The residual is affine in every block but q, and the q-dependence is smooth, so
// Ridders differences are accurate to ~1e-10; the math note measured <= 1e-7 for all step-2
// Jacobians (most <= 2e-9). 1e-7 fails on any wrong sign, factor or missing term.
TEST(TranslationCost, GradientCheckerPassesWithQuaternionAndSphereManifolds) {
  std::mt19937_64 rng(41);
  camimu::RightQuaternionManifold qm;
  ceres::SphereManifold<3> sphere;
  const std::vector<const ceres::Manifold*> manifolds = {&qm,     nullptr, nullptr, nullptr, &sphere,
                                                         nullptr, nullptr, nullptr, nullptr};
  ceres::NumericDiffOptions options;
  double worst = 0.0;
  for (int trial = 0; trial < 30; ++trial) {
    TranslationInterval m;
    TranslationState x;
    make_case(rng, m, x);
    TranslationCost cost(m);
    ceres::GradientChecker checker(&cost, &manifolds, options);
    const Blocks b(x);
    const std::vector<const double*> params = b.params();
    ceres::GradientChecker::ProbeResults results;
    EXPECT_TRUE(checker.Probe(params.data(), 1e-7, &results)) << results.error_log;
    worst = std::max(worst, results.maximum_relative_error);
    // The cost's residual is L times translation_residual.
    EXPECT_LE((results.residuals - m.sqrt_information * translation_residual(m, x)).norm(), 1e-12);
  }
  std::printf("[ info ] TranslationCost GradientChecker: max relative error %.2e over 30 states\n", worst);
}

// Tangent central differences of translation_residual() in q (q <- q Exp(d)) against the
// cost's ambient Jacobian times PlusJacobian (= L d_r_d_phi). Numeric error ~1e-10 absolute on
// entries O(1-10) after weighting: relative 1e-7.
TEST(TranslationCost, QuaternionTangentJacobianMatchesCentralDifferences) {
  std::mt19937_64 rng(42);
  double worst = 0.0;
  for (int trial = 0; trial < 50; ++trial) {
    TranslationInterval m;
    TranslationState x;
    make_case(rng, m, x);
    auto f = [&](const Quaterniond& q) -> Eigen::VectorXd {
      TranslationState y = x;
      y.q_imu_cam = q;
      return translation_residual(m, y);
    };
    auto plus_q = [](const Quaterniond& q, const Eigen::VectorXd& d) -> Quaterniond {
      return q * lie::exp_q(Vector3d(d));
    };
    const Eigen::MatrixXd Jn = m.sqrt_information * camimu::test::numeric_jacobian(f, plus_q, x.q_imu_cam, 3);

    TranslationCost cost(m);
    const Blocks b(x);
    const std::vector<const double*> params = b.params();
    double r[6];
    Eigen::Matrix<double, 6, 4, Eigen::RowMajor> Jq;
    double* jacobians[9] = {Jq.data(), nullptr, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr};
    ASSERT_TRUE(cost.Evaluate(params.data(), r, jacobians));
    const Eigen::MatrixXd Jtan = Jq * camimu::right_quaternion_plus_jacobian(b.q);
    const double err = camimu::test::relative_error(Jtan, Jn);
    EXPECT_LT(err, 1e-7);
    worst = std::max(worst, err);
  }
  std::printf("[ info ] translation_residual q tangent Jacobian: max relative error %.2e\n", worst);
}

// The IMU intrinsics' columns (translation_residual.hpp): d_r_d_ma and d_r_d_tg against central
// differences of the whitened cost residual (both forms: fixed and free scale). The residual is
// linear in m and T_g, so only rounding remains: relative 1e-7 as above. Without intrinsics on
// the interval the columns are zero and the residual ignores m and T_g.
TEST(TranslationCost, IntrinsicsJacobiansMatchCentralDifferences) {
  std::mt19937_64 rng(43);
  double worst = 0.0;
  for (int trial = 0; trial < 20; ++trial) {
    TranslationInterval m;
    TranslationState x;
    make_case(rng, m, x);
    x.accel_misalignment = 0.01 * Vector3d::Random();
    x.gyro_correction = Eigen::Matrix3d::Identity() + 0.02 * Eigen::Matrix3d::Random();
    const camimu::TranslationLinearisation plain = linearise_translation(m, x, camimu::TranslationJacobians::all);
    EXPECT_EQ(plain.d_r_d_ma.norm() + plain.d_r_d_tg.norm(), 0.0);
    TranslationState y0 = x;
    y0.accel_misalignment.setZero();
    y0.gyro_correction.setIdentity();
    EXPECT_EQ(translation_residual(m, x), translation_residual(m, y0));
    auto ij = std::make_shared<camimu::IntrinsicsJacobians>();
    ij->gyro_correction_lin = Eigen::Matrix3d::Identity() + 0.02 * Eigen::Matrix3d::Random();
    ij->d_dv_d_tg = 10.0 * m.dt_s * Eigen::Matrix<double, 3, 9>::Random();
    ij->d_dp_d_tg = 5.0 * m.dt_s * m.dt_s * Eigen::Matrix<double, 3, 9>::Random();
    ij->d_dv_d_ma = 10.0 * m.dt_s * Eigen::Matrix3d::Random();
    ij->d_dp_d_ma = 5.0 * m.dt_s * m.dt_s * Eigen::Matrix3d::Random();
    m.intrinsics = ij;
    const camimu::TranslationLinearisation t = linearise_translation(m, x, camimu::TranslationJacobians::all);
    auto f_ma = [&](const Vector3d& ma) -> Eigen::VectorXd {
      TranslationState y = x;
      y.accel_misalignment = ma;
      return m.sqrt_information * camimu::translation_cost_residual(m, y);
    };
    auto f_tg = [&](const Eigen::VectorXd& tg) -> Eigen::VectorXd {
      TranslationState y = x;
      y.gyro_correction = Eigen::Map<const Eigen::Matrix3d>(tg.data());
      return m.sqrt_information * camimu::translation_cost_residual(m, y);
    };
    const Eigen::VectorXd tg0 = Eigen::Map<const Eigen::Matrix<double, 9, 1>>(x.gyro_correction.data());
    const Eigen::MatrixXd Jm =
        camimu::test::numeric_jacobian(f_ma, camimu::test::AdditivePlus(), x.accel_misalignment, 3);
    const Eigen::MatrixXd Jt = camimu::test::numeric_jacobian(f_tg, camimu::test::AdditivePlus(), tg0, 9);
    const double em = camimu::test::relative_error(t.d_r_d_ma, Jm), et = camimu::test::relative_error(t.d_r_d_tg, Jt);
    EXPECT_LT(em, 1e-7);
    EXPECT_LT(et, 1e-7);
    worst = std::max({worst, em, et});
  }
  std::printf("[ info ] translation_residual intrinsics Jacobians: max relative error %.2e\n", worst);
}

// At the true state the residual vanishes up to the preintegration's integration error.
// Motion: the simulator's "full" preset (rates to ~3 rad/s, handheld translation); IMU sampled
// from the analytic body_state at 1 kHz without noise or bias; interval 2.0 -> 2.1 s. The
// midpoint rule's global error is ~ T dt^2 / 24 |d^2(R a)/dt^2| ~ 0.1 * 1e-6 / 24 * O(100) ~
// 1e-6 m/s in dv and less in dp (measured below, ~1e-6). A trajectory world rotation, offset and
// scale 1.7 are applied so that every term of the residual is exercised.
TEST(TranslationCost, ResidualIsZeroAtTheSimulatedTrueState) {
  camimu::sim::SimConfig cfg = camimu::sim::preset("full");
  const double t_i = 2.0, t_j = 2.1, rate_hz = 1000.0;
  const int64_t t0_ns = 1'000'000'000;
  std::vector<camimu::ImuSample> samples;
  for (int k = 1900; k <= 2200; ++k) {
    const double t = k / rate_hz;
    const camimu::sim::BodyState s = camimu::sim::body_state(cfg, t);
    camimu::ImuSample x;
    x.t_ns = t0_ns + static_cast<int64_t>(k) * 1'000'000;
    x.gyro_radps = s.omega_imu_radps;
    x.accel_mps2 = s.specific_force_imu_mps2;
    samples.push_back(x);
  }
  const int64_t ti_ns = t0_ns + 2'000'000'000, tj_ns = t0_ns + 2'100'000'000;
  // The accelerometer reads diag(s_a) times the specific force plus a bias (measured = M true + b):
  // the state's correction t_a = 1 / s_a and bias t_a b (a_true = diag(t_a) a_meas - t_a b) must
  // give the same zero residual (dv, dp are linear in t_a, preintegration.hpp).
  const Vector3d s_a(0.96, 1.03, 0.985), b_a(0.04, -0.06, 0.1);
  for (camimu::ImuSample& x : samples) x.accel_mps2 = x.accel_mps2.cwiseProduct(s_a) + b_a;
  const camimu::Preintegrated pre =
      camimu::preintegrate(samples, ti_ns, tj_ns, Vector3d::Zero(), Vector3d::Zero(), camimu::ImuNoise(), 2'000'000);
  ASSERT_TRUE(pre.valid);

  const camimu::sim::BodyState bi = camimu::sim::body_state(cfg, t_i), bj = camimu::sim::body_state(cfg, t_j);
  const Vector3d g = camimu::sim::gravity_world_mps2(cfg);
  const Matrix3d R_imu_cam = cfg.camera.R_imu_cam;
  const Vector3d p_bc = cfg.camera.p_imu_cam_m;
  const Matrix3d R_tw = lie::exp(Vector3d(0.2, -0.5, 1.0));
  const Vector3d p_tw(0.3, -2.0, 0.7);
  const double scale = 1.7;

  TranslationInterval m;
  m.dt_s = pre.dt_s;
  m.dv = pre.dv;
  m.dp = pre.dp;
  m.d_dv_d_bg = pre.d_dv_d_bg;
  m.d_dv_d_ba = pre.d_dv_d_ba;
  m.d_dp_d_bg = pre.d_dp_d_bg;
  m.d_dp_d_ba = pre.d_dp_d_ba;
  m.d_dv_d_sa = pre.d_dv_d_sa;
  m.d_dp_d_sa = pre.d_dp_d_sa;
  m.R_world_cam_i = R_tw * bi.R_world_imu * R_imu_cam;
  m.R_world_cam_j = R_tw * bj.R_world_imu * R_imu_cam;
  m.p_world_cam_i = (R_tw * (bi.p_world_imu_m + bi.R_world_imu * p_bc) + p_tw) / scale;
  m.p_world_cam_j = (R_tw * (bj.p_world_imu_m + bj.R_world_imu * p_bc) + p_tw) / scale;
  m.gravity_norm_mps2 = g.norm();

  TranslationState x;
  x.q_imu_cam = Quaterniond(R_imu_cam);
  x.gyro_bias_radps = Vector3d::Zero();
  x.v_i = R_tw * bi.v_world_mps;
  x.v_j = R_tw * bj.v_world_mps;
  x.gravity_unit = (R_tw * g).normalized();
  x.p_imu_cam_m = p_bc;
  x.accel_scale = s_a.cwiseInverse();
  x.accel_bias_mps2 = x.accel_scale.cwiseProduct(b_a);
  x.log_scale = std::log(scale);

  const Eigen::Matrix<double, 6, 1> r = translation_residual(m, x);
  std::printf("[ info ] true-state residual: |r_v| %.2e m/s, |r_p| %.2e m (|dv| %.2f, |dp| %.3f)\n", r.head<3>().norm(),
              r.tail<3>().norm(), pre.dv.norm(), pre.dp.norm());
  EXPECT_LT(r.head<3>().norm(), 1e-5);
  EXPECT_LT(r.tail<3>().norm(), 1e-6);
  // A 1 mm error in p_imu_cam is far above that floor (|I - dR| ~ 0.1-0.3).
  {
    TranslationState y = x;
    y.p_imu_cam_m += Vector3d(1e-3, 0, 0);
    EXPECT_GT(translation_residual(m, y).tail<3>().norm(), 1e-5);
  }
  // Without the scale correction the 4 % error shows: |dv| ~ 1 m/s over 0.1 s, 1e-2 and above.
  x.accel_scale = Vector3d::Ones();
  x.accel_bias_mps2 = b_a;
  EXPECT_GT(translation_residual(m, x).head<3>().norm(), 1e-3);
}

}  // namespace
