// IMU preintegration (lib/camimu/imu/preintegration.hpp: midpoint rule, bias Jacobians, 9x9
// covariance) against the simulator's analytic motion, re-integration and Monte Carlo.
#include "camimu/imu/preintegration.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "camimu/lie/so3.hpp"
#include "camimu/sim/body_state.hpp"
#include "camimu/sim/sim_config.hpp"
#include "support/numeric_jacobian.hpp"

namespace {

using camimu::ImuNoise;
using camimu::ImuSample;
using camimu::preintegrate;
using camimu::Preintegrated;
using Eigen::Matrix3d;
using Eigen::Vector3d;
namespace lie = camimu::lie;
namespace sim = camimu::sim;
using Mat9 = Eigen::Matrix<double, 9, 9>;
using Vec9 = Eigen::Matrix<double, 9, 1>;

int64_t ns(double t_s) { return std::llround(t_s * 1e9); }

// Ideal IMU readings from the analytic body state ("full" preset: 3-axis rates up to ~3 rad/s,
// handheld translation), stamped in ns since the motion's t = 0, plus constant biases.
std::vector<ImuSample> analytic_samples(const sim::SimConfig& cfg, double rate_hz, double t_a, double t_b,
                                        const Vector3d& bg = Vector3d::Zero(), const Vector3d& ba = Vector3d::Zero()) {
  const int64_t step_ns = std::llround(1e9 / rate_hz);
  std::vector<ImuSample> out;
  for (int64_t k = static_cast<int64_t>(std::floor(t_a * rate_hz)); k <= static_cast<int64_t>(std::ceil(t_b * rate_hz));
       ++k) {
    ImuSample x;
    x.t_ns = k * step_ns;
    const sim::BodyState s = sim::body_state(cfg, 1e-9 * static_cast<double>(x.t_ns));
    x.gyro_radps = s.omega_imu_radps + bg;
    x.accel_mps2 = s.specific_force_imu_mps2 + ba;
    out.push_back(x);
  }
  return out;
}

struct Delta {
  Matrix3d dR;
  Vector3d dv, dp;
};
// dR = R_i^T R_j, dv = R_i^T (v_j - v_i - g dt), dp = R_i^T (p_j - p_i - v_i dt - g dt^2/2).
Delta truth(const sim::SimConfig& cfg, double t_i, double t_j) {
  const sim::BodyState a = sim::body_state(cfg, t_i), b = sim::body_state(cfg, t_j);
  const Vector3d g = sim::gravity_world_mps2(cfg);
  const double dt = t_j - t_i;
  Delta d;
  d.dR = a.R_world_imu.transpose() * b.R_world_imu;
  d.dv = a.R_world_imu.transpose() * (b.v_world_mps - a.v_world_mps - g * dt);
  d.dp = a.R_world_imu.transpose() * (b.p_world_imu_m - a.p_world_imu_m - a.v_world_mps * dt - 0.5 * g * dt * dt);
  return d;
}

struct Err {
  double rot, v, p;
};
Err error(const Preintegrated& pre, const Delta& d) {
  return {lie::log(d.dR.transpose() * pre.dR).norm(), (pre.dv - d.dv).norm(), (pre.dp - d.dp).norm()};
}

Preintegrated run(const std::vector<ImuSample>& s, double t_i, double t_j, const Vector3d& bg = Vector3d::Zero(),
                  const Vector3d& ba = Vector3d::Zero(), camimu::CovarianceMode mode = camimu::CovarianceMode::full,
                  const ImuNoise& noise = ImuNoise(), int64_t max_step_ns = 20'000'000) {
  return preintegrate(s, ns(t_i), ns(t_j), bg, ba, noise, max_step_ns, nullptr, mode);
}

// (a) Noise-free analytic motion. The midpoint rule with linearly interpolated measurements has
// a global error ~ T dt^2 |f''| / 12 with f = R a or w (the interpolated midpoint value is off by
// dt^2 f''/8, the midpoint quadrature by dt^2 f''/24). For this motion |f''| ~ 50-200 so at
// 200 Hz over 0.5 s: ~1e-4 m/s in dv, and the errors must shrink ~25x at 1 kHz (dt^2 scaling).
TEST(Preintegration, MatchesAnalyticTrajectoryWithSecondOrderConvergence) {
  const sim::SimConfig cfg = sim::preset("full");
  const double t_i = 3.0;
  const std::vector<ImuSample> s200 = analytic_samples(cfg, 200.0, 2.9, 3.6);
  const std::vector<ImuSample> s1k = analytic_samples(cfg, 1000.0, 2.9, 3.6);
  for (double T : {0.05, 0.5}) {
    const Delta d = truth(cfg, t_i, t_i + T);
    const Preintegrated p200 = run(s200, t_i, t_i + T), p1k = run(s1k, t_i, t_i + T);
    ASSERT_TRUE(p200.valid && p1k.valid);
    EXPECT_NEAR(p200.dt_s, T, 1e-12);
    const Err e200 = error(p200, d), e1k = error(p1k, d);
    std::printf(
        "[ info ] T = %.2f s: 200 Hz err rot %.2e rad, v %.2e m/s, p %.2e m | 1 kHz rot %.2e, v %.2e, p %.2e | "
        "ratio %.1f %.1f %.1f\n",
        T, e200.rot, e200.v, e200.p, e1k.rot, e1k.v, e1k.p, e200.rot / e1k.rot, e200.v / e1k.v, e200.p / e1k.p);
    // Bounds from the estimate above with ~5x margin (|f''| up to 200, T dt^2/12):
    //   200 Hz: T * 25e-6 / 12 * 200 = 4e-4 T per unit; 1 kHz: 25x smaller.
    EXPECT_LT(e200.rot, 2e-3 * T);
    EXPECT_LT(e200.v, 2e-3 * T);
    EXPECT_LT(e200.p, 2e-3 * T * T);
    EXPECT_LT(e1k.rot, 2e-3 * T / 25.0);
    EXPECT_LT(e1k.v, 2e-3 * T / 25.0);
    EXPECT_LT(e1k.p, 2e-3 * T * T / 25.0);
    // Second order: 5x finer steps -> 25x smaller error (15..40 allows for the O(dt^4) terms
    // and the sign changes of f'' over short windows).
    if (T > 0.1) {
      EXPECT_GT(e200.rot / e1k.rot, 15.0);
      EXPECT_LT(e200.rot / e1k.rot, 40.0);
      EXPECT_GT(e200.v / e1k.v, 15.0);
      EXPECT_LT(e200.v / e1k.v, 40.0);
      EXPECT_GT(e200.p / e1k.p, 15.0);
      EXPECT_LT(e200.p / e1k.p, 40.0);
    }
  }
}

// (b) Bias Jacobians against re-integration with perturbed biases (central differences,
// h = 1e-6). The Jacobians are exact derivatives of the discrete recursion, so the only error is
// numeric: rounding eps |dR| / h ~ 1e-10 and truncation h^2 ~ 1e-12, on Jacobians of size
// ~T = 0.5 (dR, dv) and T^2/2 (dp): relative 1e-6 is 4 orders above that.
TEST(Preintegration, BiasJacobiansMatchReintegration) {
  const sim::SimConfig cfg = sim::preset("full");
  const Vector3d bg_true(0.01, -0.02, 0.015), ba_true(0.05, -0.03, 0.08);
  const std::vector<ImuSample> s = analytic_samples(cfg, 200.0, 2.9, 3.6, bg_true, ba_true);
  // Linearisation biases away from the truth; one aligned and one interpolated window.
  const Vector3d bg0(0.005, -0.01, 0.02), ba0(0.02, 0.01, 0.05);
  for (const auto& w : {std::pair<double, double>{3.0, 3.5}, std::pair<double, double>{3.0021, 3.3377}}) {
    const Preintegrated p0 = run(s, w.first, w.second, bg0, ba0);
    ASSERT_TRUE(p0.valid);
    auto f_bg = [&](const Vector3d& bg) -> Eigen::VectorXd {
      const Preintegrated p = run(s, w.first, w.second, bg, ba0, camimu::CovarianceMode::none);
      Vec9 out;
      out << lie::log(p0.dR.transpose() * p.dR), p.dv, p.dp;
      return out;
    };
    auto f_ba = [&](const Vector3d& ba) -> Eigen::VectorXd {
      const Preintegrated p = run(s, w.first, w.second, bg0, ba, camimu::CovarianceMode::none);
      Vec9 out;
      out << lie::log(p0.dR.transpose() * p.dR), p.dv, p.dp;
      return out;
    };
    const Eigen::MatrixXd Jg = camimu::test::numeric_jacobian(f_bg, camimu::test::AdditivePlus(), bg0, 3);
    const Eigen::MatrixXd Ja = camimu::test::numeric_jacobian(f_ba, camimu::test::AdditivePlus(), ba0, 3);
    using camimu::test::relative_error;
    const double e[5] = {relative_error(p0.d_dR_d_bg, Jg.topRows(3)), relative_error(p0.d_dv_d_bg, Jg.middleRows(3, 3)),
                         relative_error(p0.d_dp_d_bg, Jg.bottomRows(3)),
                         relative_error(p0.d_dv_d_ba, Ja.middleRows(3, 3)),
                         relative_error(p0.d_dp_d_ba, Ja.bottomRows(3))};
    std::printf(
        "[ info ] bias Jacobians [%.4f, %.4f]: rel err dR/bg %.1e dv/bg %.1e dp/bg %.1e dv/ba %.1e dp/ba %.1e\n",
        w.first, w.second, e[0], e[1], e[2], e[3], e[4]);
    for (double x : e) EXPECT_LT(x, 1e-6);
    // The accelerometer bias does not move the rotation.
    EXPECT_LT(Ja.topRows(3).norm(), 1e-12);
  }
}

// (b') Accelerometer scale Jacobians (columns d/dt_k of the correction T = diag(t) applied to
// a_meas - b_a_lin) against re-integration of the samples with each axis's acceleration
// multiplied by t_k = 1 + h (b_a_lin = 0, so the corrected acceleration is T a_meas), central
// differences. dv and dp are linear in T for the held rotation, so only rounding remains
// (~eps |dv| / h ~ 1e-10): relative 1e-7. One aligned and one interpolated window.
TEST(Preintegration, AccelScaleJacobiansMatchReintegration) {
  const sim::SimConfig cfg = sim::preset("full");
  const std::vector<ImuSample> s =
      analytic_samples(cfg, 200.0, 2.9, 3.6, Vector3d::Zero(), Vector3d(0.05, -0.03, 0.08));
  const Vector3d bg0(0.005, -0.01, 0.02);
  for (const auto& w : {std::pair<double, double>{3.0, 3.5}, std::pair<double, double>{3.0021, 3.3377}}) {
    const Preintegrated p0 = run(s, w.first, w.second, bg0, Vector3d::Zero());
    ASSERT_TRUE(p0.valid);
    auto f = [&](const Vector3d& t) -> Eigen::VectorXd {
      std::vector<ImuSample> scaled = s;
      for (ImuSample& x : scaled) x.accel_mps2 = x.accel_mps2.cwiseProduct(t);
      const Preintegrated p = run(scaled, w.first, w.second, bg0, Vector3d::Zero(), camimu::CovarianceMode::none);
      Vec9 out;
      out << lie::log(p0.dR.transpose() * p.dR), p.dv, p.dp;
      return out;
    };
    const Eigen::MatrixXd J =
        camimu::test::numeric_jacobian(f, camimu::test::AdditivePlus(), Vector3d(Vector3d::Ones()), 3);
    using camimu::test::relative_error;
    const double ev = relative_error(p0.d_dv_d_sa, J.middleRows(3, 3)),
                 ep = relative_error(p0.d_dp_d_sa, J.bottomRows(3));
    std::printf("[ info ] accel scale Jacobians [%.4f, %.4f]: rel err dv/sa %.1e dp/sa %.1e\n", w.first, w.second, ev,
                ep);
    EXPECT_LT(ev, 1e-7);
    EXPECT_LT(ep, 1e-7);
    EXPECT_LT(J.topRows(3).norm(), 1e-12);  // the accelerometer does not move the rotation
    EXPECT_GT(p0.d_dv_d_sa.norm(), 0.1);    // |a| ~ 10 m/s^2 over 0.3-0.5 s: not a vacuous check
  }
}

// (b'') IMU intrinsics Jacobians (preintegration.hpp header): the gyro correction T_g (9 entries,
// column-major) at a linearisation T_g,lin away from identity, against re-integration at
// T_g,lin + h E_rc; the bias Jacobians at that T_g,lin; the accelerometer's lower off-diagonal
// entries against re-integration of samples multiplied by I + h E_rc (b_a,lin = 0). Central
// differences with h = 1e-6: as in (b), relative 1e-6 is orders above rounding and truncation.
// Composition of two pieces reproduces one integration over the union, as for the bias ones.
TEST(Preintegration, IntrinsicsJacobiansMatchReintegration) {
  const sim::SimConfig cfg = sim::preset("full");
  const std::vector<ImuSample> s =
      analytic_samples(cfg, 200.0, 2.9, 3.6, Vector3d(0.01, -0.02, 0.015), Vector3d::Zero());
  const Vector3d bg0(0.005, -0.01, 0.02);
  Matrix3d T0;
  T0 << 1.02, 0.004, -0.003, -0.005, 0.985, 0.006, 0.002, -0.004, 1.03;
  ImuNoise noise;
  auto pre = [&](const std::vector<ImuSample>& x, double a, double b, const Matrix3d& T, const Vector3d& bg, bool jac) {
    return preintegrate(x, ns(a), ns(b), bg, Vector3d::Zero(), noise, 20'000'000, nullptr,
                        jac ? camimu::CovarianceMode::full : camimu::CovarianceMode::none, false,
                        camimu::kDefaultCovarianceStepS, T, jac);
  };
  using camimu::test::relative_error;
  for (const auto& w : {std::pair<double, double>{3.0, 3.5}, std::pair<double, double>{3.0021, 3.3377}}) {
    const Preintegrated p0 = pre(s, w.first, w.second, T0, bg0, true);
    ASSERT_TRUE(p0.valid);
    ASSERT_TRUE(p0.intrinsics);
    auto delta = [&](const Preintegrated& p) {
      Vec9 out;
      out << lie::log(p0.dR.transpose() * p.dR), p.dv, p.dp;
      return out;
    };
    auto f_tg = [&](const Eigen::VectorXd& t) -> Eigen::VectorXd {
      return delta(pre(s, w.first, w.second, Eigen::Map<const Matrix3d>(t.data()), bg0, false));
    };
    auto f_bg = [&](const Vector3d& bg) -> Eigen::VectorXd { return delta(pre(s, w.first, w.second, T0, bg, false)); };
    auto f_ma = [&](const Vector3d& m) -> Eigen::VectorXd {
      std::vector<ImuSample> x = s;
      for (ImuSample& k : x) {
        const Vector3d a = k.accel_mps2;
        k.accel_mps2.y() += m(0) * a.x();
        k.accel_mps2.z() += m(1) * a.x() + m(2) * a.y();
      }
      return delta(pre(x, w.first, w.second, T0, bg0, false));
    };
    const Eigen::VectorXd t0 = Eigen::Map<const Eigen::Matrix<double, 9, 1>>(T0.data());
    const Eigen::MatrixXd Jt = camimu::test::numeric_jacobian(f_tg, camimu::test::AdditivePlus(), t0, 9);
    const Eigen::MatrixXd Jg = camimu::test::numeric_jacobian(f_bg, camimu::test::AdditivePlus(), bg0, 3);
    const Eigen::MatrixXd Jm =
        camimu::test::numeric_jacobian(f_ma, camimu::test::AdditivePlus(), Vector3d(Vector3d::Zero()), 3);
    const camimu::IntrinsicsJacobians& ij = *p0.intrinsics;
    const double e[8] = {
        relative_error(ij.d_dR_d_tg, Jt.topRows(3)),       relative_error(ij.d_dv_d_tg, Jt.middleRows(3, 3)),
        relative_error(ij.d_dp_d_tg, Jt.bottomRows(3)),    relative_error(p0.d_dR_d_bg, Jg.topRows(3)),
        relative_error(p0.d_dv_d_bg, Jg.middleRows(3, 3)), relative_error(p0.d_dp_d_bg, Jg.bottomRows(3)),
        relative_error(ij.d_dv_d_ma, Jm.middleRows(3, 3)), relative_error(ij.d_dp_d_ma, Jm.bottomRows(3))};
    std::printf(
        "[ info ] intrinsics Jacobians [%.4f, %.4f]: rel err dR/Tg %.1e dv/Tg %.1e dp/Tg %.1e dR/bg %.1e "
        "dv/bg %.1e dp/bg %.1e dv/m %.1e dp/m %.1e\n",
        w.first, w.second, e[0], e[1], e[2], e[3], e[4], e[5], e[6], e[7]);
    for (double x : e) EXPECT_LT(x, 1e-6);
    EXPECT_GT(ij.d_dR_d_tg.norm(), 0.1);  // rates ~1-3 rad/s over 0.3-0.5 s: not vacuous
    EXPECT_GT(ij.d_dv_d_ma.norm(), 0.1);
    EXPECT_LT(Jm.topRows(3).norm(), 1e-12);
  }
  const Preintegrated whole = pre(s, 3.0, 3.35, T0, bg0, true);
  const Preintegrated c = camimu::compose(pre(s, 3.0, 3.1, T0, bg0, true), pre(s, 3.1, 3.35, T0, bg0, true));
  ASSERT_TRUE(c.intrinsics);
  auto rel = [](const auto& x, const auto& y) { return (x - y).norm() / std::max(1e-12, y.norm()); };
  EXPECT_LT(rel(c.intrinsics->d_dR_d_tg, whole.intrinsics->d_dR_d_tg), 1e-9);
  EXPECT_LT(rel(c.intrinsics->d_dv_d_tg, whole.intrinsics->d_dv_d_tg), 1e-9);
  EXPECT_LT(rel(c.intrinsics->d_dp_d_tg, whole.intrinsics->d_dp_d_tg), 1e-9);
  EXPECT_LT(rel(c.intrinsics->d_dv_d_ma, whole.intrinsics->d_dv_d_ma), 1e-9);
  EXPECT_LT(rel(c.intrinsics->d_dp_d_ma, whole.intrinsics->d_dp_d_ma), 1e-9);
  EXPECT_LT(rel(c.d_dv_d_bg, whole.d_dv_d_bg), 1e-9);
  // The identity correction is the path without intrinsics, bit for bit.
  const Preintegrated id = pre(s, 3.0, 3.35, Matrix3d::Identity(), bg0, true);
  const Preintegrated plain = preintegrate(s, ns(3.0), ns(3.35), bg0, Vector3d::Zero(), noise, 20'000'000);
  EXPECT_EQ(id.dR, plain.dR);
  EXPECT_EQ(id.dv, plain.dv);
  EXPECT_EQ(id.d_dp_d_bg, plain.d_dp_d_bg);
}

// (c) Covariance against Monte Carlo. White noise at a large density so that noise, not
// integration error, dominates: sigma_g = 0.05 rad/s/sqrt(Hz), sigma_a = 0.5 m/s^2/sqrt(Hz),
// per-sample sigma = density * sqrt(rate) (docs/math.md §3: Q = sigma^2 / dt). 0.2 s at 200 Hz.
// The comparison is done after normalising by the propagated standard deviations (the blocks
// have different units; a raw Frobenius norm would see only the dv block). For n samples each
// normalised entry of the sample covariance has std sqrt((1 + rho^2) / n); with n = 4000 the
// expected relative Frobenius error is ~3-4 %, so 10 % is a ~3-sigma bound. The midpoint rule
// averages adjacent samples, which changes the summed variance by ~1/(2N) = 1.25 % (N = 40 steps),
// well inside it.
TEST(Preintegration, CovarianceMatchesMonteCarlo) {
  const sim::SimConfig cfg = sim::preset("full");
  const double rate = 200.0, t_i = 3.0, t_j = 3.2;
  const std::vector<ImuSample> clean = analytic_samples(cfg, rate, 2.95, 3.25);
  ImuNoise noise;
  noise.gyro_noise_density_radps_sqrthz = 0.05;
  noise.accel_noise_density_mps2_sqrthz = 0.5;
  const Preintegrated nominal =
      run(clean, t_i, t_j, Vector3d::Zero(), Vector3d::Zero(), camimu::CovarianceMode::full, noise);
  ASSERT_TRUE(nominal.valid);
  const Mat9 Sigma = nominal.covariance;

  const int runs = 4000;
  std::mt19937_64 rng(51);
  std::normal_distribution<double> n01(0.0, 1.0);
  const double sg = noise.gyro_noise_density_radps_sqrthz * std::sqrt(rate);
  const double sa = noise.accel_noise_density_mps2_sqrthz * std::sqrt(rate);
  std::vector<Vec9> etas;
  etas.reserve(runs);
  Vec9 mean = Vec9::Zero();
  for (int r = 0; r < runs; ++r) {
    std::vector<ImuSample> noisy = clean;
    for (ImuSample& x : noisy) {
      x.gyro_radps += sg * Vector3d(n01(rng), n01(rng), n01(rng));
      x.accel_mps2 += sa * Vector3d(n01(rng), n01(rng), n01(rng));
    }
    const Preintegrated p =
        run(noisy, t_i, t_j, Vector3d::Zero(), Vector3d::Zero(), camimu::CovarianceMode::none, noise);
    Vec9 eta;
    eta << lie::log(nominal.dR.transpose() * p.dR), p.dv - nominal.dv, p.dp - nominal.dp;
    etas.push_back(eta);
    mean += eta;
  }
  mean /= runs;
  Mat9 S = Mat9::Zero();
  for (const Vec9& e : etas) S += (e - mean) * (e - mean).transpose();
  S /= (runs - 1);

  const Vec9 d = Sigma.diagonal().cwiseSqrt().cwiseInverse();
  const Mat9 Sn = d.asDiagonal() * S * d.asDiagonal(), Pn = d.asDiagonal() * Sigma * d.asDiagonal();
  const double rel = (Sn - Pn).norm() / Pn.norm();
  double expected = 0.0;
  for (int i = 0; i < 9; ++i)
    for (int j = 0; j < 9; ++j) expected += (1.0 + Pn(i, j) * Pn(i, j)) / runs;
  expected = std::sqrt(expected) / Pn.norm();
  const double raw = (S - Sigma).norm() / Sigma.norm();
  std::printf(
      "[ info ] Monte Carlo (%d runs): normalised rel Frobenius error %.3f (sampling level ~%.3f), raw %.3f; "
      "sigma_phi %.4f rad, sigma_v %.4f m/s, sigma_p %.5f m\n",
      runs, rel, expected, raw, std::sqrt(Sigma(0, 0)), std::sqrt(Sigma(3, 3)), std::sqrt(Sigma(6, 6)));
  EXPECT_LT(rel, 0.10);
  EXPECT_LT(raw, 0.10);
  // Per-block diagonal checks: each variance to ~4 sigma of its sampling error sqrt(2/n) = 2.2 %.
  for (int i = 0; i < 9; ++i) EXPECT_NEAR(S(i, i) / Sigma(i, i), 1.0, 0.09) << "diag " << i;
  // The propagated covariance is symmetric positive definite.
  EXPECT_LE((Sigma - Sigma.transpose()).norm(), 1e-15 * Sigma.norm());
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<Mat9>(Sigma).eigenvalues().minCoeff(), 0.0);
}

