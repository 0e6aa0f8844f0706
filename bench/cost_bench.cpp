// Analytic step-1/step-2 cost functions vs their AutoDiff twins (tests/calib/autodiff_twins.hpp,
// templated on lie/so3.hpp; tests/calib/autodiff_twins_test.cpp checks them against each other).
//
// RotationCost (SizedCostFunction<3,4,3,1,1>, exact analytic Jacobians) is timed against
// ceres::AutoDiffCostFunction<RotationTwin,3,4,3,1,1>, the residual
//   e = Log(A^T M),  A = dR Exp(J db),  C = Exp(w_i delta_i) R_cam_i_cam_j Exp(-w_j delta_j),  M = R_imu_cam C R_imu_cam^T
// (rotation_residual.hpp), TranslationCost (9 blocks) against TranslationTwin.
// Before timing, the setup checks that both give the same residual (1e-10) and Jacobians (1e-8;
// the quaternion block after multiplying by the RightQuaternionManifold PlusJacobian, since the
// analytic ambient Jacobian is J_tan 4 P^T, not the derivative of q/|q|) and aborts otherwise.
// BM_*CostRatio times both interleaved in the same iteration (robust to machine load) and reports
// ratio = autodiff time / analytic time.
// Run: ./build-bench/bench/camimu_bench --benchmark_filter=Cost
#include <benchmark/benchmark.h>
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "calib/autodiff_twins.hpp"
#include "camimu/calib/right_quaternion_manifold.hpp"
#include "camimu/calib/rotation_cost.hpp"
#include "camimu/calib/translation_cost.hpp"
#include "camimu/lie/so3.hpp"

