// Step 2's round stage (step2_solve.hpp): the reduced problem, one solve over it, and what the
// next round starts from.
#include <ceres/ceres.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "camimu/calib/hold_prior.hpp"
#include "camimu/calib/step1_problem.hpp"
#include "camimu/calib/step2_solve.hpp"
#include "camimu/core/log.hpp"
#include "camimu/core/parallel.hpp"
#include "camimu/core/units.hpp"
#include "camimu/lie/so3.hpp"

namespace camimu {

namespace {
// The accelerometer-bias prior b_a ~ N(0, sigma^2 I) (step2_intrinsics.hpp): r = b_a / sigma,
// d_r_d_ba = I / sigma.
class AccelBiasPrior : public ceres::SizedCostFunction<3, 3> {
 public:
  explicit AccelBiasPrior(double sigma_mps2) : inv_sigma_(1.0 / sigma_mps2) {}
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    for (int k = 0; k < 3; ++k) residuals[k] = inv_sigma_ * parameters[0][k];
    if (jacobians && jacobians[0]) {
      Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> J(jacobians[0]);
      J = inv_sigma_ * Eigen::Matrix3d::Identity();
    }
    return true;
  }

 private:
  double inv_sigma_;
};

// t_a moved along (1, 1, 1) only: Plus(t, d) = t + d (1, 1, 1), tangent size 1.
class IsotropicManifold : public ceres::Manifold {
 public:
  int AmbientSize() const override { return 3; }
  int TangentSize() const override { return 1; }
  bool Plus(const double* x, const double* delta, double* x_plus_delta) const override {
    for (int k = 0; k < 3; ++k) x_plus_delta[k] = x[k] + delta[0];
    return true;
  }
  bool PlusJacobian(const double*, double* jacobian) const override {
    jacobian[0] = jacobian[1] = jacobian[2] = 1.0;
    return true;
  }
  bool Minus(const double* y, const double* x, double* y_minus_x) const override {
    y_minus_x[0] = ((y[0] - x[0]) + (y[1] - x[1]) + (y[2] - x[2])) / 3.0;
    return true;
  }
  bool MinusJacobian(const double*, double* jacobian) const override {
    jacobian[0] = jacobian[1] = jacobian[2] = 1.0 / 3.0;
    return true;
  }
};

// The velocity elimination of N columns over `intervals` (r.elimination), and its sums.
template <int N>
const NormalEquations<N>* add_elimination(Step2Problem& r, Step2Solve& s,
                                          const std::vector<TranslationInterval>& intervals,
                                          std::vector<Eigen::Vector3d>* velocities, ceres::LossFunction* loss) {
  const IntervalSet& set = s.set();
  auto e = std::make_unique<VelocityElimination<N>>(intervals, set.pose_i, set.pose_j, s.blocks(), velocities, loss,
                                                    s.options.num_threads);
  const NormalEquations<N>* sums = &e->normal_equations();
  r.elimination = std::move(e);
  return sums;
}

// The reduced translation rows as one block over q, b_g, u, sigma, p, b_a, then t_a (19 and 31
// columns) and m, T_g (31).
template <int N>
void add_compressed_cost(ceres::Problem& problem, CostStorage& costs, const NormalEquations<N>* sums, Step2Solve& s) {
  std::vector<int> sizes = {4, 3, 3, 1, 3, 3};
  std::vector<double*> blocks = {s.q, s.bg, s.u.data(), s.log_scale, s.p_bc.data(), s.ba.data()};
  if constexpr (N >= kGlobalDimAccelScale) {
    sizes.push_back(3);
    blocks.push_back(s.ta.data());
  }
  if constexpr (N == kGlobalDimIntrinsics) {
    sizes.insert(sizes.end(), {3, 9});
    blocks.insert(blocks.end(), {s.ma.data(), s.tg.data()});
  }
  problem.AddResidualBlock(costs.make<CompressedCost<N>>(sums, sizes), nullptr, blocks);
}

// Accelerometer scale (a block only when estimated): the held axes of a partly estimated one
// stay at 1 through a subset manifold, a common factor moves all three alike; the accelerometer-
// bias prior comes with it.
void add_accel_scale_terms(ceres::Problem& problem, CostStorage& costs, Step2Solve& s) {
  const SolverOptions& options = s.options;
  std::vector<int> held;
  for (int k = 0; k < 3; ++k)
    if (!options.estimate_accel_scale[static_cast<size_t>(k)]) held.push_back(k);
  if (options.accel_scale_isotropic) problem.SetManifold(s.ta.data(), costs.keep_manifold(new IsotropicManifold));
  else if (!held.empty()) problem.SetManifold(s.ta.data(), costs.keep_manifold(new ceres::SubsetManifold(3, held)));
  if (!options.any_accel_scale()) problem.SetParameterBlockConstant(s.ta.data());
  if (options.accel_bias_prior_sigma_mps2 > 0 && !options.fix_accel_bias)
    problem.AddResidualBlock(costs.make<AccelBiasPrior>(options.accel_bias_prior_sigma_mps2), nullptr, s.ba.data());
}

// The entries of `block` not estimated stay where they are: the whole block constant, or a
// subset manifold.
template <size_t K>
void hold_entries(ceres::Problem& problem, CostStorage& costs, double* block, const std::array<bool, K>& estimate) {
  std::vector<int> held;
  for (size_t k = 0; k < K; ++k)
    if (!estimate[k]) held.push_back(static_cast<int>(k));
  if (held.size() == K) problem.SetParameterBlockConstant(block);
  else if (!held.empty())
    problem.SetManifold(block, costs.keep_manifold(new ceres::SubsetManifold(static_cast<int>(K), held)));
}

}  // namespace