// CovarianceMode::rotation propagates only the 3x3 rotation block, by the same recursion.
TEST(Preintegration, RotationModeMatchesFullRotationBlock) {
  const sim::SimConfig cfg = sim::preset("full");
  const std::vector<ImuSample> s = analytic_samples(cfg, 200.0, 2.9, 3.6);
  ImuNoise noise;
  for (const auto& w : {std::pair<double, double>{3.0, 3.5}, std::pair<double, double>{3.0021, 3.1377}}) {
    // Per-sample covariance steps in the full mode, so both run the same recursion.
    const Preintegrated full = preintegrate(s, ns(w.first), ns(w.second), Vector3d::Zero(), Vector3d::Zero(), noise,
                                            20'000'000, nullptr, camimu::CovarianceMode::full, false, 0.0);
    const Preintegrated rot =
        run(s, w.first, w.second, Vector3d::Zero(), Vector3d::Zero(), camimu::CovarianceMode::rotation, noise);
    const Preintegrated none =
        run(s, w.first, w.second, Vector3d::Zero(), Vector3d::Zero(), camimu::CovarianceMode::none, noise);
    ASSERT_TRUE(full.valid && rot.valid && none.valid);
    const Matrix3d Pf = full.covariance.topLeftCorner<3, 3>(), Pr = rot.covariance.topLeftCorner<3, 3>();
    EXPECT_GT(Pf.norm(), 0.0);
    EXPECT_LE((Pf - Pr).norm(), 1e-12 * Pf.norm());  // same arithmetic up to rounding order
    EXPECT_EQ(none.covariance.norm(), 0.0);
    // The covariance mode never changes the estimates.
    EXPECT_EQ((full.dR - none.dR).norm(), 0.0);
    EXPECT_EQ((full.dp - rot.dp).norm(), 0.0);
    // Angle variance grows as sigma_g^2 T (docs/math.md §3).
    EXPECT_NEAR(Pf.trace() / 3.0, std::pow(noise.gyro_noise_density_radps_sqrthz, 2) * (w.second - w.first),
                1e-3 * Pf.trace());
  }
}

