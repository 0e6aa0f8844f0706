#include "camimu/calib/step2.hpp"

#include <ceres/ceres.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <memory>

#include "camimu/core/residual_stats.hpp"
#include "camimu/calib/frame_triplets.hpp"
#include "camimu/calib/predicted_intervals.hpp"
#include "camimu/calib/residual_correlation.hpp"
#include "camimu/calib/right_quaternion_manifold.hpp"
#include "camimu/calib/step2_interval.hpp"
#include "camimu/calib/velocity_elimination.hpp"
#include "camimu/core/errors.hpp"
#include "camimu/core/robust_stats.hpp"
#include "camimu/core/log.hpp"
#include "camimu/core/parallel.hpp"
#include "camimu/core/units.hpp"
#include "camimu/lie/so3.hpp"

namespace camimu {

using Eigen::Matrix3d;
using Eigen::Quaterniond;
using Eigen::Vector3d;

std::vector<TranslationInterval> make_translation_intervals(const IntervalSet& set, const std::vector<StampedPose>& poses,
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
      m.sqrt_information = Eigen::Matrix<double, 6, 6>(Eigen::LLT<Eigen::Matrix<double, 6, 6>>(Sigma.inverse()).matrixU()) /
                           (options.translation_sigma_scale * std::sqrt(static_cast<double>(std::max(1, options.step2_overlap))));
    }
  });
  return out;
}

