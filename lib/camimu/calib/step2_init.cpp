// Step 2's init stage (step2_solve.hpp): linear initialisation, the rows' length, the parameter
// blocks and the starting velocities.
#include <algorithm>
#include <cmath>
#include <string>

#include "camimu/calib/composed_intervals.hpp"
#include "camimu/calib/step2_solve.hpp"
#include "camimu/core/errors.hpp"
#include "camimu/core/log.hpp"
#include "camimu/core/robust_stats.hpp"
#include "camimu/core/units.hpp"

namespace camimu {

using Eigen::Matrix3d;
using Eigen::Quaterniond;
using Eigen::Vector3d;

void Step2Clock::lap(const char* what) {
  const auto now = std::chrono::steady_clock::now();
  log::debug(std::string("step 2: ") + what + " " + std::to_string(std::chrono::duration<double>(now - last).count()) +
             " s");
  last = now;
}

double Step2Clock::total_s() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

Step2Solve::Step2Solve(const std::vector<ImuSample>& imu_, const std::vector<StampedPose>& poses_,
                       const Step1Result& step1_, const SolverOptions& configured)
    : imu(imu_), poses(poses_), step1(step1_), options(configured), lin(step1_.state) {
  options.rotation_sigma_scale = step1.rotation_sigma_scale;  // translation scale re-estimated in the rounds
  G = options.gravity_norm_mps2;
}

namespace {

double median_pose_step_s(const std::vector<StampedPose>& poses) {
  std::vector<double> steps;
  for (size_t k = 0; k + 1 < poses.size(); ++k)
    steps.push_back(1e-9 * static_cast<double>(poses[k + 1].t_ns - poses[k].t_ns));
  return median(steps);
}

// The linear start: |g| within 15 % of G and, with free scale, a positive scale.
bool plausible(const LinearInit& li, double G, bool free_scale) {
  return std::abs(li.gravity_norm_mps2 - G) <= 0.15 * G && (!free_scale || li.state.scale > 0);
}

// Linear initialisation, retried over longer windows while its |g| or scale is implausible:
// longer windows average the position noise down (SfM poses need 0.5-1 s). `tried` lists the
// windows and their |g| (and scale); out.linear_init_window_s is the last window tried.
// With free scale and no plausible window, the same rows are solved with |g| fixed to G
// (norm_constrained_least_squares.hpp), longest window first: the known gravity norm is the
// information the free solution lacked when position noise made its scale negative (noisy SfM
// poses), and the nonlinear solve fixes the norm anyway.
LinearInit linear_init_over_windows(const Step2Solve& s, const std::vector<TranslationInterval>& iv1,
                                    std::string& tried, Step2Result& out) {
  LinearInit init;
  std::vector<double> windows;
  for (const double window_s : {0.3, 1.0, 2.0}) {
    try {
      init = linear_init_step2(iv1, s.consecutive.pose_i, s.consecutive.pose_j, s.lin.q_imu_cam, s.options.free_scale,
                               window_s);
    } catch (const CalibrationError&) {
      if (window_s == 0.3) throw;  // too few triplets already at the shortest window
      break;
    }
    windows.push_back(window_s);
    tried += (tried.empty() ? "" : ", ") + std::to_string(window_s).substr(0, 3) + " s (|g| " +
             std::to_string(init.gravity_norm_mps2).substr(0, 5) +
             (s.options.free_scale ? ", scale " + std::to_string(init.state.scale) : "") + ")";
    out.linear_init_window_s = window_s;
    if (plausible(init, s.G, s.options.free_scale)) return init;
  }
  if (!s.options.free_scale) return init;
  const Vector3d hint = mean_specific_force_gravity(iv1, s.lin.q_imu_cam);
  for (auto w = windows.rbegin(); w != windows.rend(); ++w) {
    LinearInit fixed =
        linear_init_step2(iv1, s.consecutive.pose_i, s.consecutive.pose_j, s.lin.q_imu_cam, true, *w, s.G, hint);
    tried +=
        ", " + std::to_string(*w).substr(0, 3) + " s with |g| fixed (scale " + std::to_string(fixed.state.scale) + ")";
    if (fixed.state.scale > 0) {
      out.linear_init_window_s = *w;
      fixed.unconstrained_gravity_norm_mps2 = init.gravity_norm_mps2;
      log::info("step 2: linear initialisation with |g| fixed to " + std::to_string(s.G) + " m/s^2 over " +
                std::to_string(*w).substr(0, 3) + " s windows (tried " + tried + ")");
      return fixed;
    }
  }
  return init;
}

// The start state x0 (gravity not yet normalised) and the gravity to start from, g_start.
Step2State linear_start(const Step2Solve& s, const std::vector<TranslationInterval>& iv1, Vector3d& g_start,
                        Step2Result& out) {
  const SolverOptions& options = s.options;
  const double G = s.G;
  std::string tried;
  const LinearInit init = linear_init_over_windows(s, iv1, tried, out);
  if (out.linear_init_window_s > 0.3 && !init.gravity_norm_fixed && plausible(init, G, options.free_scale))
    log::info("step 2: linear initialisation plausible only over " + std::to_string(out.linear_init_window_s) +
              " s windows (tried " + tried + ")");
  out.gravity_norm_linear_init_mps2 =
      init.gravity_norm_fixed ? init.unconstrained_gravity_norm_mps2 : init.gravity_norm_mps2;
  out.linear_init_gravity_norm_fixed = init.gravity_norm_fixed;
  if (options.free_scale && init.state.scale <= 0)
    throw NegativeScaleError(
        "the linear initialisation found no positive trajectory scale over windows of 0.3, 1 and 2 s, free or with "
        "|g| fixed "
        "(tried " +
        tried +
        "): the trajectory does not accelerate enough against its noise to "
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
  g_start = linear_gravity_bad ? mean_specific_force_gravity(iv1, s.lin.q_imu_cam) : init.state.gravity_world_mps2;
  return x0;
}

// The pose rotation noise behind the interval choice: at most what step 1's residuals allow. Per
// axis, their robust variance is 2 sigma_c^2 plus the gyro's sigma_g^2 dt.
double pose_rotation_noise_rad(const Step1Result& step1, const SolverOptions& options) {
  double sigma_c = options.pose_rotation_noise_estimate_deg * kPi / 180.0;
  if (!step1.intervals.rotation.empty()) {
    std::vector<double> dts;
    for (const RotationInterval& m : step1.intervals.rotation) dts.push_back(m.dt_s);
    const double var = robust_axis_variance(rotation_residuals(step1.intervals, step1.state, options.num_threads));
    const double sg = options.imu_noise.gyro_noise_density_radps_sqrthz;
    sigma_c = std::min(sigma_c, std::sqrt(std::max(0.0, var - sg * sg * median(dts)) / 2.0));
  }
  return sigma_c;
}

// The rows' length from the data (step2_interval.hpp), then rows over that many poses: sets
// s.stride, s.chains, s.strided and s.iv (iv1 itself for consecutive rows).
void choose_rows(Step2Solve& s, std::vector<TranslationInterval>& iv1, double x0_scale, double pose_step_s,
                 Step2Result& out) {
  SolverOptions& options = s.options;
  const double sigma_c = pose_rotation_noise_rad(s.step1, options);
  out.pose_rotation_noise_rad = sigma_c;
  out.interval = choose_step2_interval(iv1, s.consecutive.pose_i, s.consecutive.pose_j, s.lin.q_imu_cam, x0_scale,
                                       options.free_scale, options.pose_position_noise_estimate, sigma_c, pose_step_s,
                                       options.step2_interval_s);
  s.clock.lap("translation intervals and the rows' length");
  s.stride = out.interval.poses_per_interval;
  const size_t stride = s.stride;
  s.chains = std::min(stride, kMaxStep2Chains);
  options.step2_overlap = static_cast<int>(s.chains);
  log::info("step 2: rows over " + std::to_string(stride) + " pose step(s) (" + std::to_string(out.interval.length_s) +
            " s, " + (out.interval.configured ? "configured" : "chosen from the data") + ")");
  // Composed rows split the IMU's sample steps at every pose stamp inside the row, a finer
  // midpoint discretisation than one pass over the row's samples. Where the pose steps hold at
  // least 4 IMU samples, at most one step in four is split, and the rows are composed: they cost
  // one composition per pose step instead of one step per sample (1 h at 1 kHz / 30 Hz, 33
  // samples per pose step: step 2 5.5 -> 2.8 s, estimates within 2e-5 sigma). Below that they are
  // integrated again: on 300 Hz poses over a 100 Hz IMU (a third of a sample per pose step) the
  // composed rows moved the lever arm by 0.17 sigma and a sigma by 11 %, at no gain in time;
  // TUM-VI's 120 Hz mocap over a 200 Hz IMU (1.7 samples) moved by 0.01 sigma.
  s.compose = pose_step_s >= 4.0 * 1e-9 * static_cast<double>(median_imu_period_ns(s.imu));
  s.strided = stride > 1 ? s.strided_rows() : IntervalSet{};
  s.clock.lap("strided rows");
  // Consecutive rows are iv1 itself (no longer needed on its own past the choice).
  s.iv = stride > 1 ? make_translation_intervals(s.set(), s.poses, options) : std::move(iv1);
}

}  // namespace

IntervalSet Step2Solve::strided_rows() const {
  return compose ? compose_rows(consecutive, poses, lin, options, stride, chains)
                 : build_intervals(imu, poses, lin, options, true, stride, chains);
}

namespace {

// Parameter storage from the linearisation point and x0; velocities zero.
void init_parameters(Step2Solve& s, const Step2State& x0) {
  const Step1State& lin = s.lin;
  s.q[0] = lin.q_imu_cam.x();
  s.q[1] = lin.q_imu_cam.y();
  s.q[2] = lin.q_imu_cam.z();
  s.q[3] = lin.q_imu_cam.w();
  s.bg[0] = lin.gyro_bias_radps.x();
  s.bg[1] = lin.gyro_bias_radps.y();
  s.bg[2] = lin.gyro_bias_radps.z();
  s.off[0] = lin.time_offset_s;
  s.drift[0] = lin.clock_drift_ppm;
  s.u = x0.gravity_world_mps2 / s.G;
  s.log_scale[0] = std::log(x0.scale);
  s.p_bc = x0.p_imu_cam_m;
  s.ba = x0.accel_bias_mps2;
  s.v.assign(s.poses.size(), Vector3d::Zero());
}

// Central differences of the IMU positions p_bk = s P_k - R_k p_imu_cam (one-sided at the ends):
// independent of the accelerometer, so the "before" residuals mean something.
void init_velocities(Step2Solve& st) {
  const std::vector<StampedPose>& poses = st.poses;
  const double* q = st.q;
  const Vector3d& p_bc = st.p_bc;
  const Matrix3d R_imu_cam = Quaterniond(q[3], q[0], q[1], q[2]).toRotationMatrix();
  const double s = std::exp(st.log_scale[0]);
  auto p_b = [&](size_t k) {
    return Vector3d(s * poses[k].p_world_cam - poses[k].q_world_cam.toRotationMatrix() * R_imu_cam.transpose() * p_bc);
  };
  for (size_t k = 0; k < poses.size(); ++k) {
    const size_t a = k == 0 ? 0 : k - 1, b = k + 1 < poses.size() ? k + 1 : k;
    const double dt = 1e-9 * static_cast<double>(poses[b].t_ns - poses[a].t_ns);
    if (dt > 0) st.v[k] = (p_b(b) - p_b(a)) / dt;
  }
}

}  // namespace

void init_step2(Step2Solve& s, Step2Result& out) {
  const double pose_step_s = median_pose_step_s(s.poses);
  s.consecutive = build_intervals(s.imu, s.poses, s.lin, s.options, true);
  s.clock.lap("preintegration");
  std::vector<TranslationInterval> iv1 = make_translation_intervals(s.consecutive, s.poses, s.options);
  if (iv1.size() < 20) throw CalibrationError("too few camera intervals for step 2");

  Vector3d g_start;
  Step2State x0 = linear_start(s, iv1, g_start, out);
  choose_rows(s, iv1, x0.scale, pose_step_s, out);
  s.clock.lap("the rows' translation intervals");
  if (s.iv.size() < 20) throw CalibrationError("too few camera intervals for step 2");
  out.intervals_step2 = s.iv.size();
  x0.gravity_world_mps2 = s.G * g_start.normalized();
  out.initial = x0;
  if (s.options.free_scale) s.iv = make_translation_intervals(s.set(), s.poses, s.options, x0.scale);

  init_parameters(s, x0);
  s.clock.lap("linear initialisation");
  init_velocities(s);

  step2_residual_vectors(s, out.velocity_residuals_before, out.position_residuals_before);
}

}  // namespace camimu
