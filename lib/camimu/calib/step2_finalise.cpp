// Step 2's finalise stage (step2_solve.hpp): the result, information and residual statistics at
// the robust solution.
#include <algorithm>
#include <cmath>
#include <map>
#include <string>

#include "camimu/calib/predicted_intervals.hpp"
#include "camimu/calib/residual_correlation.hpp"
#include "camimu/calib/step1_problem.hpp"
#include "camimu/calib/step2_solve.hpp"

namespace camimu {

using Eigen::Vector3d;

// The estimated global blocks with their tangent names: step 1's (joint refinement only), then
// lever arm, gravity, scale and accelerometer bias.
std::vector<GlobalBlock> step2_global_blocks(Step2Solve& s) {
  const SolverOptions& options = s.options;
  std::vector<GlobalBlock> global;
  if (options.joint_refinement) global = step1_global_blocks(s.q, s.bg, s.off, s.drift, options);
  if (!options.fix_translation)
    global.push_back({s.p_bc.data(), {"translation_m.x", "translation_m.y", "translation_m.z"}});
  if (!options.fix_gravity) global.push_back({s.u.data(), {"gravity.tangent_a", "gravity.tangent_b"}});
  if (options.free_scale) global.push_back({s.log_scale, {"log_scale"}});
  if (!options.fix_accel_bias)
    global.push_back({s.ba.data(), {"accel_bias_mps2.x", "accel_bias_mps2.y", "accel_bias_mps2.z"}});
  if (options.any_accel_scale()) {
    GlobalBlock b{s.ta.data(), {}};
    if (options.accel_scale_isotropic) b.names.push_back("accel_scale.all");
    else
      for (size_t k = 0; k < 3; ++k)
        if (options.estimate_accel_scale[k]) b.names.push_back(std::string("accel_scale.") + "xyz"[k]);
    global.push_back(b);
  }
  if (options.any_gyro_intrinsics()) {
    GlobalBlock m{s.ma.data(), {}}, t{s.tg.data(), {}};
    for (size_t k = 0; k < 3; ++k)
      if (options.estimate_accel_misalignment[k]) m.names.push_back(accel_misalignment_name(k));
    for (size_t k = 0; k < 9; ++k)
      if (options.estimate_gyro_matrix[k]) t.names.push_back(gyro_matrix_name(k));
    if (!m.names.empty()) global.push_back(m);
    if (!t.names.empty()) global.push_back(t);
  }
  return global;
}

std::string accel_misalignment_name(size_t k) {
  static const char* const names[3] = {"yx", "zx", "zy"};
  return std::string("accel_misalignment.") + names[k];
}

std::string gyro_matrix_name(size_t k) {  // column-major entry k: row k % 3, column k / 3
  return std::string("gyro_matrix.") + "xyz"[k % 3] + "xyz"[k / 3];
}

// Information at the solution over `global` (the velocities are eliminated exactly, so the
// reduced J^T J is the marginal information), from a problem over `intervals` started at
// `velocities`. With `scores`, the reduced rows of one of the interleaved chains are added to it
// (their overlap is already in the 1 / m weight).
Information information_of(Step2Solve& s, const std::vector<GlobalBlock>& global,
                           const std::vector<TranslationInterval>& intervals, std::vector<Vector3d> velocities,
                           ScoreSeries* scores) {
  const IntervalSet& set = s.set();
  const std::unique_ptr<Step2Problem> reduced = build_step2_problem(s, intervals, &velocities);
  Information info = information_at_solution(*reduced->problem, global);
  info.num_parameters += reduced->elimination->num_velocity_parameters();
  if (scores)  // the evaluation above left the reduced residuals and Jacobians in the elimination
    for (size_t k = 0; k < intervals.size(); ++k)
      if ((set.pose_i[k] - set.pose_i.front()) % s.stride == 0)
        scores->add(reduced->elimination->jacobian_dynamic(k), reduced->elimination->residual(k),
                    s.options.loss_scale * std::sqrt(2.0) / std::sqrt(static_cast<double>(s.chains)));
  return info;
}

namespace {

// How the residuals' correlation in time inflates each sigma (residual_correlation.hpp): the
// translation rows' scores for the lever arm, gravity, scale and accelerometer bias; the rotation
// rows' for rotation, gyro bias and offset (joint refinement only).
void correlation_times(const Step2Solve& s, const ScoreSeries& translation_scores, Step2Result& out) {
  // Rotation and gyro bias come from the rotation rows below: their translation-row taus are not computed.
  std::vector<std::string> own = {"translation_m.x",   "translation_m.y",   "translation_m.z", "accel_bias_mps2.x",
                                  "accel_bias_mps2.y", "accel_bias_mps2.z", "log_scale",       "gravity.u_x",
                                  "gravity.u_y",       "gravity.u_z"};
  const bool with_tg = s.options.any_gyro_intrinsics();
  if (with_tg || s.options.any_accel_scale())
    own.insert(own.end(), {"accel_scale.x", "accel_scale.y", "accel_scale.z"});
  std::vector<std::string> intrinsics;  // the other intrinsics' estimated entries (after own's 13)
  for (size_t k = 0; with_tg && k < 3; ++k)
    if (s.options.estimate_accel_misalignment[k]) intrinsics.push_back(accel_misalignment_name(k));
  for (size_t k = 0; with_tg && k < 9; ++k)
    if (s.options.estimate_gyro_matrix[k]) intrinsics.push_back(gyro_matrix_name(k));
  std::vector<std::string> asked = own;
  asked.insert(asked.end(), intrinsics.begin(), intrinsics.end());
  const std::map<std::string, double> t = translation_scores.correlation_times(asked);
  for (const std::string& n : intrinsics) out.correlation_time[n] = t.at(n);
  for (size_t k = 0; k < 7; ++k) out.correlation_time[own[k]] = t.at(own[k]);
  // The accelerometer scale per estimated axis; one common factor takes the largest of the three
  // (its score is their sum, correlated at most as the most correlated one).
  const double tau_common =
      own.size() > 10 ? std::max({t.at("accel_scale.x"), t.at("accel_scale.y"), t.at("accel_scale.z")}) : 1.0;
  for (size_t k = 10; k < own.size(); ++k)
    if (s.options.estimate_accel_scale[k - 10] && s.options.any_accel_scale())
      out.correlation_time[own[k]] = s.options.accel_scale_isotropic ? tau_common : t.at(own[k]);
  out.correlation_time["gravity"] = std::max({t.at("gravity.u_x"), t.at("gravity.u_y"), t.at("gravity.u_z")});
  if (s.options.joint_refinement)
    for (const auto& [name, tau] : rotation_score_correlation_times(s.consecutive.rotation, s.lin, s.options.loss_scale,
                                                                    s.options.estimate_clock_drift))
      out.correlation_time[name] = tau;
}

// The information on the IMU-predicted data (observability). The predicted rotations stand in for
// the measured ones while the problem is built (swapped back after: no copy of the whole interval set).
Information predicted_information(Step2Solve& s, const std::vector<GlobalBlock>& global) {
  IntervalSet& rot = s.rot();
  std::vector<RotationInterval> rotation = predicted_rotation_intervals(rot, s.lin);
  const std::vector<TranslationInterval> predicted_iv = predicted_translation_intervals(s.set(), s.iv, s.lin);
  std::swap(rot.rotation, rotation);
  Information info = information_of(s, global, predicted_iv, s.v, nullptr);
  std::swap(rot.rotation, rotation);
  return info;
}

// The "after" residual statistics, outliers (whitened norm beyond the loss scale) and the
// per-interval residuals.
void residual_statistics_after(const Step2Solve& s, Step2Result& out) {
  std::vector<Vector3d> rv, rp;
  std::vector<Eigen::Matrix<double, 6, 1>> rc;
  step2_residual_vectors(s, rv, rp, &rc);
  for (size_t k = 0; k < s.iv.size(); ++k)
    if ((s.iv[k].sqrt_information * rc[k]).norm() > s.options.loss_scale * std::sqrt(2.0)) ++out.outlier_rows;
  out.interval_pose_i = s.set().pose_i;
  out.interval_pose_j = s.set().pose_j;
  out.interval_dt_s.clear();
  out.interval_R_world_imu_i.clear();
  out.interval_displacement.clear();
  const Eigen::Matrix3d R_imu_cam = Eigen::Quaterniond(s.q[3], s.q[0], s.q[1], s.q[2]).normalized().toRotationMatrix();
  for (const TranslationInterval& m : s.iv) {
    out.interval_dt_s.push_back(m.dt_s);
    out.interval_R_world_imu_i.push_back(m.R_world_cam_i * R_imu_cam.transpose());
    out.interval_displacement.push_back(m.p_world_cam_j - m.p_world_cam_i);
  }
  out.velocity_residuals_per_interval = rv;
  out.position_residuals_per_interval = rp;
}

}  // namespace

void finalise_step2(Step2Solve& s, Step2Result& out) {
  s.robust = true;  // information and statistics at the robust solution
  out.step1 = s.lin;
  out.translation_sigma_scale = s.options.translation_sigma_scale;
  out.rotation_sigma_scale = s.options.rotation_sigma_scale;
  out.state.p_imu_cam_m = s.p_bc;
  out.state.gravity_world_mps2 = s.G * s.u.normalized();
  out.state.accel_bias_mps2 = s.ba;
  out.state.scale = std::exp(s.log_scale[0]);
  out.state.accel_scale = s.ta;
  out.state.accel_misalignment = s.ma;
  out.state.gyro_correction = s.tg;
  out.accel_misalignment_estimated = s.options.estimate_accel_misalignment;
  out.gyro_matrix_estimated = s.options.estimate_gyro_matrix;
  out.accel_scale_estimated = s.options.estimate_accel_scale;
  out.accel_scale_isotropic = s.options.accel_scale_isotropic;
  out.accel_bias_prior_sigma_mps2 = s.options.any_accel_scale() ? s.options.accel_bias_prior_sigma_mps2 : 0.0;

  const std::vector<GlobalBlock> global = step2_global_blocks(s);
  ScoreSeries translation_scores;
  translation_scores.names = {"rotation.x",      "rotation.y",        "rotation.z",        "gyro_bias.x",
                              "gyro_bias.y",     "gyro_bias.z",       "gravity.u_x",       "gravity.u_y",
                              "gravity.u_z",     "log_scale",         "translation_m.x",   "translation_m.y",
                              "translation_m.z", "accel_bias_mps2.x", "accel_bias_mps2.y", "accel_bias_mps2.z"};
  const bool with_tg = s.options.any_gyro_intrinsics();
  if (with_tg || s.options.any_accel_scale())  // the columns exist only then (velocity_elimination.hpp)
    for (const char* n : {"accel_scale.x", "accel_scale.y", "accel_scale.z"}) translation_scores.names.push_back(n);
  if (with_tg) {
    for (size_t k = 0; k < 3; ++k) translation_scores.names.push_back(accel_misalignment_name(k));
    for (size_t k = 0; k < 9; ++k) translation_scores.names.push_back(gyro_matrix_name(k));
  }
  out.information = information_of(s, global, s.iv, s.v, &translation_scores);
  correlation_times(s, translation_scores, out);
  s.clock.lap("information");
  out.predicted_information = predicted_information(s, global);
  residual_statistics_after(s, out);
  s.clock.lap("predicted information and residual statistics");
}

}  // namespace camimu
