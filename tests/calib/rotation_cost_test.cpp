// RotationCost / rotation_residual (docs/math.md §1, exact Jacobians (a*)-(c*); §2 pattern A).
#include "camimu/core/units.hpp"
#include "camimu/calib/rotation_cost.hpp"

#include <ceres/gradient_checker.h>
#include <ceres/manifold.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>
#include <vector>

#include "camimu/calib/right_quaternion_manifold.hpp"
#include "camimu/imu/preintegration.hpp"
#include "camimu/lie/so3.hpp"
#include "support/numeric_jacobian.hpp"
#include "support/random.hpp"

namespace {

using camimu::kDegToRad;
using camimu::rotation_residual;
using camimu::RotationCost;
using camimu::RotationInterval;
using Eigen::Matrix3d;
using Eigen::Quaterniond;
using Eigen::Vector3d;
namespace lie = camimu::lie;
using camimu::test::numeric_jacobian;
using camimu::test::relative_error;

using camimu::test::random_vec;
using camimu::test::uniform;

struct Case {
  RotationInterval m;
  Quaterniond q;
  Vector3d bg;
  double offset_s;
  double drift;  // ppm
  Vector3d e_target;
};

// A random interval and state whose residual is exactly e_target (|e_target| = e_deg):
// pick the camera side (R_cam_i_cam_j, w, offset, R_imu_cam), then set dR = M Exp(-e) Exp(-J db) so that
// A^T M = Exp(e). Ranges follow docs/math.md §1.2: |w| <= 3 rad/s, frame gap 33-200 ms,
// |delta| <= 50 ms, |db| <= 0.05 rad/s; a drift up to 500 ppm off its linearisation point, with
// the interval up to 300 s from the reference stamp (so delta_i, delta_j differ by up to 0.3 ms
// more than the offset's step alone).
// C = Exp(w_i delta_i) R_cam_i_cam_j Exp(-w_j delta_j), delta_k = (offset - d0) + (drift - kappa0) tau_k.
Matrix3d camera_side(const Case& c) {
  const double d_off = c.offset_s - c.m.time_offset_lin_s, d_drift = 1e-6 * (c.drift - c.m.clock_drift_lin_ppm);
  const double delta_i = d_off + d_drift * c.m.tau_i_s, delta_j = d_off + d_drift * c.m.tau_j_s;
  return lie::exp(c.m.w_i_radps * delta_i) * c.m.R_cam_i_cam_j * lie::exp(-c.m.w_j_radps * delta_j);
}

Case make_case(std::mt19937_64& rng, double e_deg, bool weighted = true) {
  Case c;
  std::normal_distribution<double> n(0.0, 1.0);
  c.q = Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized();
  const double T = uniform(rng, 0.033, 0.2);
  c.m.gyro_bias_lin_radps = random_vec(rng, 0.01);
  c.bg = c.m.gyro_bias_lin_radps + random_vec(rng, 0.02);
  c.m.d_dR_d_bg = -T * Matrix3d::Identity() + T * 0.1 * Matrix3d::Random();
  c.m.w_i_radps = random_vec(rng, 1.5);
  c.m.w_j_radps = random_vec(rng, 1.5);
  c.m.R_cam_i_cam_j = lie::exp(random_vec(rng, 1.5) * T);
  c.m.time_offset_lin_s = uniform(rng, -0.02, 0.02);
  c.offset_s = c.m.time_offset_lin_s + uniform(rng, -0.05, 0.05);
  c.m.clock_drift_lin_ppm = uniform(rng, -200.0, 200.0);
  c.drift = c.m.clock_drift_lin_ppm + uniform(rng, -500.0, 500.0);
  c.m.tau_i_s = uniform(rng, -300.0, 300.0);
  c.m.tau_j_s = c.m.tau_i_s + T;
  if (weighted) {
    // A non-trivial upper-triangular L (sigma ~ 0.01 rad) so the weighting path is exercised.
    Matrix3d L = Matrix3d::Zero();
    for (int r = 0; r < 3; ++r)
      for (int k = r; k < 3; ++k) L(r, k) = (r == k ? uniform(rng, 50.0, 150.0) : uniform(rng, -20.0, 20.0));
    c.m.sqrt_information = L;
  }
  c.e_target = e_deg * kDegToRad * random_vec(rng, 1.0).normalized();
  const Matrix3d R_imu_cam = c.q.toRotationMatrix();
  const Matrix3d C = camera_side(c);
  const Matrix3d M = R_imu_cam * C * R_imu_cam.transpose();
  const Vector3d Jdb = c.m.d_dR_d_bg * (c.bg - c.m.gyro_bias_lin_radps);
  c.m.dR = M * lie::exp(-c.e_target) * lie::exp(-Jdb);
  return c;
}

struct Numeric {
  Eigen::MatrixXd phi, bg, offset, drift;
};
// Tangent central differences (h = 1e-6, error ~1e-10 absolute; numeric_jacobian.hpp).
Numeric numeric(const Case& c) {
  Numeric out;
  auto fq = [&](const Quaterniond& q) -> Eigen::VectorXd {
    return rotation_residual(c.m, q, c.bg, c.offset_s, c.drift);
  };
  auto plus_q = [](const Quaterniond& q, const Eigen::VectorXd& d) -> Quaterniond {
    return q * lie::exp_q(Vector3d(d));
  };
  out.phi = numeric_jacobian(fq, plus_q, c.q, 3);
  auto fb = [&](const Vector3d& b) -> Eigen::VectorXd { return rotation_residual(c.m, c.q, b, c.offset_s, c.drift); };
  out.bg = numeric_jacobian(fb, camimu::test::AdditivePlus(), c.bg, 3);
  auto fo = [&](const Eigen::Matrix<double, 1, 1>& o) -> Eigen::VectorXd {
    return rotation_residual(c.m, c.q, c.bg, o(0), c.drift);
  };
  out.offset = numeric_jacobian(fo, camimu::test::AdditivePlus(), Eigen::Matrix<double, 1, 1>(c.offset_s), 1);
  // The drift differenced in units of 1000 ppm: h = 1e-6 of them moves the ends by 0.3 us at
  // tau = 300 s, as h moves the offset above (h = 1e-6 ppm would be lost in rounding).
  auto fd = [&](const Eigen::Matrix<double, 1, 1>& kppm) -> Eigen::VectorXd {
    return rotation_residual(c.m, c.q, c.bg, c.offset_s, 1e3 * kppm(0));
  };
  out.drift = 1e-3 * numeric_jacobian(fd, camimu::test::AdditivePlus(), Eigen::Matrix<double, 1, 1>(1e-3 * c.drift), 1);
  return out;
}

TEST(RotationCost, ResidualHasTheConstructedSize) {
  std::mt19937_64 rng(31);
  for (double e_deg : {0.1, 20.0}) {
    const Case c = make_case(rng, e_deg);
    EXPECT_LE((rotation_residual(c.m, c.q, c.bg, c.offset_s, c.drift) - c.e_target).norm(), 1e-12);
  }
}

// GradientChecker differentiates the cost in the ambient space (Ridders) and multiplies by the
// manifold's PlusJacobian, exactly as the solver does (docs/math.md §2). With pattern A the lifted
// analytic Jacobian is exact; the math note measured 1.1e-12, so 1e-7 leaves 5 orders of margin
// yet fails for the seed J^T forms (2e-2 at 10-30 deg) and for any pattern-B/D mismatch (~1).
TEST(RotationCost, GradientCheckerPassesThroughRightQuaternionManifold) {
  std::mt19937_64 rng(32);
  camimu::RightQuaternionManifold qm;
  const std::vector<const ceres::Manifold*> manifolds = {&qm, nullptr, nullptr, nullptr};
  ceres::NumericDiffOptions options;
  for (double e_deg : {0.1, 10.0, 20.0, 30.0}) {
    double worst = 0.0;
    for (int trial = 0; trial < 20; ++trial) {
      const Case c = make_case(rng, e_deg);
      RotationCost cost(c.m);
      ceres::GradientChecker checker(&cost, &manifolds, options);
      double q[4] = {c.q.x(), c.q.y(), c.q.z(), c.q.w()};
      double bg[3] = {c.bg.x(), c.bg.y(), c.bg.z()};
      double off[1] = {c.offset_s}, drift[1] = {c.drift};
      const double* params[4] = {q, bg, off, drift};
      ceres::GradientChecker::ProbeResults results;
      EXPECT_TRUE(checker.Probe(params, 1e-7, &results)) << "|e| " << e_deg << " deg\n" << results.error_log;
      worst = std::max(worst, results.maximum_relative_error);
    }
    RecordProperty("gradient_checker_max_rel_err_" + std::to_string(static_cast<int>(e_deg * 10)),
                   std::to_string(worst));
    std::printf("[ info ] RotationCost GradientChecker |e| = %4.1f deg: max relative error %.2e\n", e_deg, worst);
  }
}

// Tangent-space central differences of rotation_residual() against (a*), (b*), (c*). The
// Jacobians are O(0.1-3) and the numeric error ~1e-10, so relative 1e-6 is loose for exact
// formulas but tight enough to catch any first-order mistake (the seed's gap at 0.1 deg is 2e-7
// relative, which the dedicated test below resolves).
TEST(RotationCost, AnalyticTangentJacobiansMatchCentralDifferences) {
  std::mt19937_64 rng(33);
  for (double e_deg : {0.1, 10.0, 30.0}) {
    double worst = 0.0;
    for (int trial = 0; trial < 50; ++trial) {
      const Case c = make_case(rng, e_deg);
      Matrix3d J_phi, J_bg;
      Vector3d J_off, J_drift;
      rotation_residual(c.m, c.q, c.bg, c.offset_s, c.drift, &J_phi, &J_bg, &J_off, &J_drift);
      const Numeric nj = numeric(c);
      const double ephi = relative_error(J_phi, nj.phi), ebg = relative_error(J_bg, nj.bg),
                   eoff = relative_error(J_off, nj.offset), edrift = relative_error(J_drift, nj.drift);
      EXPECT_LT(ephi, 1e-6) << e_deg;
      EXPECT_LT(ebg, 1e-6) << e_deg;
      EXPECT_LT(eoff, 1e-6) << e_deg;
      EXPECT_LT(edrift, 1e-6) << e_deg;
      worst = std::max({worst, ephi, ebg, eoff, edrift});
    }
    std::printf("[ info ] rotation_residual tangent Jacobians |e| = %4.1f deg: max relative error %.2e\n", e_deg,
                worst);
  }
}

// The gyro correction T_g's columns (rotation_residual.hpp, IMU intrinsics): a cost over q, b_g,
// offset, drift and T_g (9, column-major) built on linearise_rotation_tg, checked by
// GradientChecker through the quaternion manifold and T_g's columns by central differences, at
// residuals of 0.1-30 deg, T_g,lin up to 3 % from identity and T_g 1 % from it. Bounds as the
// tests above (exact formulas; numeric error ~1e-10). The first 8 columns equal
// linearise_rotation's when the interval has no intrinsics, and T_g's are then zero.
class RotationCostTg : public ceres::SizedCostFunction<3, 4, 3, 1, 1, 9> {
 public:
  explicit RotationCostTg(const RotationInterval& m) : m_(m) {}
  bool Evaluate(double const* const* p, double* residuals, double** jacobians) const override {
    const Quaterniond q(p[0][3], p[0][0], p[0][1], p[0][2]);
    const camimu::RotationLinearisationTg t =
        camimu::linearise_rotation_tg(m_, q, Vector3d(p[1]), p[2][0], p[3][0], Eigen::Map<const Matrix3d>(p[4]));
    Vector3d::Map(residuals) = t.residual;
    if (!jacobians) return true;
    if (jacobians[0])
      Eigen::Matrix<double, 3, 4, Eigen::RowMajor>::Map(jacobians[0]) =
          camimu::lift_quaternion_jacobian<3>(Matrix3d(t.jacobian.leftCols<3>()), p[0]);
    if (jacobians[1]) Eigen::Matrix<double, 3, 3, Eigen::RowMajor>::Map(jacobians[1]) = t.jacobian.middleCols<3>(3);
    if (jacobians[2]) Vector3d::Map(jacobians[2]) = t.jacobian.col(6);
    if (jacobians[3]) Vector3d::Map(jacobians[3]) = t.jacobian.col(7);
    if (jacobians[4]) Eigen::Matrix<double, 3, 9, Eigen::RowMajor>::Map(jacobians[4]) = t.jacobian.rightCols<9>();
    return true;
  }

