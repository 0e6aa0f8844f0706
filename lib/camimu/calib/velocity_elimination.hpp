// Step 2 without per-frame velocities in the solver: the velocities are solved out exactly
// (variable projection), so Ceres optimises only the 16 (19 with the accelerometer scale) global parameters with a dense solver
// and every iteration costs O(number of frames).
//
// The whitened step-2 residual of interval k (frame i -> j = i + 1, TranslationCost) is linear in
// the velocities:  e_k(theta, v) = A_k v_i + B_k v_j + c_k(theta),  A_k = d_r_d_vi, B_k = d_r_d_vj.
// For given globals theta the optimal velocities minimise sum_k rho(|e_k|^2) (rho the robust loss,
// identity without one); they satisfy  sum_k w_k J_kf^T e_k = 0  for every frame f (J_kf = A_k or
// B_k, w_k = rho'(|e_k|^2)), solved by weighted Gauss-Newton steps
//   N dv = -g,   N = sum_k w_k [A_k B_k]^T [A_k B_k],   g = sum_k w_k [A_k B_k]^T e_k,
// with a block LDL^T of the block-tridiagonal N along the frame chain (O(frames)). Without a
// loss one step is exact; with one, the steps are IRLS (convex for Huber), warm-started.
// The reduced residual e_k(theta) = e_k(theta, v*(theta)) has the total Jacobian
//   de_k/dtheta = d_e_d_theta + A_k dv*_i/dtheta + B_k dv*_j/dtheta,
// where differentiating the stationarity condition (weights held) gives
//   N dv*/dtheta = -sum_k w_k [J_kf^T d_e_d_theta + (dJ_kf/dtheta)^T e_k]   (Golub-Pereyra; the
// second term vanishes only at zero residual, so it is kept). J_kf depends on R_imu_cam and,
// with free scale, on s. With z = D L^T e (D = diag(I, I/s) for free scale, L the whitening),
// R_i = R_world_cam_i R_imu_cam^T and phi the right perturbation of R_imu_cam:
//   A_k^T e = -R_i (z_v + dt z_p),  B_k^T e = R_i z_v,   d(R_i w)/dphi = R_world_cam_i [R_imu_cam^T w]x,
//   d(A_k^T e)/dphi = -R_world_cam_i [R_imu_cam^T (z_v + dt z_p)]x,  d(B_k^T e)/dphi = R_world_cam_i [R_imu_cam^T z_v]x,
//   d(A_k^T e)/dsigma = R_i dt z_p (free scale only; z_p scales with 1/s), d(B_k^T e)/dsigma = 0.
// Without a loss this Jacobian is exact, and at the solution J_theta^T J_theta of the reduced
// residuals is exactly the Schur complement H_gg - H_gv H_vv^-1 H_vg (the globals' information
// with the velocities marginalised). With a loss the weights' own derivative is left out of
// dv*/dtheta; the gradient sum_k w_k (de_k/dtheta)^T e_k stays exact (the dv* terms vanish by
// stationarity), so the solver still converges to the joint robust minimum over theta and v.
//
// Ceres sees all intervals as one CompressedCost<N> block (compressed_cost.hpp):
// VelocityElimination (part of the problem's EvaluationCallback) computes the reduced residuals
// and Jacobians at each new evaluation point and sums their robust normal equations.
#pragma once
#include <ceres/evaluation_callback.h>
#include <ceres/loss_function.h>

#include <Eigen/Core>
#include <vector>

#include "camimu/calib/compressed_cost.hpp"
#include "camimu/calib/translation_residual.hpp"

namespace camimu {

// The global parameter blocks of step 2 (all must stay valid while the callback is in use).
struct Step2Blocks {
  double* q_imu_cam = nullptr;  // [x, y, z, w]
  double* gyro_bias = nullptr;
  double* gravity_unit = nullptr;
  double* log_scale = nullptr;
  double* p_imu_cam = nullptr;
  double* accel_bias = nullptr;
  double* accel_scale = nullptr;         // t_a (translation_residual.hpp); the reduced rows do not
                                         // depend on it through A_k, B_k, so no Golub-Pereyra term
  double* accel_misalignment = nullptr;  // m (3) and T_g (9, column-major), read with
  double* gyro_correction = nullptr;     // kGlobalDimIntrinsics only; no Golub-Pereyra term either
};

// Column layout of the reduced Jacobian (quaternion in the tangent, gravity ambient). The
// accelerometer scale t_a takes columns 16-18 only when it is estimated: kGlobalDimAccelScale
// columns then, kGlobalDim otherwise, so a solve without intrinsics pays nothing for them (the
// per-interval products and the 3 x N chain solves grow with N^2 and N).
// The IMU intrinsics' other entries (the accelerometer's off-diagonal m, then T_g) take columns
// 19-30 when any of them is estimated (kGlobalDimIntrinsics).
constexpr int kGlobalDim = 16;
constexpr int kGlobalDimAccelScale = 19;
constexpr int kGlobalDimIntrinsics = 31;
constexpr int kColPhi = 0, kColBg = 3, kColU = 6, kColSigma = 9, kColP = 10, kColBa = 13, kColTa = 16, kColMa = 19,
              kColTg = 22;
template <int N>
using GlobalJacobian = Eigen::Matrix<double, 6, N>;

// What step 2 reads back from either width (ceres::EvaluationCallback for the problem).
class ReducedTranslation : public ceres::EvaluationCallback {
 public:
  virtual int columns() const = 0;
  virtual const Eigen::Matrix<double, 6, 1>& residual(size_t k) const = 0;
  virtual Eigen::MatrixXd jacobian_dynamic(size_t k) const = 0;  // 6 x columns()
  // Velocity unknowns solved out (3 per pose that some interval touches).
  virtual int num_velocity_parameters() const = 0;
};

template <int N>
class VelocityElimination : public ReducedTranslation {
  static_assert(N == kGlobalDim || N == kGlobalDimAccelScale || N == kGlobalDimIntrinsics, "16, 19 or 31 columns");