namespace {

using camimu::RotationCost;
using camimu::RotationInterval;
using camimu::TranslationCost;
using camimu::TranslationInterval;
using Eigen::Matrix3d;
using Eigen::Vector3d;

using RotationAD = camimu::test::RotationTwinCost;
using TranslationAD = camimu::test::TranslationTwinCost;

// ---------------------------------------------------------------------------------------------
// Realistic random problems: 30 Hz intervals (dt ~ 33 ms), rates ~1 rad/s, residuals small.
constexpr int kProblems = 256;

Matrix3d random_rotation(std::mt19937& rng, double scale) {
  std::normal_distribution<double> n(0.0, scale);
  return camimu::lie::exp(Vector3d(n(rng), n(rng), n(rng)));
}

Matrix3d random_sqrt_information(std::mt19937& rng, double sigma) {
  std::normal_distribution<double> n(0.0, 0.1);
  Matrix3d L = Matrix3d::Identity() / sigma;
  L(0, 1) = n(rng) / sigma, L(0, 2) = n(rng) / sigma, L(1, 2) = n(rng) / sigma;  // upper triangular
  return L;
}

struct RotationProblem {
  RotationInterval m;
  Eigen::Vector4d q;  // x y z w
  Vector3d bg;
  double offset = 0, drift = 0;  // drift in ppm
};

std::vector<RotationProblem> make_rotation_problems() {
  std::mt19937 rng(7);
  std::normal_distribution<double> n(0.0, 1.0);
  std::vector<RotationProblem> out;
  for (int k = 0; k < kProblems; ++k) {
    RotationProblem p;
    const double dt = 1.0 / 30.0;
    p.m.w_i_radps = Vector3d(n(rng), n(rng), n(rng));
    p.m.w_j_radps = p.m.w_i_radps + 0.2 * Vector3d(n(rng), n(rng), n(rng));
    p.m.R_cam_i_cam_j = camimu::lie::exp(p.m.w_i_radps * dt);
    p.m.d_dR_d_bg = -dt * Matrix3d::Identity() + 1e-3 * random_rotation(rng, 1.0);
    p.m.gyro_bias_lin_radps = 1e-3 * Vector3d(n(rng), n(rng), n(rng));
    p.m.time_offset_lin_s = 0.01 + 0.002 * n(rng);
    p.m.clock_drift_lin_ppm = 20.0 * n(rng);
    p.m.tau_i_s = 100.0 * n(rng);
    p.m.tau_j_s = p.m.tau_i_s + dt;
    p.m.sqrt_information = random_sqrt_information(rng, 1e-3);
    const Eigen::Quaterniond q(random_rotation(rng, 1.5));
    // Unit norm, as the manifold keeps it: the analytic ambient Jacobian J_tan 4 P(q)^T equals the
    // derivative of q/|q| projected by P only for |q| = 1 (off the sphere it is scaled by |q|^2).
    p.q = q.normalized().coeffs();
    p.bg = p.m.gyro_bias_lin_radps + 2e-4 * Vector3d(n(rng), n(rng), n(rng));
    p.offset = p.m.time_offset_lin_s + 1e-3 * n(rng);
    p.drift = p.m.clock_drift_lin_ppm + 5.0 * n(rng);
    // dR consistent with the parameters up to a small residual.
    const Matrix3d R_imu_cam = q.normalized().toRotationMatrix();
    const double d_drift = 1e-6 * (p.drift - p.m.clock_drift_lin_ppm), d_off = p.offset - p.m.time_offset_lin_s;
    const Matrix3d C = camimu::lie::exp(p.m.w_i_radps * (d_off + d_drift * p.m.tau_i_s)) * p.m.R_cam_i_cam_j *
                       camimu::lie::exp(-p.m.w_j_radps * (d_off + d_drift * p.m.tau_j_s));
    const Matrix3d M = R_imu_cam * C * R_imu_cam.transpose();
    const Vector3d dphi_bg = p.m.d_dR_d_bg * (p.bg - p.m.gyro_bias_lin_radps);
    p.m.dR = M * random_rotation(rng, 1e-3) * camimu::lie::exp(-dphi_bg);
    out.push_back(p);
  }
  // One problem at exactly zero time-offset, drift and bias increments (series branches at zero).
  // Its dR was made for the random increments: the residual is larger, which the check allows.
  out[0].offset = out[0].m.time_offset_lin_s;
  out[0].drift = out[0].m.clock_drift_lin_ppm;
  out[0].bg = out[0].m.gyro_bias_lin_radps;
  return out;
}

struct TranslationProblem {
  TranslationInterval m;
  Eigen::Vector4d q;
  Vector3d bg, v_i, v_j, u, p_bc, ba, ta;
  double log_scale = 0;
};

std::vector<TranslationProblem> make_translation_problems() {
  std::mt19937 rng(11);
  std::normal_distribution<double> n(0.0, 1.0);
  auto rv = [&](double s) { return Vector3d(s * n(rng), s * n(rng), s * n(rng)); };
  std::vector<TranslationProblem> out;
  for (int k = 0; k < kProblems; ++k) {
    TranslationProblem p;
    p.m.dt_s = 1.0 / 30.0;
    p.m.dv = rv(0.3), p.m.dp = rv(0.01);
    p.m.d_dv_d_bg = 1e-3 * random_rotation(rng, 1.0), p.m.d_dv_d_ba = -p.m.dt_s * Matrix3d::Identity();
    p.m.d_dp_d_bg = 1e-5 * random_rotation(rng, 1.0);
    p.m.d_dp_d_ba = -0.5 * p.m.dt_s * p.m.dt_s * Matrix3d::Identity();
    p.m.d_dv_d_sa = 10.0 * p.m.dt_s * random_rotation(rng, 1.0);
    p.m.d_dp_d_sa = 5.0 * p.m.dt_s * p.m.dt_s * random_rotation(rng, 1.0);
    p.m.gyro_bias_lin_radps = rv(1e-3), p.m.accel_bias_lin_mps2 = rv(0.01);
    p.m.R_world_cam_i = random_rotation(rng, 1.5);
    p.m.R_world_cam_j = p.m.R_world_cam_i * random_rotation(rng, 0.03);
    p.m.p_world_cam_i = rv(1.0), p.m.p_world_cam_j = p.m.p_world_cam_i + rv(0.02);
    Eigen::Matrix<double, 6, 6> L = Eigen::Matrix<double, 6, 6>::Identity() * 100.0;
    for (int r = 0; r < 6; ++r)
      for (int c = r + 1; c < 6; ++c) L(r, c) = 5.0 * n(rng);
    p.m.sqrt_information = L;
    const Eigen::Quaterniond q(random_rotation(rng, 1.5));
    p.q = q.normalized().coeffs();
    p.bg = p.m.gyro_bias_lin_radps + rv(2e-4);
    p.v_i = rv(0.5), p.v_j = p.v_i + rv(0.05);
    p.u = Vector3d(0.01 * n(rng), 0.01 * n(rng), -1.0).normalized();
    p.log_scale = 0.01 * n(rng);
    p.p_bc = rv(0.05);
    p.ba = p.m.accel_bias_lin_mps2 + rv(0.01);
    p.ta = Vector3d::Ones() + rv(1e-3);
    out.push_back(p);
  }
  return out;
}
// ---------------------------------------------------------------------------------------------
// Equivalence checks. Returns an empty string when analytic and AutoDiff agree.
constexpr double kResidualTol = 1e-10;
constexpr double kJacobianTol = 1e-8;

// Largest |a - b| relative to max(1, |b|) (Jacobian entries are whitened: they can be ~1e3).
double rel_diff(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).cwiseAbs().maxCoeff() / std::max(1.0, b.cwiseAbs().maxCoeff());
}