using Eigen::Quaterniond;
using Eigen::Vector3d;

void step2_residual_vectors(const Step2Solve& s, std::vector<Vector3d>& rv, std::vector<Vector3d>& rp,
                            std::vector<Eigen::Matrix<double, 6, 1>>* rc) {
  const std::vector<TranslationInterval>& iv = s.iv;
  const IntervalSet& set = s.set();
  const std::vector<Vector3d>& v = s.v;
  rv.resize(iv.size());
  rp.resize(iv.size());
  if (rc) rc->resize(iv.size());
  TranslationState s0;
  s0.q_imu_cam = Quaterniond(s.q[3], s.q[0], s.q[1], s.q[2]);
  s0.gyro_bias_radps = Vector3d(s.bg[0], s.bg[1], s.bg[2]);
  s0.gravity_unit = s.u;
  s0.log_scale = s.log_scale[0];
  s0.p_imu_cam_m = s.p_bc;
  s0.accel_bias_mps2 = s.ba;
  s0.accel_scale = s.ta;
  s0.accel_misalignment = s.ma;
  s0.gyro_correction = s.tg;
  parallel_chunks(iv.size(), useful_threads(s.options.num_threads, iv.size()), [&](size_t, size_t begin, size_t end) {
    TranslationState st = s0;
    for (size_t k = begin; k < end; ++k) {
      st.v_i = v[set.pose_i[k]];
      st.v_j = v[set.pose_j[k]];
      const Eigen::Matrix<double, 6, 1> r = translation_residual(iv[k], st);
      rv[k] = r.head<3>();
      rp[k] = r.tail<3>();
      if (rc) (*rc)[k] = translation_cost_residual(iv[k], st);
    }
  });
}