 private:
  RotationInterval m_;
};

TEST(RotationCost, GyroMatrixJacobiansPassGradientCheckerAndCentralDifferences) {
  std::mt19937_64 rng(35);
  camimu::RightQuaternionManifold qm;
  const std::vector<const ceres::Manifold*> manifolds = {&qm, nullptr, nullptr, nullptr, nullptr};
  ceres::NumericDiffOptions options;
  for (double e_deg : {0.1, 10.0, 30.0}) {
    double worst_checker = 0.0, worst_tg = 0.0;
    for (int trial = 0; trial < 20; ++trial) {
      Case c = make_case(rng, e_deg);
      const double T = c.m.tau_j_s - c.m.tau_i_s;
      auto ij = std::make_shared<camimu::IntrinsicsJacobians>();
      ij->gyro_correction_lin = Matrix3d::Identity() + 0.03 * Matrix3d::Random();
      ij->d_dR_d_tg = T * 1.5 * Eigen::Matrix<double, 3, 9>::Random();
      // Without intrinsics: the first 8 columns are linearise_rotation's, T_g's zero.
      const Matrix3d Tg = ij->gyro_correction_lin + 0.01 * Matrix3d::Random();
      {
        const camimu::RotationLinearisation a = camimu::linearise_rotation(c.m, c.q, c.bg, c.offset_s, c.drift);
        const camimu::RotationLinearisationTg b =
            camimu::linearise_rotation_tg(c.m, c.q, c.bg, c.offset_s, c.drift, Tg);
        EXPECT_EQ(a.residual, b.residual);
        EXPECT_EQ(a.jacobian, b.jacobian.leftCols<8>());
        EXPECT_EQ(b.jacobian.rightCols<9>().norm(), 0.0);
      }
      c.m.intrinsics = ij;
      RotationCostTg cost(c.m);
      ceres::GradientChecker checker(&cost, &manifolds, options);
      double q[4] = {c.q.x(), c.q.y(), c.q.z(), c.q.w()};
      double bg[3] = {c.bg.x(), c.bg.y(), c.bg.z()};
      double off[1] = {c.offset_s}, drift[1] = {c.drift};
      Matrix3d tg = Tg;
      const double* params[5] = {q, bg, off, drift, tg.data()};
      ceres::GradientChecker::ProbeResults results;
      EXPECT_TRUE(checker.Probe(params, 1e-7, &results)) << "|e| " << e_deg << " deg\n" << results.error_log;
      worst_checker = std::max(worst_checker, results.maximum_relative_error);
      auto f = [&](const Eigen::VectorXd& t) -> Eigen::VectorXd {
        return camimu::rotation_residual_tg(c.m, c.q, c.bg, c.offset_s, c.drift, Eigen::Map<const Matrix3d>(t.data()));
      };
      const Eigen::VectorXd t0 = Eigen::Map<const Eigen::Matrix<double, 9, 1>>(Tg.data());
      const Eigen::MatrixXd J = numeric_jacobian(f, camimu::test::AdditivePlus(), t0, 9);
      const camimu::RotationLinearisationTg l = camimu::linearise_rotation_tg(c.m, c.q, c.bg, c.offset_s, c.drift, Tg);
      const Eigen::MatrixXd analytic = c.m.sqrt_information.inverse() * l.jacobian.rightCols<9>();
      const double e = relative_error(analytic, J);
      EXPECT_LT(e, 1e-6) << e_deg;
      worst_tg = std::max(worst_tg, e);
    }
    std::printf("[ info ] rotation T_g columns |e| = %4.1f deg: GradientChecker %.2e, central differences %.2e\n",
                e_deg, worst_checker, worst_tg);
  }
}

// The seed's (a) uses J_r(e)^T where the exact factor is J_r^-1(e) (docs/math.md §1.2): both equal
// I + e^/2 + O(e^2), so the seed form is right only to first order. Expected gaps: ~2e-7 at
// 0.1 deg (theta^2/12 ~ 2.5e-7), ~1e-2 at 20-30 deg; ours is exact at both.
TEST(RotationCost, SeedTransposeFormIsOnlyFirstOrder) {
  std::mt19937_64 rng(34);
  for (double e_deg : {0.1, 25.0}) {
    std::vector<double> seed_err, ours_err;
    for (int trial = 0; trial < 30; ++trial) {
      const Case c = make_case(rng, e_deg);
      Matrix3d J_phi;
      const Vector3d e = rotation_residual(c.m, c.q, c.bg, c.offset_s, c.drift, &J_phi);
      const Matrix3d C = camera_side(c);
      const Matrix3d R_imu_cam = c.q.toRotationMatrix();
      const Matrix3d J_seed = lie::right_jacobian(e).transpose() * R_imu_cam * (C.transpose() - Matrix3d::Identity());
      const Numeric nj = numeric(c);
      seed_err.push_back(relative_error(J_seed, nj.phi));
      ours_err.push_back(relative_error(J_phi, nj.phi));
    }
    std::sort(seed_err.begin(), seed_err.end());
    const double seed_median = seed_err[seed_err.size() / 2];
    const double ours_max = *std::max_element(ours_err.begin(), ours_err.end());
    std::printf("[ info ] |e| = %4.1f deg: seed J_r^T form median %.2e (min %.2e, max %.2e); exact J_r^-1 max %.2e\n",
                e_deg, seed_median, seed_err.front(), seed_err.back(), ours_max);
    EXPECT_LT(ours_max, 1e-6);
    if (e_deg < 1.0) {
      EXPECT_GT(seed_median, 2e-8);      // resolvable above the ~1e-9 numeric floor ...
      EXPECT_LT(seed_err.back(), 1e-6);  // ... but small: first order is right
    } else {
      EXPECT_GT(seed_err.front(), 1e-3);  // every case: O(|e|^2) error
    }
  }
}

// Sign of the time offset (DESIGN §1: t_imu = t_cam + time_offset_s). An analytic camera
// rotation Rc(tau) on the IMU clock; the IMU body is R_b(tau) = Rc(tau) R_imu_cam^T. The IMU
// window is [s_i + d0, s_j + d0] (d0 = time_offset_lin_s); the pose stamped s_k is
// Rc(s_k + d_true) with d_true = d0 + delta_true. Then |e(time_offset_s)| must be smallest at
// time_offset_s = d0 + delta_true, not at d0 - delta_true.
TEST(RotationCost, TimeOffsetSignConvention) {
  const Vector3d a(0.8, -1.1, 0.6), b(1.5, 0.9, -1.2);  // rad/s and rad/s^2: w varies, so t_d is observable
  auto Rc = [&](double tau) -> Matrix3d { return lie::exp(a * tau) * lie::exp(b * tau * tau); };
  // Body-frame rate of Rc: Rc^T dRc/dtau = [Exp(-b tau^2) a + 2 tau b]x.
  auto wc = [&](double tau) -> Vector3d { return lie::exp(-b * tau * tau) * a + 2.0 * tau * b; };
  const Matrix3d R_imu_cam = lie::exp(Vector3d(0.3, -1.2, 2.0));
  const double d0 = 0.004, delta_true = 0.007, s_i = 0.30, s_j = 0.40;
  const double d_true = d0 + delta_true;

  RotationInterval m;
  m.dR = (Rc(s_i + d0) * R_imu_cam.transpose()).transpose() * (Rc(s_j + d0) * R_imu_cam.transpose());
  m.R_cam_i_cam_j = Rc(s_i + d_true).transpose() * Rc(s_j + d_true);
  m.w_i_radps = wc(s_i + d_true);
  m.w_j_radps = wc(s_j + d_true);
  m.time_offset_lin_s = d0;
  const Quaterniond q(R_imu_cam);

  double best_offset = 0.0, best = 1e300;
  for (int k = -20; k <= 20; ++k) {  // d0 + (-20 .. 20) ms, 1 ms steps
    const double off = d0 + 1e-3 * k;
    const double r = rotation_residual(m, q, Vector3d::Zero(), off, 0.0).norm();
    if (r < best) best = r, best_offset = off;
  }
  // |de/d offset| ~ |w_j - C^T w_i| ~ 0.3 rad/s, so 1 ms moves |e| by ~3e-4 rad, while the
  // linearised shift's model error is ~|dw/dt| delta^2 / 2 ~ 1e-4 rad: the scan minimum lands
  // within 1 ms of the truth.
  EXPECT_NEAR(best_offset, d_true, 1.01e-3) << "best residual " << best;
  EXPECT_LT(best, 2e-4);
  const double r_wrong = rotation_residual(m, q, Vector3d::Zero(), d0 - delta_true, 0.0).norm();
  const double r_lin = rotation_residual(m, q, Vector3d::Zero(), d0, 0.0).norm();
  EXPECT_GT(r_wrong, 10.0 * best);
  EXPECT_GT(r_wrong, r_lin);
  std::printf("[ info ] offset scan: best %.4f s (truth %.4f), |e| best %.2e, at d0 %.2e, at d0 - delta %.2e\n",
              best_offset, d_true, best, r_lin, r_wrong);
}

// Sign of the drift (docs/math.md §3b: t_imu = t_cam + d0 + kappa (t_cam - t_ref)). The same
// analytic rotation; an interval far from the reference (tau ~ 100 s) whose poses describe IMU
// instants s_k + d0 + 1e-6 ppm_true tau_k. The IMU window is at kappa = 0 (the offset d0 at both
// ends), so the residual must be smallest at ppm_true and not at -ppm_true.
TEST(RotationCost, ClockDriftSignConvention) {
  const Vector3d a(0.8, -1.1, 0.6), b(1.5, 0.9, -1.2);
  auto Rc = [&](double tau) -> Matrix3d { return lie::exp(a * tau) * lie::exp(b * tau * tau); };
  auto wc = [&](double tau) -> Vector3d { return lie::exp(-b * tau * tau) * a + 2.0 * tau * b; };
  const Matrix3d R_imu_cam = lie::exp(Vector3d(0.3, -1.2, 2.0));
  // The analytic motion is evaluated near 0.3-0.4 s; tau (the distance to the reference stamp)
  // is a separate number, as if t_ref were 100 s earlier.
  const double d0 = 0.004, s_i = 0.30, s_j = 0.40, tau_i = 100.0, tau_j = 100.1, ppm_true = 70.0;
  RotationInterval m;
  m.dR = (Rc(s_i + d0) * R_imu_cam.transpose()).transpose() * (Rc(s_j + d0) * R_imu_cam.transpose());
  const double di = d0 + 1e-6 * ppm_true * tau_i, dj = d0 + 1e-6 * ppm_true * tau_j;  // 11 ms at both ends
  m.R_cam_i_cam_j = Rc(s_i + di).transpose() * Rc(s_j + dj);
  m.w_i_radps = wc(s_i + di);
  m.w_j_radps = wc(s_j + dj);
  m.time_offset_lin_s = d0;
  m.tau_i_s = tau_i;
  m.tau_j_s = tau_j;
  const Quaterniond q(R_imu_cam);
  double best_ppm = 0.0, best = 1e300;
  for (int k = -20; k <= 20; ++k) {  // -200 .. 200 ppm in 10 ppm steps (1 ms at tau = 100 s)
    const double ppm = 10.0 * k;
    const double r = rotation_residual(m, q, Vector3d::Zero(), d0, ppm).norm();
    if (r < best) best = r, best_ppm = ppm;
  }
  // As the offset test: 1 ms of offset (10 ppm here) moves |e| by ~3e-4 rad against a model error
  // of ~1e-4 rad, so the minimum lands within one step of the truth.
  EXPECT_NEAR(best_ppm, ppm_true, 10.1) << "best residual " << best;
  EXPECT_GT(rotation_residual(m, q, Vector3d::Zero(), d0, -ppm_true).norm(), 10.0 * best);
}

}  // namespace
