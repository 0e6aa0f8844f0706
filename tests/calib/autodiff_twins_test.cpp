// The analytic costs and per-interval linearisations against their AutoDiff twins
// (tests/calib/autodiff_twins.hpp): residuals and every Jacobian block to 1e-9 relative
// (Frobenius, per block), at random states with large and small residuals.
//
// RotationCost and TranslationCost are compared block by block in their ambient parameters, as
// Ceres sees them: at |q| = 1 the lifted J_tan 4 P(q)^T equals the derivative of the twin's
// R(q / |q|) (both vanish along q, and 4 P P^T = I - q q^T). The linearisations the solve sums
// (linearise_rotation_tg: rotation_normal_equations.cpp; linearise_translation:
// velocity_elimination.cpp) are tangent Jacobians: the twin's quaternion block times P(q).
// The twins share no code with the analytic side but lie/so3.hpp's templates and Eigen's
// quaternion. Measured: Jacobians within 8e-15, residuals within 2e-10 (the 1e-4 deg rotation
// residuals, from rounding in A^T M); a factor 1.00001 on one Jacobian block (drift, T_g, m,
// the free scale's extra term) fails its test at 1e-5.
#include "camimu/core/units.hpp"
#include "calib/autodiff_twins.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <random>
#include <vector>

#include "camimu/calib/right_quaternion_manifold.hpp"
#include "camimu/calib/rotation_cost.hpp"
#include "camimu/calib/translation_cost.hpp"
#include "camimu/imu/preintegration.hpp"
#include "camimu/lie/so3.hpp"
#include "support/numeric_jacobian.hpp"
#include "support/random.hpp"