// rotation_only (step 1) computes dR, d_dR_d_bg and the rotation covariance by the rotation part
// of the same recursion, with Exp(w dt) evaluated directly instead of as Exp(w dt / 2)^2: equal
// to the full result up to rounding (1e-12 relative), translation terms left at zero.
TEST(Preintegration, RotationOnlyMatchesTheFullRotationTerms) {
  const sim::SimConfig cfg = sim::preset("full");
  const std::vector<ImuSample> s = analytic_samples(cfg, 200.0, 2.9, 3.6);
  const Vector3d bg(0.01, -0.02, 0.03);
  for (const auto& w : {std::pair<double, double>{3.0, 3.5}, std::pair<double, double>{3.0021, 3.1377}}) {
    const Preintegrated full = preintegrate(s, ns(w.first), ns(w.second), bg, Vector3d::Zero(), ImuNoise(), 20'000'000,
                                            nullptr, camimu::CovarianceMode::full, false, 0.0);
    const Preintegrated rot = preintegrate(s, ns(w.first), ns(w.second), bg, Vector3d::Zero(), ImuNoise(), 20'000'000,
                                           nullptr, camimu::CovarianceMode::rotation, true);
    ASSERT_TRUE(full.valid && rot.valid);
    EXPECT_LT(lie::log(full.dR.transpose() * rot.dR).norm(), 1e-13);
    EXPECT_LE((full.d_dR_d_bg - rot.d_dR_d_bg).norm(), 1e-12 * full.d_dR_d_bg.norm());
    const Matrix3d Pf = full.covariance.topLeftCorner<3, 3>(), Pr = rot.covariance.topLeftCorner<3, 3>();
    EXPECT_LE((Pf - Pr).norm(), 1e-12 * Pf.norm());
    EXPECT_EQ(rot.dv.norm() + rot.dp.norm() + rot.d_dv_d_bg.norm() + rot.d_dp_d_ba.norm(), 0.0);
    EXPECT_LE((full.omega_j_radps - rot.omega_j_radps).norm(), 1e-15);
  }
}

