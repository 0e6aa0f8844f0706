// Many residual blocks over the same few global parameters handed to Ceres as one block
// (square-root information compression, as in the marginalisation priors of Basalt and OKVIS).
//
// For residual blocks k with whitened residual e_k, tangent Jacobian J_k (N columns),
// s_k = |e_k|^2 and robust loss rho, everything Ceres's trust-region step uses is
//   F = sum_k rho(s_k)                                 (Ceres reports the cost F / 2),
//   g = sum_k rho'_k J_k^T e_k,
//   H = sum_k J_k^T (rho'_k I + 2 rho''_k e_k e_k^T) J_k   if rho''_k > 0, else rho'_k J_k^T J_k,
// g and H exactly as Ceres's loss corrector (Triggs et al.) forms them block by block, so H is
// the sum of the corrected blocks' J^T J. One block with N + 1 residuals reproduces all three:
// with the Jacobi-scaled eigendecomposition  D H D = V diag(lambda) V^T,  D = diag(H)^-1/2,
//   J_c = diag(sqrt(lambda)) V^T D^-1                          J_c^T J_c = H,
//   r_c = [diag(1/sqrt(lambda)) V^T D g ;  sqrt(F - |head|^2)]  J_c^T r_c = g,  |r_c|^2 = F,
// eigenvalues below 1e-14 lambda_max dropped (g lies in the range of H; for a concave rho,
// F >= sum rho' s >= |head|^2, so the square root is real). J_c is not the derivative of r_c;
// Ceres uses the Jacobian only through J^T J, J^T r and J * step (model cost change
// -(g^T d + d^T H d / 2)) and the column norms of J (Jacobi scaling, LM diagonal), all equal to
// those of the separate blocks: the same steps, step acceptance and convergence tests, and
// Problem::Evaluate's J^T J is still the information. Evaluations without Jacobians return
// r_c = [0; sqrt(F)] (the cost is all Ceres takes from them).
//
// The sums are formed by an EvaluationCallback (which knows every block at the new point) in
// fixed groups of blocks, summed in group order: identical for any thread count.
#pragma once
#include <ceres/cost_function.h>
#include <ceres/evaluation_callback.h>
#include <ceres/loss_function.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "camimu/core/parallel.hpp"

namespace camimu {

template <int N>
struct NormalEquations {
  Eigen::Matrix<double, N, N> H = Eigen::Matrix<double, N, N>::Zero();
  Eigen::Matrix<double, N, 1> g = Eigen::Matrix<double, N, 1>::Zero();
  double F = 0;       // sum of rho(s_k)
  int residuals = 0;  // residual components represented

  // Cost only (evaluations without Jacobians).
  template <int M>
  void add_cost(const Eigen::Matrix<double, M, 1>& e, const ceres::LossFunction* loss) {
    F += robust(e.squaredNorm(), loss)[0];
    residuals += M;
  }

  template <int M>
  void add(const Eigen::Matrix<double, M, 1>& e, const Eigen::Matrix<double, M, N>& J,
           const ceres::LossFunction* loss) {
    const double s = e.squaredNorm();
    const Eigen::Vector3d rho = robust(s, loss);
    F += rho[0];
    residuals += M;
    const Eigen::Matrix<double, N, 1> Jte = J.transpose() * e;
    g += rho[1] * Jte;
    H.noalias() += rho[1] * (J.transpose() * J);
    if (rho[2] > 0 && s > 0) H.noalias() += 2.0 * rho[2] * Jte * Jte.transpose();
  }

  NormalEquations& operator+=(const NormalEquations& o) {
    H += o.H;
    g += o.g;
    F += o.F;
    residuals += o.residuals;
    return *this;
  }

  static Eigen::Vector3d robust(double s, const ceres::LossFunction* loss) {
    Eigen::Vector3d rho(s, 1.0, 0.0);
    if (loss) loss->Evaluate(s, rho.data());
    return rho;
  }
};

// Accumulates add<M>() into a NormalEquations<N> as NormalEquations::add does, but H's
// rho'_k J_k^T J_k terms go through a buffer of weighted rows sqrt(rho'_k) J_k, added to H's
// lower triangle as one rank update (B^T B, Eigen's SYRK) per full buffer: a 16-column J_k^T J_k
// alone is a GEMM call with its packing for 6 rows (MH_01: 2400 instructions per interval).
// finish() flushes (the destructor does not: an add that throws discards the sums); H is then
// complete in its lower triangle only (sum_normal_equations mirrors it once, after the groups).
template <int N>
class NormalEquationsBatch {
 public:
  explicit NormalEquationsBatch(NormalEquations<N>& target) : ne_(target), rows_(kRows, N) {}
  NormalEquationsBatch(const NormalEquationsBatch&) = delete;
  NormalEquationsBatch& operator=(const NormalEquationsBatch&) = delete;