namespace {

using camimu::kDegToRad;
using camimu::RotationInterval;
using camimu::TranslationInterval;
using camimu::TranslationState;
using camimu::test::random_vec;
using camimu::test::relative_error;
using camimu::test::uniform;
using Eigen::Matrix3d;
using Eigen::MatrixXd;
using Eigen::Quaterniond;
using Eigen::Vector3d;
using Eigen::VectorXd;
namespace lie = camimu::lie;

constexpr double kTol = 1e-9;

// Residual and ambient Jacobian blocks of a cost. The blocks start as NaN, so one the cost does
// not fill fails every comparison.
struct Evaluation {
  VectorXd r;
  std::vector<MatrixXd> J;
};
Evaluation evaluate(const ceres::CostFunction& f, const std::vector<const double*>& params) {
  using RowMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  const int nr = f.num_residuals();
  const std::vector<int32_t>& sizes = f.parameter_block_sizes();
  std::vector<std::vector<double>> jac(sizes.size());
  std::vector<double*> jp;
  for (size_t b = 0; b < sizes.size(); ++b) {
    jac[b].assign(static_cast<size_t>(nr * sizes[b]), std::numeric_limits<double>::quiet_NaN());
    jp.push_back(jac[b].data());
  }
  Evaluation out;
  out.r = VectorXd::Constant(nr, std::numeric_limits<double>::quiet_NaN());
  EXPECT_TRUE(f.Evaluate(params.data(), out.r.data(), jp.data()));
  for (size_t b = 0; b < sizes.size(); ++b) out.J.push_back(Eigen::Map<const RowMat>(jac[b].data(), nr, sizes[b]));
  return out;
}

// Largest relative error seen, for the info line; each comparison is also an expectation.
struct Worst {
  double residual = 0, jacobian = 0;
  // `scale`: the whitened size of the terms a residual is the difference of (a tiny residual
  // keeps their rounding, ~1e-16 of them, so it is compared relative to them).
  void residual_close(const VectorXd& analytic, const VectorXd& twin, const char* what, double scale = 0) {
    const double e = (analytic - twin).norm() / std::max({twin.norm(), scale, 1e-300});
    EXPECT_LE(e, kTol) << what << " residual";
    residual = std::max(residual, e);
  }
  void jacobian_close(const MatrixXd& analytic, const MatrixXd& twin, const char* what, int block) {
    const double e = relative_error(analytic, twin);
    EXPECT_LE(e, kTol) << what << " block " << block;
    jacobian = std::max(jacobian, e);
  }
};

// ---- rotation ------------------------------------------------------------------------------------

struct RotationCase {
  RotationInterval m;
  Eigen::Vector4d q;  // x y z w, unit
  Vector3d bg;
  double offset = 0, drift = 0;
  Matrix3d T_g = Matrix3d::Identity();
};

// A random interval and state with |e| = e_deg (docs/math.md §1.2 ranges, as rotation_cost_test:
// |w| <= 3 rad/s, frame gap 33-200 ms, offset step <= 50 ms, drift step <= 500 ppm at up to 300 s
// from the reference stamp); dR = M Exp(-e) Exp(-dphi) makes A^T M = Exp(e). With `intrinsics`
// the gyro correction T_g is off its linearisation too (dphi = J db + J_T vec(T_g - T_g,lin));
// `at_linearisation` puts offset, drift, bias and T_g exactly there (every Exp at zero angle).
RotationCase make_rotation_case(std::mt19937_64& rng, double e_deg, bool intrinsics, bool at_linearisation) {
  RotationCase c;
  std::normal_distribution<double> n(0.0, 1.0);
  const Quaterniond q = Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized();
  c.q = q.coeffs();
  const double T = uniform(rng, 0.033, 0.2);
  RotationInterval& m = c.m;
  m.gyro_bias_lin_radps = random_vec(rng, 0.01);
  m.d_dR_d_bg = -T * Matrix3d::Identity() + T * 0.1 * Matrix3d::Random();
  m.w_i_radps = random_vec(rng, 1.5);
  m.w_j_radps = random_vec(rng, 1.5);
  m.R_cam_i_cam_j = lie::exp(random_vec(rng, 1.5) * T);
  m.time_offset_lin_s = uniform(rng, -0.02, 0.02);
  m.clock_drift_lin_ppm = uniform(rng, -200.0, 200.0);
  m.tau_i_s = uniform(rng, -300.0, 300.0);
  m.tau_j_s = m.tau_i_s + T;
  Matrix3d L = Matrix3d::Zero();
  for (int r = 0; r < 3; ++r)
    for (int k = r; k < 3; ++k) L(r, k) = (r == k ? uniform(rng, 50.0, 150.0) : uniform(rng, -20.0, 20.0));
  m.sqrt_information = L;
  c.bg = m.gyro_bias_lin_radps + random_vec(rng, 0.02);
  c.offset = m.time_offset_lin_s + uniform(rng, -0.05, 0.05);
  c.drift = m.clock_drift_lin_ppm + uniform(rng, -500.0, 500.0);
  Vector3d dphi = m.d_dR_d_bg * (c.bg - m.gyro_bias_lin_radps);
  if (intrinsics) {
    auto ij = std::make_shared<camimu::IntrinsicsJacobians>();
    ij->gyro_correction_lin = Matrix3d::Identity() + 0.01 * Matrix3d::Random();
    ij->d_dR_d_tg = T * Eigen::Matrix<double, 3, 9>::Random();
    m.intrinsics = ij;
    c.T_g = ij->gyro_correction_lin + 0.02 * Matrix3d::Random();
    const Matrix3d dT = c.T_g - ij->gyro_correction_lin;
    dphi += ij->d_dR_d_tg * Eigen::Map<const Eigen::Matrix<double, 9, 1>>(dT.data());
  }
  if (at_linearisation) {
    c.bg = m.gyro_bias_lin_radps;
    c.offset = m.time_offset_lin_s;
    c.drift = m.clock_drift_lin_ppm;
    if (intrinsics) c.T_g = m.intrinsics->gyro_correction_lin;
    dphi.setZero();
  }
  const double d_drift = 1e-6 * (c.drift - m.clock_drift_lin_ppm), d_off = c.offset - m.time_offset_lin_s;
  const Matrix3d C = lie::exp(m.w_i_radps * (d_off + d_drift * m.tau_i_s)) * m.R_cam_i_cam_j *
                     lie::exp(-m.w_j_radps * (d_off + d_drift * m.tau_j_s));
  const Matrix3d R_imu_cam = q.toRotationMatrix();
  const Matrix3d M = R_imu_cam * C * R_imu_cam.transpose();
  const Vector3d e = e_deg * kDegToRad * random_vec(rng, 1.0).normalized();
  m.dR = M * lie::exp(-e) * lie::exp(-dphi);
  return c;
}

TEST(AutoDiffTwins, RotationCostMatchesItsTwin) {
  std::mt19937_64 rng(311);
  Worst worst;
  int compared = 0;
  for (double e_deg : {30.0, 1e-4})
    for (bool at_lin : {false, true})
      for (int trial = 0; trial < 6; ++trial) {
        const RotationCase c = make_rotation_case(rng, e_deg, false, at_lin);
        const camimu::RotationCost analytic(c.m);
        const auto twin = camimu::test::dynamic_twin<3, 4, 3, 1, 1>(camimu::test::RotationTwin{c.m});
        const std::vector<const double*> params = {c.q.data(), c.bg.data(), &c.offset, &c.drift};
        const Evaluation a = evaluate(analytic, params), d = evaluate(*twin, params);
        worst.residual_close(a.r, d.r, "RotationCost");
        for (int b = 0; b < 4; ++b) worst.jacobian_close(a.J[b], d.J[b], "RotationCost", b);
        // The residual is the constructed one: the cases do reach 30 deg and 1e-4 deg.
        EXPECT_NEAR((c.m.sqrt_information.inverse() * d.r).norm(), e_deg * kDegToRad, 1e-9 * e_deg * kDegToRad);
        ++compared;
      }
  EXPECT_EQ(compared, 24);
  std::printf("[ info ] RotationCost vs twin: max relative error residual %.1e, Jacobians %.1e\n", worst.residual,
              worst.jacobian);
}

// The per-interval rows the compressed step-1 block sums when T_g is free (17 tangent columns:
// rotation 3, gyro bias 3, offset 1, drift 1, T_g 9); intervals without intrinsics have zero T_g
// columns in both.
TEST(AutoDiffTwins, RotationLinearisationWithGyroCorrectionMatchesItsTwin) {
  std::mt19937_64 rng(312);
  Worst worst;
  for (bool intrinsics : {true, false})
    for (double e_deg : {30.0, 1e-4})
      for (bool at_lin : {false, true})
        for (int trial = 0; trial < 4; ++trial) {
          const RotationCase c = make_rotation_case(rng, e_deg, intrinsics, at_lin);
          const Quaterniond q(c.q(3), c.q(0), c.q(1), c.q(2));
          const camimu::RotationLinearisationTg t =
              camimu::linearise_rotation_tg(c.m, q, c.bg, c.offset, c.drift, c.T_g);
          const auto twin = camimu::test::dynamic_twin<3, 4, 3, 1, 1, 9>(camimu::test::RotationTwinTg{c.m});
          const std::vector<const double*> params = {c.q.data(), c.bg.data(), &c.offset, &c.drift, c.T_g.data()};
          const Evaluation d = evaluate(*twin, params);
          const MatrixXd d_r_d_phi = d.J[0] * camimu::right_quaternion_plus_jacobian(c.q.data());
          worst.residual_close(t.residual, d.r, "linearise_rotation_tg");
          worst.jacobian_close(t.jacobian.leftCols<3>(), d_r_d_phi, "linearise_rotation_tg", 0);
          worst.jacobian_close(t.jacobian.middleCols<3>(3), d.J[1], "linearise_rotation_tg", 1);
          worst.jacobian_close(t.jacobian.col(6), d.J[2], "linearise_rotation_tg", 2);
          worst.jacobian_close(t.jacobian.col(7), d.J[3], "linearise_rotation_tg", 3);
          worst.jacobian_close(t.jacobian.rightCols<9>(), d.J[4], "linearise_rotation_tg", 4);
          EXPECT_EQ(t.jacobian.rightCols<9>().norm() > 0, intrinsics);
        }
  std::printf("[ info ] linearise_rotation_tg vs twin: max relative error residual %.1e, Jacobians %.1e\n",
              worst.residual, worst.jacobian);
}

// ---- translation ---------------------------------------------------------------------------------

// Random interval data and state (as translation_cost_test), into fresh `m` and `x`: a
// non-optimal state with residuals O(0.1-1), or, with `small`, dv and dp moved so that the
// residual is ~1e-6 m/s, 1e-7 m.
// With `intrinsics` the interval carries m and T_g Jacobians; with `free_intrinsics` the state
// has m and T_g off 0 and I (else at them, as TranslationCost holds them).
void make_translation_case(std::mt19937_64& rng, bool small, bool per_scale, bool intrinsics, bool free_intrinsics,
                           TranslationInterval& m, TranslationState& x) {
  std::normal_distribution<double> n(0.0, 1.0);
  m.dt_s = uniform(rng, 0.05, 0.2);
  m.dv = random_vec(rng, 1.0);
  m.dp = random_vec(rng, 0.1);
  m.d_dv_d_bg = 0.05 * Matrix3d::Random();
  m.d_dv_d_ba = -m.dt_s * Matrix3d::Identity() + 0.01 * Matrix3d::Random();
  m.d_dp_d_bg = 0.01 * Matrix3d::Random();
  m.d_dp_d_ba = -0.5 * m.dt_s * m.dt_s * Matrix3d::Identity() + 0.001 * Matrix3d::Random();
  m.d_dv_d_sa = 10.0 * m.dt_s * lie::exp(random_vec(rng, 1.0));
  m.d_dp_d_sa = 5.0 * m.dt_s * m.dt_s * lie::exp(random_vec(rng, 1.0));
  m.gyro_bias_lin_radps = random_vec(rng, 0.01);
  m.accel_bias_lin_mps2 = random_vec(rng, 0.05);
  m.R_world_cam_i = lie::exp(random_vec(rng, 1.5));
  m.R_world_cam_j = m.R_world_cam_i * lie::exp(random_vec(rng, 0.3));
  m.p_world_cam_i = random_vec(rng, 1.0);
  m.p_world_cam_j = m.p_world_cam_i + random_vec(rng, 0.2);
  m.position_per_scale = per_scale;
  Eigen::Matrix<double, 6, 6> L = Eigen::Matrix<double, 6, 6>::Zero();
  for (int r = 0; r < 6; ++r)
    for (int k = r; k < 6; ++k) L(r, k) = (r == k ? uniform(rng, 5.0, 50.0) : uniform(rng, -3.0, 3.0));
  m.sqrt_information = L;
  if (intrinsics) {
    auto ij = std::make_shared<camimu::IntrinsicsJacobians>();
    ij->gyro_correction_lin = Matrix3d::Identity() + 0.02 * Matrix3d::Random();
    ij->d_dv_d_tg = 10.0 * m.dt_s * Eigen::Matrix<double, 3, 9>::Random();
    ij->d_dp_d_tg = 5.0 * m.dt_s * m.dt_s * Eigen::Matrix<double, 3, 9>::Random();
    ij->d_dv_d_ma = 10.0 * m.dt_s * Matrix3d::Random();
    ij->d_dp_d_ma = 5.0 * m.dt_s * m.dt_s * Matrix3d::Random();
    m.intrinsics = ij;
  }
  x.q_imu_cam = Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized();
  x.gyro_bias_radps = m.gyro_bias_lin_radps + random_vec(rng, 0.02);
  x.v_i = random_vec(rng, 1.0);
  x.v_j = random_vec(rng, 1.0);
  x.gravity_unit = random_vec(rng, 1.0).normalized();
  x.p_imu_cam_m = random_vec(rng, 0.1);
  x.accel_bias_mps2 = m.accel_bias_lin_mps2 + random_vec(rng, 0.05);
  x.log_scale = uniform(rng, -0.3, 0.3);
  x.accel_scale = Vector3d::Ones() + random_vec(rng, 0.05);
  if (free_intrinsics) {
    x.accel_misalignment = random_vec(rng, 0.01);
    x.gyro_correction = Matrix3d::Identity() + 0.02 * Matrix3d::Random();
  }
  if (small) {  // r = R_i^T y - (d + ...): moving d by r leaves the chosen tiny residual
    const Eigen::Matrix<double, 6, 1> r = camimu::translation_residual(m, x);
    m.dv += r.head<3>() - random_vec(rng, 1e-6);
    m.dp += r.tail<3>() - random_vec(rng, 1e-7);
  }
}

// |L| (|dv| + |dp|): the whitened size of the terms r_v, r_p are differences of.
double term_scale(const TranslationInterval& m) { return m.sqrt_information.norm() * (m.dv.norm() + m.dp.norm()); }

struct TranslationBlocks {
  double q[4], bg[3], vi[3], vj[3], u[3], ls[1], p[3], ba[3], ta[3], ma[3], tg[9];
  explicit TranslationBlocks(const TranslationState& x) {
    Eigen::Vector4d::Map(q) = x.q_imu_cam.coeffs();
    Vector3d::Map(bg) = x.gyro_bias_radps;
    Vector3d::Map(vi) = x.v_i;
    Vector3d::Map(vj) = x.v_j;
    Vector3d::Map(u) = x.gravity_unit;
    ls[0] = x.log_scale;
    Vector3d::Map(p) = x.p_imu_cam_m;
    Vector3d::Map(ba) = x.accel_bias_mps2;
    Vector3d::Map(ta) = x.accel_scale;
    Vector3d::Map(ma) = x.accel_misalignment;
    Matrix3d::Map(tg) = x.gyro_correction;
  }
  std::vector<const double*> cost_params() const { return {q, bg, vi, vj, u, ls, p, ba, ta}; }
  std::vector<const double*> all_params() const { return {q, bg, vi, vj, u, ls, p, ba, ta, ma, tg}; }
};

// TranslationCost holds m = 0 and T_g = I (TranslationState's defaults), so with intrinsics on the
// interval their terms still enter its residual; the twin holds them the same way.
TEST(AutoDiffTwins, TranslationCostMatchesItsTwin) {
  std::mt19937_64 rng(313);
  Worst worst;
  int compared = 0;
  for (bool small : {false, true})
    for (bool per_scale : {false, true})
      for (bool intrinsics : {false, true})
        for (int trial = 0; trial < 3; ++trial) {
          TranslationInterval m;
          TranslationState x;
          make_translation_case(rng, small, per_scale, intrinsics, false, m, x);
          const camimu::TranslationCost analytic(m);
          const auto twin = camimu::test::dynamic_twin<6, 4, 3, 3, 3, 3, 1, 3, 3, 3>(camimu::test::TranslationTwin{m});
          const TranslationBlocks blocks(x);
          const Evaluation a = evaluate(analytic, blocks.cost_params()), d = evaluate(*twin, blocks.cost_params());
          worst.residual_close(a.r, d.r, "TranslationCost", term_scale(m));
          for (int b = 0; b < 9; ++b) worst.jacobian_close(a.J[b], d.J[b], "TranslationCost", b);
          const double r_norm = (m.sqrt_information.inverse() * d.r).norm();
          EXPECT_TRUE(small ? r_norm < 1e-5 : r_norm > 1e-2) << r_norm;
          ++compared;
        }
  EXPECT_EQ(compared, 24);
  std::printf("[ info ] TranslationCost vs twin: max relative error residual %.1e, Jacobians %.1e\n", worst.residual,
              worst.jacobian);
}

// The per-interval rows velocity_elimination.cpp sums: every column of linearise_translation,
// the intrinsics' m and T_g included, in both the fixed- and the free-scale form.
TEST(AutoDiffTwins, TranslationLinearisationWithIntrinsicsMatchesItsTwin) {
  std::mt19937_64 rng(314);
  Worst worst;
  for (bool small : {false, true})
    for (bool per_scale : {false, true})
      for (int trial = 0; trial < 4; ++trial) {
        TranslationInterval m;
        TranslationState x;
        make_translation_case(rng, small, per_scale, true, true, m, x);
        const camimu::TranslationLinearisation t = linearise_translation(m, x, camimu::TranslationJacobians::all);
        const auto twin =
            camimu::test::dynamic_twin<6, 4, 3, 3, 3, 3, 1, 3, 3, 3, 3, 9>(camimu::test::TranslationTwinIntrinsics{m});
        const TranslationBlocks blocks(x);
        const Evaluation d = evaluate(*twin, blocks.all_params());
        const char* what = "linearise_translation";
        worst.residual_close(t.residual, d.r, what, term_scale(m));
        worst.jacobian_close(t.d_r_d_phi, d.J[0] * camimu::right_quaternion_plus_jacobian(blocks.q), what, 0);
        const MatrixXd analytic[] = {t.d_r_d_bg, t.d_r_d_vi, t.d_r_d_vj, t.d_r_d_u,  t.d_r_d_sigma,
                                     t.d_r_d_p,  t.d_r_d_ba, t.d_r_d_ta, t.d_r_d_ma, t.d_r_d_tg};
        for (int b = 1; b < 11; ++b) worst.jacobian_close(analytic[b - 1], d.J[b], what, b);
      }
  std::printf("[ info ] linearise_translation vs twin: max relative error residual %.1e, Jacobians %.1e\n",
              worst.residual, worst.jacobian);
}

}  // namespace