// Merged covariance steps (default 8 ms) against per-sample propagation at 1 kHz, "full" preset
// (rates to ~3 rad/s). The noise density is exact under merging; what changes is the
// linearisation of the merged step, O((w dt_c)^2): measured 6.3e-6 relative (2.3e-5 with 16 ms
// steps); the bound 1e-4 is far below anything that would change the weights, and far above
// that level. The estimates do not depend on the covariance step at all.
TEST(Preintegration, MergedCovarianceStepsMatchPerSamplePropagation) {
  const sim::SimConfig cfg = sim::preset("full");
  const std::vector<ImuSample> s = analytic_samples(cfg, 1000.0, 2.9, 3.6);
  ImuNoise noise;
  double worst = 0;
  for (const auto& w : {std::pair<double, double>{3.0, 3.0333}, std::pair<double, double>{3.1, 3.2},
                        std::pair<double, double>{3.0021, 3.5}}) {
    const Preintegrated fine = preintegrate(s, ns(w.first), ns(w.second), Vector3d::Zero(), Vector3d::Zero(), noise,
                                            20'000'000, nullptr, camimu::CovarianceMode::full, false, 0.0);
    const Preintegrated merged = preintegrate(s, ns(w.first), ns(w.second), Vector3d::Zero(), Vector3d::Zero(), noise,
                                              20'000'000, nullptr, camimu::CovarianceMode::full);
    ASSERT_TRUE(fine.valid && merged.valid);
    const double err = (fine.covariance - merged.covariance).norm() / fine.covariance.norm();
    // Every block, not just the dominant one: the (dv, dp) block weights step 2.
    const Eigen::Matrix<double, 6, 6> Ff = fine.covariance.bottomRightCorner<6, 6>(),
                                      Fm = merged.covariance.bottomRightCorner<6, 6>();
    const double err_vp = (Ff - Fm).norm() / Ff.norm();
    EXPECT_LT(err, 1e-4);
    EXPECT_LT(err_vp, 1e-4);
    worst = std::max({worst, err, err_vp});
    EXPECT_EQ(fine.dv, merged.dv);
    EXPECT_EQ(fine.dR, merged.dR);
    EXPECT_EQ(fine.d_dp_d_bg, merged.d_dp_d_bg);
  }
  std::printf("[ info ] merged 8 ms covariance steps at 1 kHz: max relative change %.2e\n", worst);
}