template <int kRes, int... kBlocks>
std::string compare_costs(const ceres::CostFunction& analytic, const ceres::CostFunction& autodiff,
                          const double* const* params, const std::string& what) {
  constexpr int kSizes[] = {kBlocks...};
  constexpr int kN = sizeof...(kBlocks);
  double r_an[kRes], r_ad[kRes];
  std::vector<std::vector<double>> j_an(kN), j_ad(kN);
  double* jp_an[kN];
  double* jp_ad[kN];
  for (int b = 0; b < kN; ++b) {
    j_an[b].assign(static_cast<size_t>(kRes * kSizes[b]), 0.0);
    j_ad[b].assign(static_cast<size_t>(kRes * kSizes[b]), 0.0);
    jp_an[b] = j_an[b].data();
    jp_ad[b] = j_ad[b].data();
  }
  if (!analytic.Evaluate(params, r_an, jp_an) || !autodiff.Evaluate(params, r_ad, jp_ad))
    return what + ": Evaluate failed";
  using RowMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  const Eigen::Map<const Eigen::Matrix<double, kRes, 1>> ra(r_an), rd(r_ad);
  const double dr = (ra - rd).cwiseAbs().maxCoeff();
  if (!(dr <= kResidualTol)) return what + ": residual differs by " + std::to_string(dr);
  for (int b = 0; b < kN; ++b) {
    Eigen::MatrixXd A = Eigen::Map<const RowMat>(jp_an[b], kRes, kSizes[b]);
    Eigen::MatrixXd D = Eigen::Map<const RowMat>(jp_ad[b], kRes, kSizes[b]);
    if (b == 0) {  // quaternion block: compare the tangent Jacobians J P
      const Eigen::Matrix<double, 4, 3> P = camimu::right_quaternion_plus_jacobian(params[0]);
      A = Eigen::MatrixXd(A * P);
      D = Eigen::MatrixXd(D * P);
    }
    const double dj = rel_diff(A, D);
    if (!(dj <= kJacobianTol))
      return what + ": Jacobian block " + std::to_string(b) + " differs by " + std::to_string(dj);
  }
  return {};
}

struct RotationSet {
  std::vector<RotationProblem> problems;
  std::vector<std::unique_ptr<RotationCost>> analytic;
  std::vector<std::unique_ptr<RotationAD>> autodiff;
  std::string error;
};

const RotationSet& rotation_set() {
  static const RotationSet set = [] {
    RotationSet s;
    s.problems = make_rotation_problems();
    for (const auto& p : s.problems) {
      s.analytic.push_back(std::make_unique<RotationCost>(p.m));
      s.autodiff.push_back(std::make_unique<RotationAD>(new camimu::test::RotationTwin{p.m}));
    }
    for (size_t k = 0; k < s.problems.size() && s.error.empty(); ++k) {
      const auto& p = s.problems[k];
      const double* params[] = {p.q.data(), p.bg.data(), &p.offset, &p.drift};
      s.error = compare_costs<3, 4, 3, 1, 1>(*s.analytic[k], *s.autodiff[k], params,
                                          "RotationCost problem " + std::to_string(k));
    }
    return s;
  }();
  return set;
}

struct TranslationSet {
  std::vector<TranslationProblem> problems;
  std::vector<std::unique_ptr<TranslationCost>> analytic;
  std::vector<std::unique_ptr<TranslationAD>> autodiff;
  std::string error;
};

const TranslationSet& translation_set() {
  static const TranslationSet set = [] {
    TranslationSet s;
    s.problems = make_translation_problems();
    for (const auto& p : s.problems) {
      s.analytic.push_back(std::make_unique<TranslationCost>(p.m));
      s.autodiff.push_back(std::make_unique<TranslationAD>(new camimu::test::TranslationTwin{p.m}));
    }
    for (size_t k = 0; k < s.problems.size() && s.error.empty(); ++k) {
      const auto& p = s.problems[k];
      const double* params[] = {p.q.data(), p.bg.data(),  p.v_i.data(),  p.v_j.data(), p.u.data(),
                                &p.log_scale, p.p_bc.data(), p.ba.data(),   p.ta.data()};
      s.error = compare_costs<6, 4, 3, 3, 3, 3, 1, 3, 3, 3>(*s.analytic[k], *s.autodiff[k], params,
                                                            "TranslationCost problem " + std::to_string(k));
    }
    return s;
  }();
  return set;
}