std::unique_ptr<Step2Problem> build_step2_problem(Step2Solve& s, const std::vector<TranslationInterval>& intervals,
                                                  std::vector<Vector3d>* velocities) {
  const SolverOptions& options = s.options;
  const bool joint = options.joint_refinement;
  double* q = s.q;
  double* bg = s.bg;
  double* off = s.off;
  auto r = std::make_unique<Step2Problem>();
  ceres::LossFunction* loss = r->costs.keep(s.robust ? make_loss(options, 6) : nullptr);
  // The accelerometer scale gets columns (and a parameter block) only when it is estimated, the
  // other intrinsics (accelerometer off-diagonal, gyro matrix) only when one of them is; t_a's
  // block comes with them.
  const bool with_tg = options.any_gyro_intrinsics();
  const bool with_ta = with_tg || options.any_accel_scale();
  const NormalEquations<kGlobalDim>* sums16 = nullptr;
  const NormalEquations<kGlobalDimAccelScale>* sums19 = nullptr;
  const NormalEquations<kGlobalDimIntrinsics>* sums31 = nullptr;
  if (with_tg) sums31 = add_elimination<kGlobalDimIntrinsics>(*r, s, intervals, velocities, loss);
  else if (with_ta) sums19 = add_elimination<kGlobalDimAccelScale>(*r, s, intervals, velocities, loss);
  else sums16 = add_elimination<kGlobalDim>(*r, s, intervals, velocities, loss);
  std::vector<ceres::EvaluationCallback*> callbacks = {r->elimination.get()};
  if (joint) {
    r->rotation = std::make_unique<RotationNormalEquations>(s.rot().rotation, q, bg, off, s.drift,
                                                            r->costs.keep(s.robust ? make_loss(options, 3) : nullptr),
                                                            options.num_threads);
    if (with_tg) r->rotation->set_gyro_correction(s.tg.data());
    callbacks.push_back(r->rotation.get());
  }
  r->callbacks = std::make_unique<EvaluationCallbacks>(callbacks);
  r->problem = std::make_unique<ceres::Problem>(CostStorage::problem_options(r->callbacks.get()));
  ceres::Problem& problem = *r->problem;
  if (with_tg) add_compressed_cost(problem, r->costs, sums31, s);
  else if (with_ta) add_compressed_cost(problem, r->costs, sums19, s);
  else add_compressed_cost(problem, r->costs, sums16, s);
  if (joint) add_rotation_block(problem, r->costs, *r->rotation, q, bg, off, s.drift, &s.q_manifold, options);
  problem.SetManifold(q, &s.q_manifold);
  problem.SetManifold(s.u.data(), &s.sphere);
  if (!joint || options.fix_rotation) problem.SetParameterBlockConstant(q);
  if (!joint || options.fix_gyro_bias) problem.SetParameterBlockConstant(bg);
  if (!options.free_scale) problem.SetParameterBlockConstant(s.log_scale);
  if (options.fix_translation) problem.SetParameterBlockConstant(s.p_bc.data());
  if (options.fix_accel_bias) problem.SetParameterBlockConstant(s.ba.data());
  if (options.fix_gravity) problem.SetParameterBlockConstant(s.u.data());
  if (with_ta) add_accel_scale_terms(problem, r->costs, s);
  // The other intrinsics: the entries not estimated stay where they are (identity).
  if (with_tg) {
    hold_entries(problem, r->costs, s.ma.data(), options.estimate_accel_misalignment);
    hold_entries(problem, r->costs, s.tg.data(), options.estimate_gyro_matrix);
  }
  HoldBlocks hb;
  hb.p_imu_cam = s.p_bc.data();
  hb.accel_bias = s.ba.data();
  add_hold_prior(problem, r->costs, options.hold, hb);  // rotation/bias/offset holds come with the rotation costs
  return r;
}

ceres::Solver::Options round_solver_options(const SolverOptions& options, bool robust) {
  ceres::Solver::Options so;
  // ~16 global parameters: the dense normal equations are tiny; the velocities never reach Ceres.
  so.linear_solver_type = ceres::DENSE_NORMAL_CHOLESKY;
  // The least-squares round only starts the robust ones: clean data converge in ~3 iterations,
  // and on outlier-heavy trajectories (MH_01 stereo VIO: 40) further least-squares iterations
  // only chase the outliers.
  so.max_num_iterations = robust ? options.max_iterations : std::min(options.max_iterations, 10);
  so.num_threads = 1;  // reproducible (see SolverOptions::num_threads)
  // Robust rounds start at the least-squares solution and Huber's reweighting only crawls from
  // there: measured on all seven EuRoC trajectories, stopping at a relative cost change of 1e-4
  // instead of 1e-6 changes no result by more than 0.1 ms / 0.001 deg / 0.1 mm and saves ~60 %.
  // The first (least-squares) round is converged tightly: weakly determined directions (e.g.
  // R_imu_cam about a yaw-only axis, seen only through the accelerometer) change the cost by far
  // less than 1e-6 of it, and a loose tolerance left them where step 1 put them (0.7 deg off).
  so.function_tolerance = robust ? 1e-4 : 1e-12;
  so.gradient_tolerance = 1e-10;
  so.parameter_tolerance = 1e-9;
  return so;
}