// (d) Gaps and the IMU span.
TEST(Preintegration, GapsAndWindowsOutsideTheSpanAreInvalid) {
  const sim::SimConfig cfg = sim::preset("full");
  std::vector<ImuSample> s = analytic_samples(cfg, 200.0, 2.9, 3.6);
  // Remove the sample at 3.25 s: one 10 ms step among 5 ms steps.
  s.erase(std::find_if(s.begin(), s.end(), [](const ImuSample& x) { return x.t_ns == ns(3.25); }));
  const int64_t max_step = 7'500'000;  // 1.5 nominal steps
  auto valid = [&](double a, double b, int64_t m) {
    return run(s, a, b, Vector3d::Zero(), Vector3d::Zero(), camimu::CovarianceMode::none, ImuNoise(), m).valid;
  };
  EXPECT_FALSE(valid(3.0, 3.5, max_step));        // crosses the gap
  EXPECT_FALSE(valid(3.0, 3.25, max_step));       // ends inside the gap step
  EXPECT_FALSE(valid(3.25, 3.4, max_step));       // starts inside it
  EXPECT_FALSE(valid(3.2471, 3.2502, max_step));  // lies entirely inside it
  EXPECT_TRUE(valid(3.0, 3.2, max_step));         // clear of it
  EXPECT_TRUE(valid(3.26, 3.5, max_step));
  EXPECT_TRUE(valid(3.0, 3.5, 20'000'000));  // a 10 ms step is not a gap at a 20 ms limit
  // Outside the span [2.9, 3.6] or empty windows.
  EXPECT_FALSE(valid(2.85, 3.0, max_step));
  EXPECT_FALSE(valid(3.5, 3.65, max_step));
  EXPECT_FALSE(valid(3.1, 3.1, max_step));
  EXPECT_FALSE(valid(3.2, 3.1, max_step));
  EXPECT_TRUE(valid(2.9, 3.2, max_step));  // exactly at the first sample
  EXPECT_TRUE(valid(3.3, 3.6, max_step));  // exactly at the last sample
  EXPECT_FALSE(run({}, 3.0, 3.1).valid);
}

