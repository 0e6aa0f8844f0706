#include "camimu/calib/velocity_elimination.hpp"

#include <algorithm>
#include <cmath>

#include "camimu/core/errors.hpp"
#include "camimu/core/parallel.hpp"
#include "camimu/lie/so3.hpp"

namespace camimu {

using Eigen::Matrix3d;
using Eigen::Quaterniond;
using Eigen::Vector3d;
using Vec6 = Eigen::Matrix<double, 6, 1>;

template <int N>
VelocityElimination<N>::VelocityElimination(const std::vector<TranslationInterval>& intervals,
                                            const std::vector<size_t>& pose_i, const std::vector<size_t>& pose_j,
                                            Step2Blocks blocks, std::vector<Vector3d>* velocities,
                                            const ceres::LossFunction* loss, int threads)
    : intervals_(intervals),
      pose_i_(pose_i),
      pose_j_(pose_j),
      blocks_(blocks),
      v_(velocities),
      loss_(loss),
      threads_(threads) {
  if (pose_i.size() != intervals.size() || pose_j.size() != intervals.size())
    throw CalibrationError("velocity elimination: interval/pose count mismatch");
  const size_t n = intervals.size();
  weights_.assign(n, 1.0);
  curvature_.assign(n, 0.0);
  residual_.resize(n);
  A_.resize(n);
  B_.resize(n);
  AtA_.resize(n);
  BtB_.resize(n);
  AtB_.resize(n);
  jacobian_.resize(n);
  const size_t poses = n == 0 ? 0 : *std::max_element(pose_j.begin(), pose_j.end()) + 1;
  if (v_->size() < poses) throw CalibrationError("velocity elimination: fewer velocities than poses");
  S_inv_.assign(poses, Matrix3d::Zero());
  M_.assign(poses, Matrix3d::Zero());
  prev_interval_.assign(poses, -1);
  next_interval_.assign(poses, -1);
  std::vector<bool> used(poses, false);
  for (size_t k = 0; k < n; ++k) {
    const size_t i = pose_i[k], j = pose_j[k];
    if (k > 0 && i <= pose_i[k - 1]) throw CalibrationError("velocity elimination: intervals not in pose order");
    if (j <= i || prev_interval_[j] >= 0) throw CalibrationError("velocity elimination: poses must form chains");
    next_interval_[i] = static_cast<long>(k);
    prev_interval_[j] = static_cast<long>(k);
    used[i] = used[j] = true;
  }
  for (size_t f = 0; f < poses; ++f)
    if (used[f]) used_poses_.push_back(f);
}

template <int N>
TranslationState VelocityElimination<N>::state(size_t k) const {
  TranslationState x;
  const double* q = blocks_.q_imu_cam;
  x.q_imu_cam = Quaterniond(q[3], q[0], q[1], q[2]);
  x.gyro_bias_radps = Vector3d(blocks_.gyro_bias);
  x.gravity_unit = Vector3d(blocks_.gravity_unit);
  x.log_scale = blocks_.log_scale[0];
  x.p_imu_cam_m = Vector3d(blocks_.p_imu_cam);
  x.accel_bias_mps2 = Vector3d(blocks_.accel_bias);
  x.accel_scale = Vector3d(blocks_.accel_scale);
  if constexpr (N == kGlobalDimIntrinsics) {
    x.accel_misalignment = Vector3d(blocks_.accel_misalignment);
    x.gyro_correction = Eigen::Map<const Matrix3d>(blocks_.gyro_correction);
  }
  x.v_i = (*v_)[pose_i_[k]];
  x.v_j = (*v_)[pose_j_[k]];
  return x;
}

namespace {

// Block LDL^T solve along the chain: N x = rhs (in place), with S_f = D_f - C_p^T M_f,
// M_f = S_{f-1}^-1 C_p (C_p = A_p^T B_p of the interval p joining f-1 and f):
//   forward  y_f = rhs_f - M_f^T y_{f-1};   back  x_f = S_f^-1 y_f - M_{f+1} x_{f+1}.
// The chain of a pose f runs through pose_i[prev[f]] before it and pose_j[next[f]] after it
// (f - 1 and f + 1 for consecutive intervals; f -+ m for intervals spanning m poses, which form
// m interleaved chains). Poses ascend, so each predecessor is done before f.
template <int K>
void chain_solve(const std::vector<size_t>& used, const std::vector<long>& prev, const std::vector<long>& next,
                 const std::vector<size_t>& pose_i, const std::vector<size_t>& pose_j,
                 const std::vector<Matrix3d>& S_inv, const std::vector<Matrix3d>& M,
                 std::vector<Eigen::Matrix<double, 3, K>>& x) {
  for (size_t f : used)
    if (prev[f] >= 0) x[f] -= M[f].transpose() * x[pose_i[static_cast<size_t>(prev[f])]];
  for (auto it = used.rbegin(); it != used.rend(); ++it) {
    const size_t f = *it;
    Eigen::Matrix<double, 3, K> y = S_inv[f] * x[f];
    if (next[f] >= 0) {
      const size_t g = pose_j[static_cast<size_t>(next[f])];
      y -= M[g] * x[g];
    }
    x[f] = y;
  }
}

// The partial Jacobian of an interval in the reduced layout (the kCol* columns of the header).
template <int N>
inline void set_partial_jacobian(const TranslationLinearisation& t, GlobalJacobian<N>& J) {
  J.template middleCols<3>(kColPhi) = t.d_r_d_phi;
  J.template middleCols<3>(kColBg) = t.d_r_d_bg;
  J.template middleCols<3>(kColU) = t.d_r_d_u;
  J.col(kColSigma) = t.d_r_d_sigma;
  J.template middleCols<3>(kColP) = t.d_r_d_p;
  J.template middleCols<3>(kColBa) = t.d_r_d_ba;
  if constexpr (N >= kGlobalDimAccelScale) J.template middleCols<3>(kColTa) = t.d_r_d_ta;
  if constexpr (N == kGlobalDimIntrinsics) {
    J.template middleCols<3>(kColMa) = t.d_r_d_ma;
    J.template middleCols<9>(kColTg) = t.d_r_d_tg;
  }
}

// Interval m's part of a frame's right-hand side: J_kf^T W_k d_e_d_theta plus the Golub-Pereyra
// term (header comment), seen from its first frame (A side, J_v = A_k) or its second (B side,
// J_v = B_k); J its partial Jacobian, e its residual, W_k = w I + curvature e e^T.
template <int N>
inline Eigen::Matrix<double, 3, N> rhs_contribution(const TranslationInterval& m, const GlobalJacobian<N>& J,
                                                    const Vec6& e, double w, double curvature,
                                                    const Eigen::Matrix<double, 6, 3>& J_v, bool a_side,
                                                    double log_scale, const Matrix3d& R_imu_cam) {
  Eigen::Matrix<double, 6, N> WJ = w * J;  // W_k J
  if (curvature != 0) WJ.noalias() += curvature * e * (e.transpose() * J);
  const Vec6 Lte = m.sqrt_information.transpose() * e;
  const double inv_s = m.position_per_scale ? std::exp(-log_scale) : 1.0;
  const Vector3d z_v = Lte.head<3>(), z_p = inv_s * Lte.tail<3>();
  Eigen::Matrix<double, 3, N> c = J_v.transpose() * WJ;
  if (a_side) {
    c.template middleCols<3>(kColPhi) -= w * m.R_world_cam_i * lie::hat(R_imu_cam.transpose() * (z_v + m.dt_s * z_p));
    if (m.position_per_scale) c.col(kColSigma) += w * m.R_world_cam_i * R_imu_cam.transpose() * (m.dt_s * z_p);
  } else {
    c.template middleCols<3>(kColPhi) += w * m.R_world_cam_i * lie::hat(R_imu_cam.transpose() * z_v);
  }
  return c;
}

}  // namespace

template <int N>
void VelocityElimination<N>::update_weights(bool newton) {
  // W_k = rho' I + c_k e e^T: the Hessian of rho(|e|^2) / 2 in e (c_k = 2 rho''), its negative
  // curvature clipped to keep W_k positive definite (Huber's outlier branch is flat along e).
  parallel_chunks(intervals_.size(), useful_threads(threads_, intervals_.size()), [&](size_t, size_t begin, size_t end) {
    for (size_t k = begin; k < end; ++k) {
      weights_[k] = 1.0;
      curvature_[k] = 0.0;
      if (!loss_) continue;
      const double s = residual_[k].squaredNorm();
      double rho[3];
      loss_->Evaluate(s, rho);
      weights_[k] = rho[1];
      if (newton && s > 0) curvature_[k] = std::max(2.0 * rho[2], -0.9 * rho[1] / s);
    }
  });
}

template <int N>
void VelocityElimination<N>::factor() {
  // N = sum_k [A_k B_k]^T W_k [A_k B_k]: D_f from A^T W A (f = i) and B^T W B (f = j), C_k = A^T W B.
  // A^T A, B^T B and A^T B do not depend on the velocities: formed once per evaluation point
  // (evaluate), not once per velocity iteration. D_f and C (before the elimination) per pose in
  // parallel, held in S_inv_[f] and M_[f] until the elimination along the chains (pose after
  // pose) replaces them.
  const size_t used = used_poses_.size();
  parallel_chunks(used, useful_threads(threads_, used), [&](size_t, size_t begin, size_t end) {
    for (size_t u = begin; u < end; ++u) {
      const size_t f = used_poses_[u];
      Matrix3d& D = S_inv_[f];
      D.setZero();
      if (const long k = next_interval_[f]; k >= 0) {
        D += weights_[k] * AtA_[k];
        if (curvature_[k] != 0) {
          const Vector3d Ate = A_[k].transpose() * residual_[k];
          D += curvature_[k] * Ate * Ate.transpose();
        }
      }
      if (const long k = prev_interval_[f]; k >= 0) {
        Matrix3d& C = M_[f];
        C = weights_[k] * AtB_[k];
        D += weights_[k] * BtB_[k];
        if (curvature_[k] != 0) {
          const Vector3d Ate = A_[k].transpose() * residual_[k], Bte = B_[k].transpose() * residual_[k];
          C += curvature_[k] * Ate * Bte.transpose();
          D += curvature_[k] * Bte * Bte.transpose();
        }
      }
    }
  });
  for (size_t f : used_poses_) {
    Matrix3d D = S_inv_[f];
    if (const long k = prev_interval_[f]; k >= 0) {
      const Matrix3d C = M_[f];
      M_[f] = S_inv_[pose_i_[static_cast<size_t>(k)]] * C;
      D -= C.transpose() * M_[f];
    }
    S_inv_[f] = D.inverse();
  }
}

template <int N>
double VelocityElimination<N>::robust_cost(const std::vector<Vec6>& de, double alpha) const {
  double c = 0;
  for (size_t k = 0; k < residual_.size(); ++k) {
    const double s = (residual_[k] + alpha * de[k]).squaredNorm();
    if (!loss_) {
      c += s;
      continue;
    }
    double rho[3];
    loss_->Evaluate(s, rho);
    c += rho[0];
  }
  return c;
}

template <int N>
void VelocityElimination<N>::velocity_step(std::vector<Vector3d>& dv, std::vector<Vec6>& de) const {
  // Newton step  N dv = -sum_k rho'_k J_kf^T e_k  on sum_k rho(|e_k + A_k dv_i + B_k dv_j|^2);
  // without a loss (W = I) it is the exact least-squares solution because e is linear in v.
  // A pose's right-hand side takes the interval ending there before the one starting there
  // (intervals ascend in their first pose), per pose in parallel.
  dv.assign(S_inv_.size(), Vector3d::Zero());
  const size_t used = used_poses_.size(), n = intervals_.size();
  parallel_chunks(used, useful_threads(threads_, used), [&](size_t, size_t begin, size_t end) {
    for (size_t u = begin; u < end; ++u) {
      const size_t f = used_poses_[u];
      if (const long k = prev_interval_[f]; k >= 0) dv[f] -= weights_[k] * B_[k].transpose() * residual_[k];
      if (const long k = next_interval_[f]; k >= 0) dv[f] -= weights_[k] * A_[k].transpose() * residual_[k];
    }
  });
  chain_solve<1>(used_poses_, prev_interval_, next_interval_, pose_i_, pose_j_, S_inv_, M_, dv);
  de.resize(n);
  parallel_chunks(n, useful_threads(threads_, n), [&](size_t, size_t begin, size_t end) {
    for (size_t k = begin; k < end; ++k) de[k] = A_[k] * dv[pose_i_[k]] + B_[k] * dv[pose_j_[k]];
  });
}

template <int N>
void VelocityElimination<N>::apply_step(const std::vector<Vector3d>& dv, const std::vector<Vec6>& de, double alpha) {
  for (size_t f : used_poses_) (*v_)[f] += alpha * dv[f];
  for (size_t k = 0; k < residual_.size(); ++k) residual_[k] += alpha * de[k];
}

template <int N>
void VelocityElimination<N>::solve_velocities() {
  std::vector<Vector3d> dv;
  std::vector<Vec6> de;
  if (!loss_) {  // W = I: one exact step, and N stays valid at v* (it does not depend on v)
    update_weights(false);
    factor();
    velocity_step(dv, de);
    apply_step(dv, de, 1.0);
    return;
  }
  // Robust: damped Newton on the (for Huber convex) velocity problem. The step is halved until
  // the cost descends (Huber's outlier branch is flat along e, so full steps can overshoot); an
  // IRLS step (W = rho' I) is the fallback. Stops when a step lowers the cost by less than 1e-6
  // of it (the solver's own tolerances are far coarser).
  de.assign(intervals_.size(), Vec6::Zero());
  double cost = robust_cost(de, 0.0);
  for (int it = 0; it < 30; ++it) {
    update_weights(true);
    factor();
    velocity_step(dv, de);
    double alpha = 1.0, new_cost = robust_cost(de, alpha);
    for (int h = 0; h < 6 && new_cost > cost; ++h) new_cost = robust_cost(de, alpha *= 0.5);
    if (new_cost > cost) {
      update_weights(false);
      factor();
      velocity_step(dv, de);
      alpha = 1.0;
      new_cost = robust_cost(de, alpha);
      if (new_cost > cost) break;
    }
    apply_step(dv, de, alpha);
    const bool done = cost - new_cost <= 1e-6 * cost;
    cost = new_cost;
    if (done) break;
  }
  update_weights(true);
  factor();
}

template <int N>
void VelocityElimination<N>::evaluate(bool with_jacobians) {
  const size_t n = intervals_.size();
  const int threads = useful_threads(threads_, n);
  if (!have_residuals_) {
    parallel_chunks(n, threads, [&](size_t, size_t begin, size_t end) {
      for (size_t k = begin; k < end; ++k) {
        const TranslationLinearisation t =
            linearise_translation(intervals_[k], state(k), TranslationJacobians::velocities);
        residual_[k] = t.residual;
        A_[k] = t.d_r_d_vi;
        B_[k] = t.d_r_d_vj;
        AtA_[k].noalias() = A_[k].transpose() * A_[k];
        BtB_[k].noalias() = B_[k].transpose() * B_[k];
        AtB_[k].noalias() = A_[k].transpose() * B_[k];
      }
    });
    solve_velocities();
    sums_ =
        sum_normal_equations<N>(n, threads_, [&](auto& ne, size_t k) { ne.template add_cost<6>(residual_[k], loss_); });
    have_residuals_ = true;
  }
  if (!with_jacobians || have_jacobians_) return;
  const double* q = blocks_.q_imu_cam;
  const Matrix3d R_imu_cam = Quaterniond(q[3], q[0], q[1], q[2]).normalized().toRotationMatrix();
  // Partial Jacobians at v* (per interval, in parallel).
  parallel_chunks(n, threads, [&](size_t, size_t begin, size_t end) {
    for (size_t k = begin; k < end; ++k) {
      const TranslationLinearisation t = linearise_translation(intervals_[k], state(k), TranslationJacobians::all);
      residual_[k] = t.residual;  // same value as after the velocity step, recomputed at v*
      set_partial_jacobian<N>(t, jacobian_[k]);
    }
  });
  // Right-hand side per frame, gathered from its two intervals (in parallel over frames).
  auto contribution = [&](size_t k, bool a_side) {
    return rhs_contribution<N>(intervals_[k], jacobian_[k], residual_[k], weights_[k], curvature_[k],
                               a_side ? A_[k] : B_[k], a_side, blocks_.log_scale[0], R_imu_cam);
  };
  std::vector<Eigen::Matrix<double, 3, N>>& rhs = rhs_;  // kept: 40 MB on 1 h, page-faulted anew if freed
  rhs.resize(S_inv_.size());
  parallel_chunks(used_poses_.size(), threads, [&](size_t, size_t begin, size_t end) {
    for (size_t u = begin; u < end; ++u) {
      const size_t f = used_poses_[u];
      rhs[f].setZero();
      if (next_interval_[f] >= 0) rhs[f] -= contribution(static_cast<size_t>(next_interval_[f]), true);
      if (prev_interval_[f] >= 0) rhs[f] -= contribution(static_cast<size_t>(prev_interval_[f]), false);
    }
  });
  chain_solve<N>(used_poses_, prev_interval_, next_interval_, pose_i_, pose_j_, S_inv_, M_, rhs);
  parallel_chunks(n, threads, [&](size_t, size_t begin, size_t end) {
    for (size_t k = begin; k < end; ++k) jacobian_[k] += A_[k] * rhs[pose_i_[k]] + B_[k] * rhs[pose_j_[k]];
  });
  sums_ = sum_normal_equations<N>(n, threads_,
                                  [&](auto& ne, size_t k) { ne.template add<6>(residual_[k], jacobian_[k], loss_); });
  have_jacobians_ = true;
}

template <int N>
void VelocityElimination<N>::PrepareForEvaluation(bool evaluate_jacobians, bool new_evaluation_point) {
  if (new_evaluation_point) have_residuals_ = have_jacobians_ = false;
  evaluate(evaluate_jacobians);
}

template class VelocityElimination<kGlobalDim>;
template class VelocityElimination<kGlobalDimAccelScale>;
template class VelocityElimination<kGlobalDimIntrinsics>;

}  // namespace camimu
