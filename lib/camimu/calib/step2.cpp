#include "camimu/calib/step2.hpp"

#include <algorithm>
#include <cmath>
#include <future>
#include <string>

#include "camimu/calib/frame_triplets.hpp"
#include "camimu/calib/norm_constrained_least_squares.hpp"
#include "camimu/calib/step2_intrinsics.hpp"
#include "camimu/calib/step2_solve.hpp"
#include "camimu/core/errors.hpp"
#include "camimu/core/log.hpp"
#include "camimu/core/parallel.hpp"

namespace camimu {

using Eigen::Matrix3d;
using Eigen::Quaterniond;
using Eigen::Vector3d;

std::vector<TranslationInterval> make_translation_intervals(const IntervalSet& set,
                                                            const std::vector<StampedPose>& poses,
                                                            const SolverOptions& options, double scale_ref) {
  // Independent per interval: chunks on options.num_threads threads (identical for any count).
  std::vector<TranslationInterval> out(set.preintegrated.size());
  const double sp2 = options.position_noise_m * options.position_noise_m;
  const size_t n = out.size();
  parallel_chunks(n, useful_threads(options.num_threads, n), [&](size_t, size_t begin, size_t end) {
    for (size_t k = begin; k < end; ++k) {
      const Preintegrated& pre = set.preintegrated[k];
      TranslationInterval& m = out[k];
      m.dt_s = pre.dt_s;
      m.dv = pre.dv;
      m.dp = pre.dp;
      m.d_dv_d_bg = pre.d_dv_d_bg;
      m.d_dv_d_ba = pre.d_dv_d_ba;
      m.d_dp_d_bg = pre.d_dp_d_bg;
      m.d_dp_d_ba = pre.d_dp_d_ba;
      m.d_dv_d_sa = pre.d_dv_d_sa;
      m.d_dp_d_sa = pre.d_dp_d_sa;
      m.intrinsics = pre.intrinsics;
      m.gyro_bias_lin_radps = pre.gyro_bias_lin_radps;
      m.accel_bias_lin_mps2 = pre.accel_bias_lin_mps2;
      const StampedPose& a = poses[set.pose_i[k]];
      const StampedPose& b = poses[set.pose_j[k]];
      m.R_world_cam_i = a.q_world_cam.toRotationMatrix();
      m.R_world_cam_j = b.q_world_cam.toRotationMatrix();
      m.p_world_cam_i = a.p_world_cam;
      m.p_world_cam_j = b.p_world_cam;
      m.gravity_norm_mps2 = options.gravity_norm_mps2;
      // Weight: the (dv, dp) block of the preintegration covariance, plus camera position noise
      // on both ends of the interval in the position rows (isotropic, so R_i^T (2 sp^2 I) R_i = 2 sp^2 I).
      Eigen::Matrix<double, 6, 6> Sigma = pre.covariance.block<6, 6>(3, 3);
      Sigma.block<3, 3>(3, 3) += 2.0 * sp2 * Matrix3d::Identity();
      if (options.free_scale) {
        m.position_per_scale = true;
        Sigma.block<3, 3>(3, 0) /= scale_ref;
        Sigma.block<3, 3>(0, 3) /= scale_ref;
        Sigma.block<3, 3>(3, 3) /= scale_ref * scale_ref;
      }
      // Overlapping rows (step2_interval.hpp): each carries 1 / overlap of its weight.
      m.sqrt_information =
          Eigen::Matrix<double, 6, 6>(Eigen::LLT<Eigen::Matrix<double, 6, 6>>(Sigma.inverse()).matrixU()) /
          (options.translation_sigma_scale * std::sqrt(static_cast<double>(std::max(1, options.step2_overlap))));
    }
  });
  return out;
}

LinearInit linear_init_step2(const std::vector<TranslationInterval>& iv, const std::vector<size_t>& pose_i,
                             const std::vector<size_t>& pose_j, const Quaterniond& q_imu_cam, bool free_scale,
                             double window_s, double fixed_gravity_norm_mps2, const Vector3d& gravity_hint) {
  // Least squares over the three-frame rows of windows lasting about window_s (frame_triplets.hpp).
  const int n_unknown = free_scale ? 7 : 6;  // [s], p_imu_cam (3), g (3)
  Eigen::MatrixXd AtA = Eigen::MatrixXd::Zero(n_unknown, n_unknown);
  Eigen::VectorXd Atb = Eigen::VectorXd::Zero(n_unknown);
  LinearInit out;
  for (const FrameTriplet& t : frame_triplets(iv, pose_i, pose_j, q_imu_cam, window_s)) {
    Vector3d gamma = t.gamma;
    Eigen::Matrix<double, 3, Eigen::Dynamic> row(3, n_unknown);
    int c = 0;
    if (free_scale) row.col(c++) = t.lambda;
    else gamma -= t.lambda;  // s = 1 moves to the right-hand side
    row.block<3, 3>(0, c) = t.Phi;
    row.block<3, 3>(0, c + 3) = t.beta;
    // Normalise each triplet by its time scale so long and short windows weigh alike.
    const double wgt = 1.0 / (t.t12 * t.t23 * (t.t12 + t.t23));
    AtA += wgt * wgt * row.transpose() * row;
    Atb += wgt * wgt * row.transpose() * gamma;
    ++out.triplets;
  }
  if (out.triplets < 4)
    throw CalibrationError("too few usable frame triplets (" + std::to_string(out.triplets) +
                           ") for the translation initialisation");
  Eigen::VectorXd x(n_unknown);
  if (fixed_gravity_norm_mps2 > 0) {
    // |g| known: the same rows with the norm constraint (norm_constrained_least_squares.hpp).
    const NormConstrainedSolution sol = norm_constrained_least_squares(AtA, Atb, fixed_gravity_norm_mps2, gravity_hint);
    x << sol.y, sol.g;
    out.gravity_norm_fixed = true;
  } else {
    x = AtA.ldlt().solve(Atb);
  }
  int c = 0;
  out.state.scale = free_scale ? x(c++) : 1.0;
  out.state.p_imu_cam_m = x.segment<3>(c);
  Vector3d g = x.segment<3>(c + 3);
  out.gravity_norm_mps2 = g.norm();
  out.state.gravity_world_mps2 = g;
  return out;
}

Vector3d mean_specific_force_gravity(const std::vector<TranslationInterval>& iv, const Quaterniond& q_imu_cam) {
  const Matrix3d R_imu_cam = q_imu_cam.toRotationMatrix();
  Vector3d sum = Vector3d::Zero();
  double T = 0;
  for (const TranslationInterval& m : iv) {
    sum += m.R_world_cam_i * R_imu_cam.transpose() * m.dv;
    T += m.dt_s;
  }
  return T > 0 ? Vector3d(-sum / T) : Vector3d::Zero();
}

// The stages and their state are in step2_solve.hpp.
Step2Result solve_step2(const std::vector<ImuSample>& imu, const std::vector<StampedPose>& poses,
                        const Step1Result& step1, const SolverOptions& configured) {
  Step2Result out;
  Step2Solve s(imu, poses, step1, configured);
  init_step2(s, out);
  // auto intrinsics: at least one round after the decision (below), which solves with it.
  const int rounds = std::max(s.options.accel_scale_auto ? 2 : 1, s.options.max_relinearisations);
  for (int round = 0; round < rounds; ++round) {
    const bool more = solve_step2_round(s, round, out);
    // --imu-intrinsics auto: decided once, after the least-squares round (step2_intrinsics.hpp);
    // round 0 always asks for more, so the next round solves with the decision.
    if (round == 0 && s.options.accel_scale_auto) {
      apply_accel_scale_choice(choose_accel_scale(s), s, out);
      s.options.accel_scale_auto = false;
    }
    if (!more) break;
  }
  s.clock.lap("solves");
  // The length check runs on a snapshot beside finalise: it only reads s.consecutive's
  // preintegrations and pose indices (finalise swaps its rotation rows in and out), and
  // s.consecutive moves into the result only after the join.
  Step2Solve x0(imu, poses, step1, s.options);
  snapshot_solution(s, x0);
  const Step2Interval& chosen = out.interval;
  const double sigma_rotation_rad = out.pose_rotation_noise_rad;
  std::future<std::vector<NeighbourLength>> neighbours = std::async(
      std::launch::async, carry([&] { return check_neighbour_lengths(x0, s.consecutive, chosen); }));
  std::future<RotationNoiseCheck> rotation_noise;  // free scale only (step2_solve.hpp)
  if (s.options.free_scale)
    rotation_noise = std::async(std::launch::async, carry([&] {
                                  return check_rotation_noise(x0, s.consecutive, chosen, sigma_rotation_rad);
                                }));
  finalise_step2(s, out);
  out.interval.neighbours = neighbours.get();
  if (rotation_noise.valid()) out.interval.rotation_noise = rotation_noise.get();
  // After the join: it lends s.consecutive's windows gyro-matrix Jacobians for a while.
  out.gyro_scale_held_sensitivity = held_gyro_scale_sensitivity(s);
  out.intervals = std::move(s.consecutive);
  out.summary.time_s = s.clock.total_s();
  return out;
}

}  // namespace camimu