// Re-estimates the translation rows' variance component from their robust scatter:
// sigma <- sigma sqrt(robust_variance_factor). True when it changed by more than 5 %.
bool rescale_translation_noise(Step2Solve& s) {
  const std::vector<TranslationInterval>& iv = s.iv;
  std::vector<Vector3d> rv, rp;
  std::vector<Eigen::Matrix<double, 6, 1>> rc;
  step2_residual_vectors(s, rv, rp, &rc);
  std::vector<double> sq;
  // Without the overlap's weight division: the variance component is the rows' own scatter.
  for (size_t k = 0; k < iv.size(); ++k)
    sq.push_back((iv[k].sqrt_information * rc[k]).squaredNorm() * static_cast<double>(s.chains));
  const double f = std::sqrt(robust_variance_factor(sq, 6));
  s.options.translation_sigma_scale = std::clamp(s.options.translation_sigma_scale * f, 1e-3, 1e3);
  return std::abs(f - 1.0) > 0.05;
}

// The first round runs without the robust loss: plain least squares converges in a few
// Gauss-Newton steps even along weakly determined directions, where Huber's reweighting (IRLS)
// crawls; later rounds start from there with the robust loss.
bool solve_step2_round(Step2Solve& s, int round, Step2Result& out) {
  const SolverOptions& options = s.options;
  s.robust = round > 0;
  const bool robust = s.robust;
  const std::unique_ptr<Step2Problem> reduced = build_step2_problem(s, s.iv, &s.v);
  const ceres::Solver::Options so = round_solver_options(options, robust);
  ceres::Solver::Summary summary;
  ceres::Solve(so, reduced->problem.get(), &summary);
  log::debug(summary.FullReport());
  out.summary.iterations += static_cast<int>(summary.iterations.size());
  out.summary.termination = ceres::TerminationTypeToString(summary.termination_type);
  out.summary.converged = summary.termination_type == ceres::CONVERGENCE;
  out.summary.relinearisations = round + 1;
  Step1State x;
  x.q_imu_cam = Quaterniond(s.q[3], s.q[0], s.q[1], s.q[2]).normalized();
  x.gyro_bias_radps = Vector3d(s.bg[0], s.bg[1], s.bg[2]);
  x.time_offset_s = s.off[0];
  x.clock_drift_ppm = s.drift[0];
  // T_g as the bias: a change of 1e-4 moves a rate of 1 rad/s by the bias threshold's 1e-4 rad/s.
  x.gyro_correction = s.tg;
  // A drift step moves the offset most at the span's ends: judged there like the offset.
  const bool moved = std::abs(x.time_offset_s - s.lin.time_offset_s) +
                             1e-6 * std::abs(x.clock_drift_ppm - s.lin.clock_drift_ppm) * max_abs_tau_s(s.rot()) >
                         2e-5 ||
                     (x.gyro_bias_radps - s.lin.gyro_bias_radps).norm() > 1e-4 ||
                     (s.tg - s.lin.gyro_correction).cwiseAbs().maxCoeff() > 1e-4;
  const bool rescaled = options.estimate_noise_scale && round < 2 && rescale_translation_noise(s);
  const Vector3d& p_bc = s.p_bc;
  log::debug(
      "step 2 round " + std::to_string(round) + (robust ? " (robust)" : " (least squares)") + ": cost " +
      std::to_string(summary.final_cost) + ", p_imu_cam_mm [" + std::to_string(1e3 * p_bc.x()) + " " +
      std::to_string(1e3 * p_bc.y()) + " " + std::to_string(1e3 * p_bc.z()) + "], time_offset_us " +
      std::to_string(1e6 * x.time_offset_s) + ", scale " + std::to_string(std::exp(s.log_scale[0])) +
      ", rotation change from step 1 deg " +
      std::to_string(
          lie::log(s.step1.state.q_imu_cam.toRotationMatrix().transpose() * x.q_imu_cam.toRotationMatrix()).norm() *
          180.0 / kPi));
  s.lin = x;
  if (!moved && !rescaled && round > 0) return false;
  // Re-preintegrate at the new offset and bias (only when they moved); re-weight at the new
  // variance component and scale. Velocities, gravity and translation carry over.
  if (moved) {
    s.consecutive = build_intervals(s.imu, s.poses, s.lin, options, true);
    if (s.stride > 1) s.strided = s.strided_rows();
  }
  s.iv = make_translation_intervals(s.set(), s.poses, options, std::exp(s.log_scale[0]));
  return true;
}

}  // namespace camimu