  template <int M>
  void add_cost(const Eigen::Matrix<double, M, 1>& e, const ceres::LossFunction* loss) {
    ne_.template add_cost<M>(e, loss);
  }

  template <int M>
  void add(const Eigen::Matrix<double, M, 1>& e, const Eigen::Matrix<double, M, N>& J,
           const ceres::LossFunction* loss) {
    static_assert(M <= kRows, "a block taller than the buffer");
    const double s = e.squaredNorm();
    const Eigen::Vector3d rho = NormalEquations<N>::robust(s, loss);
    ne_.F += rho[0];
    ne_.residuals += M;
    const Eigen::Matrix<double, N, 1> Jte = J.transpose() * e;
    ne_.g += rho[1] * Jte;
    if (rho[1] > 0) {
      if (used_ + M > kRows) flush();
      rows_.template middleRows<M>(used_) = std::sqrt(rho[1]) * J;
      used_ += M;
    } else if (rho[1] < 0) {
      ne_.H.noalias() += rho[1] * (J.transpose() * J);
    }
    if (rho[2] > 0 && s > 0) ne_.H.noalias() += 2.0 * rho[2] * Jte * Jte.transpose();
  }

  void finish() { flush(); }

 private:
  static constexpr Eigen::Index kRows = 384;  // 64 intervals of 6 rows: 49 KB at N = 16
  void flush() {
    if (used_ == 0) return;
    ne_.H.template selfadjointView<Eigen::Lower>().rankUpdate(rows_.topRows(used_).transpose());
    used_ = 0;
  }
  NormalEquations<N>& ne_;
  Eigen::Matrix<double, Eigen::Dynamic, N> rows_;
  Eigen::Index used_ = 0;
};

// sum over k < n of add(batch, k) (batch: a NormalEquationsBatch<N>, with add<M> and add_cost<M>
// as NormalEquations), in fixed groups of 512 blocks spread over `threads` and summed in group
// order (the grouping never depends on the thread count). H is returned whole (symmetric).
template <int N, typename AddFn>
NormalEquations<N> sum_normal_equations(size_t n, int threads, const AddFn& add) {
  constexpr size_t kGroup = 512;
  const size_t groups = (n + kGroup - 1) / kGroup;
  std::vector<NormalEquations<N>> part(groups);
  parallel_chunks(groups, useful_threads(threads, n), [&](size_t, size_t begin, size_t end) {
    for (size_t b = begin; b < end; ++b) {
      NormalEquationsBatch<N> batch(part[b]);
      for (size_t k = b * kGroup; k < std::min(n, (b + 1) * kGroup); ++k) add(batch, k);
      batch.finish();
    }
  });
  NormalEquations<N> total;
  for (const NormalEquations<N>& p : part) total += p;
  total.H = total.H.template selfadjointView<Eigen::Lower>();
  return total;
}

// r_c (n + 1) and J_c ((n + 1) x n, row-major) from H (n x n), g and F (header comment).
void compress_normal_equations(const Eigen::MatrixXd& H, const Eigen::VectorXd& g, double F, double* residuals,
                               double* jacobian_row_major);

// Parameter blocks: `ambient_sizes`, the first one a quaternion [x, y, z, w] with the right
// perturbation (RightQuaternionManifold) whose 3 tangent columns come first among the N; the
// other blocks take the next columns one to one (ambient = the columns' parameterisation).
// Reads the sums from `source` (filled by the problem's EvaluationCallback).
template <int N>
class CompressedCost : public ceres::CostFunction {
 public:
  CompressedCost(const NormalEquations<N>* source, const std::vector<int>& ambient_sizes) : source_(source) {
    set_num_residuals(N + 1);
    for (int s : ambient_sizes) mutable_parameter_block_sizes()->push_back(s);
  }
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;
  // Residual components the block stands for (for degrees of freedom).
  int represented_residuals() const { return source_->residuals; }

 private:
  const NormalEquations<N>* source_;
};

// Several callbacks for one problem (Ceres takes one), run in order.
class EvaluationCallbacks : public ceres::EvaluationCallback {
 public:
  explicit EvaluationCallbacks(std::vector<ceres::EvaluationCallback*> callbacks) : callbacks_(std::move(callbacks)) {}
  void PrepareForEvaluation(bool evaluate_jacobians, bool new_evaluation_point) override {
    for (ceres::EvaluationCallback* c : callbacks_) c->PrepareForEvaluation(evaluate_jacobians, new_evaluation_point);
  }

 private:
  std::vector<ceres::EvaluationCallback*> callbacks_;
};

// Residual components a cost function stands for: represented_residuals() of a CompressedCost,
// else num_residuals().
int represented_residuals(const ceres::CostFunction& cost);

}  // namespace camimu