// Window ends between samples: the first and last steps are shortened and the measurement is
// interpolated. The result must be as accurate as an aligned window (same bound as (a)), agree
// with a 1 kHz integration of the same window to that bound, and equal the composition of two
// sub-windows split between samples up to the O(dt^3) local difference of one split step.
TEST(Preintegration, InterpolatedBoundariesMatchFinerIntegration) {
  const sim::SimConfig cfg = sim::preset("full");
  const std::vector<ImuSample> s200 = analytic_samples(cfg, 200.0, 2.9, 3.6);
  const std::vector<ImuSample> s1k = analytic_samples(cfg, 1000.0, 2.9, 3.6);
  const double t_i = 3.0013, t_j = 3.4987, T = t_j - t_i;
  const Delta d = truth(cfg, t_i, t_j);
  const Preintegrated p200 = run(s200, t_i, t_j), p1k = run(s1k, t_i, t_j);
  ASSERT_TRUE(p200.valid && p1k.valid);
  const Err e200 = error(p200, d), e1k = error(p1k, d);
  std::printf("[ info ] interpolated window: 200 Hz err rot %.2e v %.2e p %.2e | 1 kHz rot %.2e v %.2e p %.2e\n",
              e200.rot, e200.v, e200.p, e1k.rot, e1k.v, e1k.p);
  EXPECT_LT(e200.rot, 2e-3 * T);
  EXPECT_LT(e200.v, 2e-3 * T);
  EXPECT_LT(e200.p, 2e-3 * T * T);
  EXPECT_LT(e1k.rot, 2e-3 * T / 25.0);
  EXPECT_LT(e1k.v, 2e-3 * T / 25.0);
  EXPECT_LT(e1k.p, 2e-3 * T * T / 25.0);
  EXPECT_LT(lie::log(p1k.dR.transpose() * p200.dR).norm(), 2e-3 * T);
  EXPECT_LT((p1k.dv - p200.dv).norm(), 2e-3 * T);
  EXPECT_LT((p1k.dp - p200.dp).norm(), 2e-3 * T * T);
  // Boundary rates: omega at the window ends, interpolated to the end stamps.
  EXPECT_LT((p1k.omega_i_radps - sim::body_state(cfg, t_i).omega_imu_radps).norm(), 1e-4);
  EXPECT_LT((p1k.omega_j_radps - sim::body_state(cfg, t_j).omega_imu_radps).norm(), 1e-4);

  // Composition: [t_i, t_m] then [t_m, t_j], t_m between samples.
  const double t_m = 3.2219;
  const Preintegrated a = run(s200, t_i, t_m), b = run(s200, t_m, t_j);
  ASSERT_TRUE(a.valid && b.valid);
  const Matrix3d dR = a.dR * b.dR;
  const Vector3d dv = a.dv + a.dR * b.dv;
  const Vector3d dp = a.dp + a.dv * b.dt_s + a.dR * b.dp;
  // One 5 ms step replaced by two midpoint sub-steps: local difference ~ dt^3 |f''| / 8 ~ 2e-6.
  EXPECT_LT(lie::log(p200.dR.transpose() * dR).norm(), 1e-5);
  EXPECT_LT((p200.dv - dv).norm(), 1e-5);
  EXPECT_LT((p200.dp - dp).norm(), 1e-5);
}

}  // namespace