// Evaluates every problem once (residual + all Jacobians); returns a checksum.
double eval_rotation(const RotationSet& s, bool autodiff) {
  double r[3], j0[12], j1[9], j2[3], j3[3];
  double* jac[] = {j0, j1, j2, j3};
  double sum = 0;
  for (size_t k = 0; k < s.problems.size(); ++k) {
    const auto& p = s.problems[k];
    const double* params[] = {p.q.data(), p.bg.data(), &p.offset, &p.drift};
    if (autodiff) s.autodiff[k]->Evaluate(params, r, jac);
    else s.analytic[k]->Evaluate(params, r, jac);
    sum += r[0] + j0[0] + j1[0] + j2[0] + j3[0];
  }
  return sum;
}

double eval_translation(const TranslationSet& s, bool autodiff) {
  double r[6], j0[24], j1[18], j2[18], j3[18], j4[18], j5[6], j6[18], j7[18], j8[18];
  double* jac[] = {j0, j1, j2, j3, j4, j5, j6, j7, j8};
  double sum = 0;
  for (size_t k = 0; k < s.problems.size(); ++k) {
    const auto& p = s.problems[k];
    const double* params[] = {p.q.data(), p.bg.data(),  p.v_i.data(),  p.v_j.data(), p.u.data(),
                              &p.log_scale, p.p_bc.data(), p.ba.data(),   p.ta.data()};
    if (autodiff) s.autodiff[k]->Evaluate(params, r, jac);
    else s.analytic[k]->Evaluate(params, r, jac);
    sum += r[0] + j0[0] + j1[0] + j4[0] + j6[0] + j8[0];
  }
  return sum;
}

template <typename Set>
void run_single(benchmark::State& state, const Set& s, double (*eval)(const Set&, bool), bool autodiff) {
  if (!s.error.empty()) {
    state.SkipWithError(s.error.c_str());
    return;
  }
  for (auto _ : state) benchmark::DoNotOptimize(eval(s, autodiff));
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()) * static_cast<int64_t>(s.problems.size()));
}

// Interleaves analytic and AutoDiff passes in each iteration and reports their time ratio.
template <typename Set>
void run_ratio(benchmark::State& state, const Set& s, double (*eval)(const Set&, bool)) {
  if (!s.error.empty()) {
    state.SkipWithError(s.error.c_str());
    return;
  }
  using Clock = std::chrono::steady_clock;
  constexpr int kReps = 20;
  double t_an = 0, t_ad = 0;
  for (auto _ : state) {
    for (int rep = 0; rep < kReps; ++rep) {
      auto t0 = Clock::now();
      benchmark::DoNotOptimize(eval(s, false));
      auto t1 = Clock::now();
      benchmark::DoNotOptimize(eval(s, true));
      auto t2 = Clock::now();
      t_an += std::chrono::duration<double>(t1 - t0).count();
      t_ad += std::chrono::duration<double>(t2 - t1).count();
    }
  }
  const double n = static_cast<double>(state.iterations()) * kReps * static_cast<double>(s.problems.size());
  state.counters["analytic_ns"] = 1e9 * t_an / n;
  state.counters["autodiff_ns"] = 1e9 * t_ad / n;
  state.counters["ratio"] = t_ad / t_an;  // autodiff time / analytic time
}

void BM_RotationCostAnalytic(benchmark::State& state) { run_single(state, rotation_set(), eval_rotation, false); }
void BM_RotationCostAutoDiff(benchmark::State& state) { run_single(state, rotation_set(), eval_rotation, true); }
void BM_RotationCostRatio(benchmark::State& state) { run_ratio(state, rotation_set(), eval_rotation); }
void BM_TranslationCostAnalytic(benchmark::State& state) {
  run_single(state, translation_set(), eval_translation, false);
}
void BM_TranslationCostAutoDiff(benchmark::State& state) {
  run_single(state, translation_set(), eval_translation, true);
}
void BM_TranslationCostRatio(benchmark::State& state) { run_ratio(state, translation_set(), eval_translation); }

BENCHMARK(BM_RotationCostAnalytic)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_RotationCostAutoDiff)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_RotationCostRatio)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TranslationCostAnalytic)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_TranslationCostAutoDiff)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_TranslationCostRatio)->Unit(benchmark::kMillisecond);

}  // namespace