LinearInit linear_init_step2(const std::vector<TranslationInterval>& iv, const std::vector<size_t>& pose_i,
                             const std::vector<size_t>& pose_j, const Quaterniond& q_imu_cam, bool free_scale,
                             double window_s) {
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
  if (out.triplets < 4) throw CalibrationError("too few usable frame triplets (" + std::to_string(out.triplets) +
                                               ") for the translation initialisation");
  const Eigen::VectorXd x = AtA.ldlt().solve(Atb);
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

Step2Result solve_step2(const std::vector<ImuSample>& imu, const std::vector<StampedPose>& poses,
                        const Step1Result& step1, const SolverOptions& configured) {
  const auto t_start = std::chrono::steady_clock::now();
  auto t_lap = t_start;
  auto lap = [&t_lap](const char* what) {  // stage times at debug level
    const auto now = std::chrono::steady_clock::now();
    log::debug(std::string("step 2: ") + what + " " + std::to_string(std::chrono::duration<double>(now - t_lap).count()) + " s");
    t_lap = now;
  };
  SolverOptions options = configured;
  options.rotation_sigma_scale = step1.rotation_sigma_scale;  // translation scale re-estimated below
  Step2Result out;
  Step1State lin = step1.state;
  std::vector<double> steps;
  for (size_t k = 0; k + 1 < poses.size(); ++k) steps.push_back(1e-9 * static_cast<double>(poses[k + 1].t_ns - poses[k].t_ns));
  const double pose_step_s = median(steps);
  // Consecutive intervals (accel terms): the linear start, the interval choice and, in the joint
  // refinement, the rotation rows.
  IntervalSet consecutive = build_intervals(imu, poses, lin, options, true);
  lap("preintegration");
  std::vector<TranslationInterval> iv1 = make_translation_intervals(consecutive, poses, options);
  if (iv1.size() < 20) throw CalibrationError("too few camera intervals for step 2");

  // Linear initialisation, retried over longer windows while its |g| or scale is implausible:
  // longer windows average the position noise down (SfM poses need 0.5-1 s).
  const double G = options.gravity_norm_mps2;
  auto plausible = [&](const LinearInit& li) {
    return std::abs(li.gravity_norm_mps2 - G) <= 0.15 * G && (!options.free_scale || li.state.scale > 0);
  };
  LinearInit init;
  std::string tried;
  for (const double window_s : {0.3, 1.0, 2.0}) {
    try {
      init = linear_init_step2(iv1, consecutive.pose_i, consecutive.pose_j, lin.q_imu_cam, options.free_scale, window_s);
    } catch (const CalibrationError&) {
      if (window_s == 0.3) throw;  // too few triplets already at the shortest window
      break;
    }
    tried += (tried.empty() ? "" : ", ") + std::to_string(window_s).substr(0, 3) + " s (|g| " +
             std::to_string(init.gravity_norm_mps2).substr(0, 5) + (options.free_scale ? ", scale " + std::to_string(init.state.scale) : "") + ")";
    out.linear_init_window_s = window_s;
    if (plausible(init)) break;
  }
  if (out.linear_init_window_s > 0.3 && plausible(init))
    log::info("step 2: linear initialisation plausible only over " + std::to_string(out.linear_init_window_s) +
              " s windows (tried " + tried + ")");
  out.gravity_norm_linear_init_mps2 = init.gravity_norm_mps2;
  if (options.free_scale && init.state.scale <= 0)
    throw CalibrationError("the linear initialisation found no positive trajectory scale over windows of 0.3, 1 and 2 s "
                           "(tried " + tried + "): the trajectory does not accelerate enough against its noise to "
                           "determine the scale; record faster back-and-forth translation along several axes");
  // Implausible |g|: the elimination was degenerate or the scale is wrong; its direction is no
  // better, so gravity starts from the mean specific force instead.
  const bool linear_gravity_bad = std::abs(init.gravity_norm_mps2 - G) > 0.15 * G;
  if (linear_gravity_bad)
    out.warnings.push_back("the linear initialisation found |g| = " + std::to_string(init.gravity_norm_mps2) +
                           " m/s^2 (expected " + std::to_string(G) + "; tried " + tried +
                           "): check the trajectory's scale and units, or use --scale free for monocular SLAM; "
                           "gravity starts from the mean specific force instead");
  Step2State x0 = init.state;
  if (options.initial_p_imu_cam_m) x0.p_imu_cam_m = *options.initial_p_imu_cam_m;
  if (options.initial_accel_bias_mps2) x0.accel_bias_mps2 = *options.initial_accel_bias_mps2;
  const Vector3d g_start = linear_gravity_bad ? mean_specific_force_gravity(iv1, lin.q_imu_cam) : init.state.gravity_world_mps2;

  // The rows' length from the data (step2_interval.hpp), then rows over that many poses. The
  // pose rotation noise there is at most what step 1's residuals allow: per axis, their robust
  // variance is 2 sigma_c^2 plus the gyro's sigma_g^2 dt.
  double sigma_c = options.pose_rotation_noise_estimate_deg * kPi / 180.0;
  if (!step1.intervals.rotation.empty()) {
    std::vector<double> dts;
    for (const Preintegrated& pre : step1.intervals.preintegrated) dts.push_back(pre.dt_s);
    const double var = robust_axis_variance(rotation_residuals(step1.intervals, step1.state));
    const double sg = options.imu_noise.gyro_noise_density_radps_sqrthz;
    sigma_c = std::min(sigma_c, std::sqrt(std::max(0.0, var - sg * sg * median(dts)) / 2.0));
  }
  out.pose_rotation_noise_rad = sigma_c;
  out.interval = choose_step2_interval(iv1, consecutive.pose_i, consecutive.pose_j, lin.q_imu_cam, x0.scale,
                                       options.free_scale, options.pose_position_noise_estimate, sigma_c, pose_step_s,
                                       options.step2_interval_s);
  const size_t stride = out.interval.poses_per_interval;
  // At most kMaxChains interleaved chains: their rows share the IMU samples, so more chains add
  // little independent information while each one costs a full pass of preintegration over the
  // IMU (1 h at 1 kHz with 13-pose rows: 7.5 s of step 2 with all 13 chains).
  constexpr size_t kMaxChains = 4;
  const size_t chains = std::min(stride, kMaxChains);
  options.step2_overlap = static_cast<int>(chains);
  log::info("step 2: rows over " + std::to_string(stride) + " pose step(s) (" + std::to_string(out.interval.length_s) +
            " s, " + (out.interval.configured ? "configured" : "chosen from the data") + ")");
  IntervalSet strided = stride > 1 ? build_intervals(imu, poses, lin, options, true, stride, chains) : IntervalSet{};
  IntervalSet& set = stride > 1 ? strided : consecutive;
  IntervalSet& rot = consecutive;
  // Consecutive rows are iv1 itself (no longer needed on its own past the choice).
  std::vector<TranslationInterval> iv = stride > 1 ? make_translation_intervals(set, poses, options) : std::move(iv1);
  lap("translation intervals");
  if (iv.size() < 20) throw CalibrationError("too few camera intervals for step 2");
  out.intervals_step2 = iv.size();
  x0.gravity_world_mps2 = G * g_start.normalized();
  out.initial = x0;
  if (options.free_scale) iv = make_translation_intervals(set, poses, options, x0.scale);

  // Parameter storage. Velocities per pose that appears in an interval.
  double q[4] = {lin.q_imu_cam.x(), lin.q_imu_cam.y(), lin.q_imu_cam.z(), lin.q_imu_cam.w()};
  double bg[3] = {lin.gyro_bias_radps.x(), lin.gyro_bias_radps.y(), lin.gyro_bias_radps.z()};
  double off[1] = {lin.time_offset_s};
  Vector3d u = x0.gravity_world_mps2 / G;
  double log_scale[1] = {std::log(x0.scale)};
  Vector3d p_bc = x0.p_imu_cam_m;
  Vector3d ba = x0.accel_bias_mps2;
  std::vector<Vector3d> v(poses.size(), Vector3d::Zero());
  auto init_velocities = [&]() {
    // Central differences of the IMU positions p_bk = s P_k - R_k p_imu_cam (one-sided at the
    // ends): independent of the accelerometer, so the "before" residuals mean something.
    const Matrix3d R_imu_cam = Quaterniond(q[3], q[0], q[1], q[2]).toRotationMatrix();
    const double s = std::exp(log_scale[0]);
    auto p_b = [&](size_t k) {
      return Vector3d(s * poses[k].p_world_cam - poses[k].q_world_cam.toRotationMatrix() * R_imu_cam.transpose() * p_bc);
    };
    for (size_t k = 0; k < poses.size(); ++k) {
      const size_t a = k == 0 ? 0 : k - 1, b = k + 1 < poses.size() ? k + 1 : k;
      const double dt = 1e-9 * static_cast<double>(poses[b].t_ns - poses[a].t_ns);
      if (dt > 0) v[k] = (p_b(b) - p_b(a)) / dt;
    }
  };
  lap("linear initialisation");
  init_velocities();

  // rv, rp: metric residuals for statistics; rc (optional): the residuals the cost whitens.
  auto residual_vectors = [&](std::vector<Vector3d>& rv, std::vector<Vector3d>& rp,
                              std::vector<Eigen::Matrix<double, 6, 1>>* rc = nullptr) {
    rv.resize(iv.size());
    rp.resize(iv.size());
    if (rc) rc->resize(iv.size());
    TranslationState s0;
    s0.q_imu_cam = Quaterniond(q[3], q[0], q[1], q[2]);
    s0.gyro_bias_radps = Vector3d(bg[0], bg[1], bg[2]);
    s0.gravity_unit = u;
    s0.log_scale = log_scale[0];
    s0.p_imu_cam_m = p_bc;
    s0.accel_bias_mps2 = ba;
    parallel_chunks(iv.size(), useful_threads(options.num_threads, iv.size()), [&](size_t, size_t begin, size_t end) {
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
  };
  std::vector<Vector3d> rv0, rp0;
  residual_vectors(rv0, rp0);
  out.velocity_residuals.unit = "mps";
  out.position_residuals.unit = "m";
  out.velocity_residuals.before = norm_statistics(rv0);
  out.position_residuals.before = norm_statistics(rp0);
  out.velocity_residuals.rms_axis_before = axis_rms(rv0);
  out.position_residuals.rms_axis_before = axis_rms(rp0);

  RightQuaternionManifold q_manifold;
  ceres::SphereManifold<3> sphere;
  const bool joint = options.joint_refinement;
  Step2Blocks blocks{q, bg, u.data(), log_scale, p_bc.data(), ba.data()};
  // The first round runs without the robust loss: plain least squares converges in a few
  // Gauss-Newton steps even along weakly determined directions, where Huber's reweighting
  // (IRLS) crawls; later rounds start from there with the robust loss.
  bool robust = false;
  // Builds the reduced problem over the globals (velocities eliminated by the callback).
  // Two compressed blocks (compressed_cost.hpp): the translation intervals (velocities solved
  // out by the elimination) and, for the joint refinement, the rotation intervals.
  struct Reduced {
    CostStorage costs;  // outlives the problem; holds the losses the sums apply
    std::unique_ptr<VelocityElimination> elimination;
    std::unique_ptr<RotationNormalEquations> rotation;
    std::unique_ptr<EvaluationCallbacks> callbacks;
    std::unique_ptr<ceres::Problem> problem;
  };
  auto build_problem = [&](const std::vector<TranslationInterval>& intervals, std::vector<Vector3d>* velocities) {
    auto r = std::make_unique<Reduced>();
    ceres::LossFunction* loss = r->costs.keep(robust ? make_loss(options, 6) : nullptr);
    r->elimination = std::make_unique<VelocityElimination>(intervals, set.pose_i, set.pose_j, blocks, velocities, loss,
                                                           options.num_threads);
    std::vector<ceres::EvaluationCallback*> callbacks = {r->elimination.get()};
    if (joint) {
      r->rotation = std::make_unique<RotationNormalEquations>(rot.rotation, q, bg, off,
                                                              r->costs.keep(robust ? make_loss(options, 3) : nullptr),
                                                              options.num_threads);
      callbacks.push_back(r->rotation.get());
    }
    r->callbacks = std::make_unique<EvaluationCallbacks>(callbacks);
    r->problem = std::make_unique<ceres::Problem>(CostStorage::problem_options(r->callbacks.get()));
    ceres::Problem& problem = *r->problem;
    problem.AddResidualBlock(r->costs.make<CompressedCost<kGlobalDim>>(&r->elimination->normal_equations(),
                                                                      std::vector<int>{4, 3, 3, 1, 3, 3}),
                             nullptr, q, bg, u.data(), log_scale, p_bc.data(), ba.data());
    if (joint) add_rotation_block(problem, r->costs, *r->rotation, q, bg, off, &q_manifold, options);
    problem.SetManifold(q, &q_manifold);
    problem.SetManifold(u.data(), &sphere);
    if (!joint || options.fix_rotation) problem.SetParameterBlockConstant(q);
    if (!joint || options.fix_gyro_bias) problem.SetParameterBlockConstant(bg);
    if (!options.free_scale) problem.SetParameterBlockConstant(log_scale);
    if (options.fix_translation) problem.SetParameterBlockConstant(p_bc.data());
    if (options.fix_accel_bias) problem.SetParameterBlockConstant(ba.data());
    if (options.fix_gravity) problem.SetParameterBlockConstant(u.data());
    HoldBlocks hb;
    hb.p_imu_cam = p_bc.data();
    hb.accel_bias = ba.data();
    add_hold_prior(problem, r->costs, options.hold, hb);  // rotation/bias/offset holds come with the rotation costs
    return r;
  };

  const int rounds = std::max(1, options.max_relinearisations);
  for (int round = 0; round < rounds; ++round) {
    robust = round > 0;
    const std::unique_ptr<Reduced> reduced = build_problem(iv, &v);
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
    ceres::Solver::Summary summary;
    ceres::Solve(so, reduced->problem.get(), &summary);
    log::debug(summary.FullReport());
    out.summary.iterations += static_cast<int>(summary.iterations.size());
    out.summary.termination = ceres::TerminationTypeToString(summary.termination_type);
    out.summary.converged = summary.termination_type == ceres::CONVERGENCE;
    out.summary.relinearisations = round + 1;
    Step1State x;
    x.q_imu_cam = Quaterniond(q[3], q[0], q[1], q[2]).normalized();
    x.gyro_bias_radps = Vector3d(bg[0], bg[1], bg[2]);
    x.time_offset_s = off[0];
    const bool moved = std::abs(x.time_offset_s - lin.time_offset_s) > 2e-5 ||
                       (x.gyro_bias_radps - lin.gyro_bias_radps).norm() > 1e-4;
    bool rescaled = false;
    if (options.estimate_noise_scale && round < 2) {
      std::vector<Vector3d> rv, rp;
      std::vector<Eigen::Matrix<double, 6, 1>> rc;
      residual_vectors(rv, rp, &rc);
      std::vector<double> sq;
      // Without the overlap's weight division: the variance component is the rows' own scatter.
      for (size_t k = 0; k < iv.size(); ++k) sq.push_back((iv[k].sqrt_information * rc[k]).squaredNorm() * static_cast<double>(chains));
      const double f = std::sqrt(robust_variance_factor(sq, 6));
      options.translation_sigma_scale = std::clamp(options.translation_sigma_scale * f, 1e-3, 1e3);
      rescaled = std::abs(f - 1.0) > 0.05;
    }
    log::debug("step 2 round " + std::to_string(round) + (robust ? " (robust)" : " (least squares)") +
               ": cost " + std::to_string(summary.final_cost) + ", p_imu_cam_mm [" + std::to_string(1e3 * p_bc.x()) +
               " " + std::to_string(1e3 * p_bc.y()) + " " + std::to_string(1e3 * p_bc.z()) + "], time_offset_us " +
               std::to_string(1e6 * x.time_offset_s) + ", rotation change from step 1 deg " +
               std::to_string(lie::log(step1.state.q_imu_cam.toRotationMatrix().transpose() * x.q_imu_cam.toRotationMatrix()).norm() * 180.0 / kPi));
    lin = x;
    if (!moved && !rescaled && round > 0) break;
    // Re-preintegrate at the new offset and bias (only when they moved); re-weight at the new
    // variance component and scale. Velocities, gravity and translation carry over.
    if (moved) {
      consecutive = build_intervals(imu, poses, lin, options, true);
      if (stride > 1) strided = build_intervals(imu, poses, lin, options, true, stride, chains);
    }
    iv = make_translation_intervals(set, poses, options, std::exp(log_scale[0]));
  }

  robust = true;  // information and statistics at the robust solution
  out.step1 = lin;
  out.translation_sigma_scale = options.translation_sigma_scale;
  out.rotation_sigma_scale = options.rotation_sigma_scale;
  out.state.p_imu_cam_m = p_bc;
  out.state.gravity_world_mps2 = G * u.normalized();
  out.state.accel_bias_mps2 = ba;
  out.state.scale = std::exp(log_scale[0]);

  // Information at the solution (global blocks; the velocities are eliminated exactly, so the
  // reduced J^T J is the marginal information), on the measured data and on the IMU-predicted
  // data (observability).
  std::vector<GlobalBlock> global;
  if (joint) global = step1_global_blocks(q, bg, off, options);
  if (!options.fix_translation) global.push_back({p_bc.data(), {"translation_m.x", "translation_m.y", "translation_m.z"}});
  if (!options.fix_gravity) global.push_back({u.data(), {"gravity.tangent_a", "gravity.tangent_b"}});
  if (options.free_scale) global.push_back({log_scale, {"log_scale"}});
  if (!options.fix_accel_bias) global.push_back({ba.data(), {"accel_bias_mps2.x", "accel_bias_mps2.y", "accel_bias_mps2.z"}});
  // How the residuals' correlation in time inflates each sigma (residual_correlation.hpp): the
  // rotation rows' scores for rotation, gyro bias and offset; the translation rows' (reduced,
  // along one of the interleaved chains: their overlap is already in the 1 / m weight) for the
  // lever arm, gravity, scale and accelerometer bias.
  ScoreSeries translation_scores;
  translation_scores.names = {"rotation.x", "rotation.y", "rotation.z", "gyro_bias.x", "gyro_bias.y", "gyro_bias.z",
                              "gravity.u_x", "gravity.u_y", "gravity.u_z", "log_scale", "translation_m.x",
                              "translation_m.y", "translation_m.z", "accel_bias_mps2.x", "accel_bias_mps2.y",
                              "accel_bias_mps2.z"};
  auto information_of = [&](const std::vector<TranslationInterval>& intervals, std::vector<Vector3d> velocities,
                            ScoreSeries* scores) {
    const std::unique_ptr<Reduced> reduced = build_problem(intervals, &velocities);
    Information info = information_at_solution(*reduced->problem, global);
    info.num_parameters += reduced->elimination->num_velocity_parameters();
    if (scores)  // the evaluation above left the reduced residuals and Jacobians in the elimination
      for (size_t k = 0; k < intervals.size(); ++k)
        if ((set.pose_i[k] - set.pose_i.front()) % stride == 0)
          scores->add(reduced->elimination->jacobian(k), reduced->elimination->residual(k),
                      options.loss_scale * std::sqrt(2.0) / std::sqrt(static_cast<double>(chains)));
    return info;
  };
  lap("solves");
  out.information = information_of(iv, v, &translation_scores);
  {
    // Rotation and gyro bias come from the rotation rows below: their translation-row taus are not computed.
    const std::vector<std::string> own = {"translation_m.x", "translation_m.y", "translation_m.z", "accel_bias_mps2.x",
                                          "accel_bias_mps2.y", "accel_bias_mps2.z", "log_scale",
                                          "gravity.u_x", "gravity.u_y", "gravity.u_z"};
    const std::map<std::string, double> t = translation_scores.correlation_times(own);
    for (size_t k = 0; k < 7; ++k) out.correlation_time[own[k]] = t.at(own[k]);
    out.correlation_time["gravity"] = std::max({t.at("gravity.u_x"), t.at("gravity.u_y"), t.at("gravity.u_z")});
    if (joint)
      for (const auto& [name, tau] : rotation_score_correlation_times(rot.rotation, lin, options.loss_scale))
        out.correlation_time[name] = tau;
  }
  lap("information");
  {
    // The predicted rotations stand in for the measured ones while the problem is built (swapped
    // back after: no copy of the whole interval set).
    std::vector<RotationInterval> rotation = predicted_rotation_intervals(rot, lin);
    const std::vector<TranslationInterval> predicted_iv = predicted_translation_intervals(set, iv, lin);
    std::swap(rot.rotation, rotation);
    out.predicted_information = information_of(predicted_iv, v, nullptr);
    std::swap(rot.rotation, rotation);
  }

  std::vector<Vector3d> rv, rp;
  std::vector<Eigen::Matrix<double, 6, 1>> rc;
  residual_vectors(rv, rp, &rc);
  out.velocity_residuals.after = norm_statistics(rv);
  out.position_residuals.after = norm_statistics(rp);
  out.velocity_residuals.rms_axis_after = axis_rms(rv);
  out.position_residuals.rms_axis_after = axis_rms(rp);
  for (size_t k = 0; k < iv.size(); ++k)
    if ((iv[k].sqrt_information * rc[k]).norm() > options.loss_scale * std::sqrt(2.0)) ++out.position_residuals.outliers;
  out.velocity_residuals.outliers = out.position_residuals.outliers;
  out.interval_pose_i = set.pose_i;
  out.velocity_residuals_per_interval = rv;
  out.position_residuals_per_interval = rp;
  lap("predicted information and residual statistics");
  out.intervals = std::move(rot);
  out.summary.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  return out;
}

}  // namespace camimu