// compose() against one preintegration over the union, split at sample times (200 Hz: one
// covariance step per sample, so the two differ only by rounding): every term, including the
// bias Jacobians and the full 9x9 covariance, at a nonzero bias linearisation and under fast
// 3-axis rotation ("full" preset), for two and for three pieces.
TEST(Preintegration, ComposedPiecesMatchOneIntegrationOverTheUnion) {
  const sim::SimConfig cfg = sim::preset("full");
  const Vector3d bg(0.01, -0.02, 0.015), ba(0.1, -0.05, 0.2);
  const std::vector<ImuSample> s = analytic_samples(cfg, 200.0, 2.9, 3.6, bg, ba);
  ImuNoise noise;
  auto pre = [&](double a, double b) {
    return preintegrate(s, ns(a), ns(b), bg, ba, noise, 20'000'000, nullptr, camimu::CovarianceMode::full);
  };
  const Preintegrated whole = pre(3.0, 3.35);
  for (const Preintegrated& c : {camimu::compose(pre(3.0, 3.1), pre(3.1, 3.35)),
                                 camimu::compose(camimu::compose(pre(3.0, 3.05), pre(3.05, 3.2)), pre(3.2, 3.35))}) {
    ASSERT_TRUE(c.valid);
    EXPECT_EQ(c.t_i_ns, whole.t_i_ns);
    EXPECT_EQ(c.t_j_ns, whole.t_j_ns);
    EXPECT_NEAR(c.dt_s, whole.dt_s, 1e-12);
    // Relative to each term's size; 1e-9 is rounding over ~70 steps, far below any modelling error.
    auto rel = [](const auto& x, const auto& y) { return (x - y).norm() / std::max(1e-12, y.norm()); };
    EXPECT_LT(rel(c.dR, whole.dR), 1e-9);
    EXPECT_LT(rel(c.dv, whole.dv), 1e-9);
    EXPECT_LT(rel(c.dp, whole.dp), 1e-9);
    EXPECT_LT(rel(c.d_dR_d_bg, whole.d_dR_d_bg), 1e-9);
    EXPECT_LT(rel(c.d_dv_d_bg, whole.d_dv_d_bg), 1e-9);
    EXPECT_LT(rel(c.d_dv_d_ba, whole.d_dv_d_ba), 1e-9);
    EXPECT_LT(rel(c.d_dp_d_bg, whole.d_dp_d_bg), 1e-9);
    EXPECT_LT(rel(c.d_dp_d_ba, whole.d_dp_d_ba), 1e-9);
    EXPECT_LT(rel(c.d_dv_d_sa, whole.d_dv_d_sa), 1e-9);
    EXPECT_LT(rel(c.d_dp_d_sa, whole.d_dp_d_sa), 1e-9);
    EXPECT_LT(rel(c.covariance, whole.covariance), 1e-9);
    EXPECT_LT(rel(c.covariance.bottomRightCorner<6, 6>(), whole.covariance.bottomRightCorner<6, 6>()), 1e-9);
    EXPECT_LT(rel(c.omega_i_radps, whole.omega_i_radps), 1e-12);
    EXPECT_LT(rel(c.omega_j_radps, whole.omega_j_radps), 1e-12);
  }
  // A part that crosses a gap or leaves the span makes the composition invalid.
  Preintegrated bad = pre(3.1, 3.35);
  bad.valid = false;
  EXPECT_FALSE(camimu::compose(pre(3.0, 3.1), bad).valid);
  EXPECT_FALSE(camimu::compose(bad, pre(3.35, 3.5)).valid);
}