 public:
  // intervals[k] joins poses pose_i[k] and pose_j[k] (every pose starts and ends at most one
  // interval, so the poses form chains); `velocities` (one per pose, warm start
  // and result) is updated at every evaluation. `loss` (may be null) is the robust loss of each
  // interval (applied in the velocity solve and the sums). `threads` split the per-interval and per-frame
  // loops (results identical for any count). With N = kGlobalDim, blocks.accel_scale is read
  // (the residual uses it) but gets no column.
  VelocityElimination(const std::vector<TranslationInterval>& intervals, const std::vector<size_t>& pose_i,
                      const std::vector<size_t>& pose_j, Step2Blocks blocks, std::vector<Eigen::Vector3d>* velocities,
                      const ceres::LossFunction* loss, int threads = 1);

  void PrepareForEvaluation(bool evaluate_jacobians, bool new_evaluation_point) override;
  // Evaluates at the current parameter values (what Ceres does before each evaluation).
  void evaluate(bool with_jacobians);

  int columns() const override { return N; }
  const Eigen::Matrix<double, 6, 1>& residual(size_t k) const override { return residual_[k]; }
  const GlobalJacobian<N>& jacobian(size_t k) const { return jacobian_[k]; }
  Eigen::MatrixXd jacobian_dynamic(size_t k) const override { return jacobian_[k]; }
  // Robust sums over all intervals (with Jacobians only after evaluate(true)).
  const NormalEquations<N>& normal_equations() const { return sums_; }
  int num_velocity_parameters() const override { return 3 * static_cast<int>(used_poses_.size()); }

 private:
  TranslationState state(size_t k) const;
  void update_weights(bool newton);
  void factor();
  void solve_velocities();  // leaves N factored at v* with the Newton weights
  void velocity_step(std::vector<Eigen::Vector3d>& dv, std::vector<Eigen::Matrix<double, 6, 1>>& de) const;
  void apply_step(const std::vector<Eigen::Vector3d>& dv, const std::vector<Eigen::Matrix<double, 6, 1>>& de,
                  double alpha);
  double robust_cost(const std::vector<Eigen::Matrix<double, 6, 1>>& de,
                     double alpha) const;  // sum_k rho(|e_k + alpha de_k|^2)

  const std::vector<TranslationInterval>& intervals_;
  const std::vector<size_t>& pose_i_;
  const std::vector<size_t>& pose_j_;
  Step2Blocks blocks_;
  std::vector<Eigen::Vector3d>* v_;
  const ceres::LossFunction* loss_;
  int threads_;
  std::vector<double> weights_, curvature_;  // W_k = weights_[k] I + curvature_[k] e_k e_k^T
  // Per interval: whitened residual, velocity Jacobians, total global Jacobian.
  std::vector<Eigen::Matrix<double, 6, 1>> residual_;
  std::vector<Eigen::Matrix<double, 6, 3>> A_, B_;
  std::vector<Eigen::Matrix3d> AtA_, BtB_, AtB_;  // their products (factor())
  std::vector<GlobalJacobian<N>> jacobian_;
  // Per pose: block LDL^T of N along the chain (S^-1 and M = S_prev^-1 C), the intervals ending
  // and starting there (index or -1), and the poses some interval touches, in order.
  std::vector<Eigen::Matrix3d> S_inv_, M_;
  std::vector<long> prev_interval_, next_interval_;
  std::vector<size_t> used_poses_;
  NormalEquations<N> sums_;
  std::vector<Eigen::Matrix<double, 3, N>> rhs_;  // per pose, the Jacobian pass's right-hand sides
  bool have_residuals_ = false, have_jacobians_ = false;
};

extern template class VelocityElimination<kGlobalDim>;
extern template class VelocityElimination<kGlobalDimAccelScale>;
extern template class VelocityElimination<kGlobalDimIntrinsics>;

}  // namespace camimu
