// solve_step1 (step1.hpp) as named stages over one working state:
//   start     closed-form rotation, linear gyro bias and the offset scan's start
//   round     one solve, the variance component, re-preintegration at the solution
//   finalise  correlation times and information (measured and IMU-predicted) at the solution
#include <ceres/ceres.h>
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <string>
#include <utility>

#include "camimu/calib/offset_scan.hpp"
#include "camimu/calib/predicted_intervals.hpp"
#include "camimu/calib/right_quaternion_manifold.hpp"
#include "camimu/calib/step1.hpp"
#include "camimu/calib/step1_problem.hpp"
#include "camimu/core/errors.hpp"
#include "camimu/core/log.hpp"
#include "camimu/core/units.hpp"

namespace camimu {

using Eigen::Quaterniond;
using Eigen::Vector3d;

namespace {

// Everything the stages share. The Ceres problems hold pointers into q, bg, off and the manifold,
// so a Step1Solve is built in place and never copied or moved.
struct Step1Solve {
  Step1Solve(const std::vector<ImuSample>& imu_, const std::vector<StampedPose>& poses_,
             const SolverOptions& configured, bool initialises_step2_)
      : imu(imu_), poses(poses_), options(configured), initialises_step2(initialises_step2_) {}
  Step1Solve(const Step1Solve&) = delete;
  Step1Solve& operator=(const Step1Solve&) = delete;

  const std::vector<ImuSample>& imu;
  const std::vector<StampedPose>& poses;
  SolverOptions options;  // configured; its rotation_sigma_scale is re-estimated by the rounds
  bool initialises_step2;
  Step1State lin;  // the intervals' linearisation point
  Step1State x;    // the current estimate
  // Parameter blocks: q as x, y, z, w.
  double q[4] = {0, 0, 0, 1}, bg[3] = {0, 0, 0}, off[1] = {0}, drift[1] = {0};
  RightQuaternionManifold manifold;
};

// Rotation-mode intervals at s.lin; `where` completes the error message when too few overlap.
IntervalSet build_enough_intervals(const Step1Solve& s, const std::string& where) {
  IntervalSet set = build_intervals(s.imu, s.poses, s.lin, s.options, false);
  if (set.rotation.size() < 10)
    throw CalibrationError("only " + std::to_string(set.rotation.size()) + " camera intervals overlap the IMU data" +
                           where + "; need at least 10");
  return set;
}

// The configured rotation, or the closed-form one (initial_rotation, Kabsch) when it is
// determined: at least 3 windows rotating more than min_rotation_init_deg.
void choose_initial_rotation(Step1Solve& s, Step1Result& out) {
  out.rotation_init = initial_rotation(out.intervals, s.poses, s.options);
  if (s.options.initial_q_imu_cam) {
    s.lin.q_imu_cam = s.options.initial_q_imu_cam->normalized();
  } else {
    if (out.rotation_init.windows_used < 3)
      throw CalibrationError("the camera barely rotates (" + std::to_string(out.rotation_init.windows_used) +
                             " windows rotate more than " + std::to_string(s.options.min_rotation_init_deg) +
                             " deg): R_imu_cam cannot be determined; record motion that rotates about all axes");
    if (out.rotation_init.axis_conditioning < 1e-3)
      out.warnings.push_back("almost all rotation is about one axis: R_imu_cam is weakly determined");
    s.lin.q_imu_cam = out.rotation_init.q_imu_cam;
  }
}

// The offset's start: the minimum of the robust step-1 cost over a scan around the coarse
// offset (offset_scan.hpp), or with an estimated drift that the scan's runs determine, their
// line's offset and drift. Moved by more than an IMU period (or seeded), the intervals are rebuilt
// there and the linear bias recomputed.
void start_offset_from_scan(Step1Solve& s, Step1Result& out) {
  const SolverOptions& options = s.options;
  const int64_t imu_period_ns = median_imu_period_ns(s.imu);
  const OffsetScanOptions so = offset_scan_options(options, 1e-9 * static_cast<double>(imu_period_ns));
  out.offset_scan = scan_time_offset(s.imu, s.poses, out.intervals.pose_i, out.intervals.pose_j, s.x.q_imu_cam,
                                     s.x.gyro_bias_radps, s.lin.time_offset_s, so);
  const OffsetScan& scan = out.offset_scan;
  const bool seeded = scan.drift_seeded;  // only when the drift is estimated (offset_scan_options)
  const double start_s = seeded ? scan.seeded_time_offset_s : scan.time_offset_s;
  const double moved_s = start_s - s.lin.time_offset_s;
  log::info("step 1: offset scan over +-" + std::to_string(scan.half_width_s) + " s: start " + std::to_string(start_s) +
            " s (coarse " + std::to_string(s.lin.time_offset_s) + " s)" +
            (seeded ? ", drift " + fmt::format("{:.6g}", scan.drift_seed_ppm) + " +- " +
                          fmt::format("{:.3g}", scan.drift_seed_sigma_ppm) + " ppm over the scan's runs"
                    : std::string()));
  if (seeded) s.lin.clock_drift_ppm = scan.drift_seed_ppm;
  if (seeded || std::abs(moved_s) * 1e9 > static_cast<double>(imu_period_ns)) {
    s.lin.time_offset_s = start_s;
    out.intervals = build_enough_intervals(s, " at the scanned offset");
    s.x = s.lin;
    if (!options.initial_gyro_bias_radps && !options.fix_gyro_bias)
      s.x.gyro_bias_radps = initial_gyro_bias(out.intervals, s.lin.q_imu_cam);
  } else {
    s.x.time_offset_s = start_s;
  }
}

// start: closed-form rotation, then the linear gyro bias at that rotation, then the offset scan
// (unless the offset is given or fixed); out.initial and the parameter blocks hold the result.
void start_step1(Step1Solve& s, double initial_time_offset_s, Step1Result& out) {
  s.lin.time_offset_s = s.options.initial_time_offset_s.value_or(initial_time_offset_s);
  s.lin.clock_drift_ppm = s.options.initial_clock_drift_ppm;
  s.lin.gyro_bias_radps = s.options.initial_gyro_bias_radps.value_or(Vector3d::Zero());
  // The rotation-mode intervals do not depend on R_imu_cam: built once, they serve the
  // closed-form rotation, the linear gyro bias and the first solve.
  out.intervals = build_enough_intervals(s, "");
  choose_initial_rotation(s, out);
  set_gyro_rates(out.intervals, s.lin.q_imu_cam);
  // The linear bias starts the solve; the intervals stay linearised where they were built (the
  // residual carries the bias through its first-order term) until the end of the first round
  // re-preintegrates at the solution.
  s.x = s.lin;
  if (!s.options.initial_gyro_bias_radps && !s.options.fix_gyro_bias)
    s.x.gyro_bias_radps = initial_gyro_bias(out.intervals, s.lin.q_imu_cam);
  if (!s.options.initial_time_offset_s && !s.options.fix_time_offset) start_offset_from_scan(s, out);
  out.initial = s.x;
  const Step1State& x = s.x;
  s.q[0] = x.q_imu_cam.x(), s.q[1] = x.q_imu_cam.y(), s.q[2] = x.q_imu_cam.z(), s.q[3] = x.q_imu_cam.w();
  s.bg[0] = x.gyro_bias_radps.x(), s.bg[1] = x.gyro_bias_radps.y(), s.bg[2] = x.gyro_bias_radps.z();
  s.off[0] = x.time_offset_s;
  s.drift[0] = x.clock_drift_ppm;
}

ceres::Solver::Options step1_ceres_options(const SolverOptions& options, bool initialises_step2) {
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  // Under a joint step 2 this solve only initialises it: 25 iterations per round (hand-held
  // data converges in 1-9: EuRoC, the full preset), so directions only the accelerometer
  // determines (R_imu_cam about a yaw-only axis) no longer wander for 101 iterations a round.
  so.max_num_iterations = initialises_step2 ? std::min(options.max_iterations, 25) : options.max_iterations;
  so.num_threads = 1;  // reproducible (see SolverOptions::num_threads)
  // Relative cost change 1e-6 (the Ceres default): measured on EuRoC, tighter tolerances move
  // no parameter by more than a few percent of its sigma but cost 50+ IRLS iterations.
  so.function_tolerance = 1e-6;
  so.gradient_tolerance = 1e-10;
  so.parameter_tolerance = 1e-9;
  return so;
}

// Variance component: f = sqrt(robust_variance_factor) of the whitened residuals at s.x;
// rotation_sigma_scale <- clamp(rotation_sigma_scale f, 1e-3, 1e3). True when f moved by > 5 %.
bool rescale_rotation_weights(Step1Solve& s, const IntervalSet& intervals) {
  const Step1State& x = s.x;
  std::vector<double> sq;
  sq.reserve(intervals.rotation.size());
  for (const RotationInterval& m : intervals.rotation)
    sq.push_back(
        (m.sqrt_information * rotation_residual(m, x.q_imu_cam, x.gyro_bias_radps, x.time_offset_s, x.clock_drift_ppm))
            .squaredNorm());
  const double f = std::sqrt(robust_variance_factor(sq, 3));
  s.options.rotation_sigma_scale = std::clamp(s.options.rotation_sigma_scale * f, 1e-3, 1e3);
  return std::abs(f - 1.0) > 0.05;
}

// round: one solve over out.intervals, then re-linearisation at the solution; true once done
// (the increments are inside the linear range and nothing was re-weighted, or the last round).
bool solve_step1_round(Step1Solve& s, int round, Step1Result& out) {
  const SolverOptions& options = s.options;
  const std::unique_ptr<RotationProblem> problem =
      make_rotation_problem(out.intervals.rotation, s.q, s.bg, s.off, s.drift, &s.manifold, options);
  const ceres::Solver::Options so = step1_ceres_options(options, s.initialises_step2);
  ceres::Solver::Summary summary;
  ceres::Solve(so, problem->problem.get(), &summary);
  log::debug(summary.BriefReport());
  out.summary.iterations += static_cast<int>(summary.iterations.size());
  out.summary.termination = ceres::TerminationTypeToString(summary.termination_type);
  out.summary.converged = summary.termination_type == ceres::CONVERGENCE;
  out.summary.final_cost = summary.final_cost;
  Step1State& x = s.x;
  x.q_imu_cam = Quaterniond(s.q[3], s.q[0], s.q[1], s.q[2]).normalized();
  x.gyro_bias_radps = Vector3d(s.bg[0], s.bg[1], s.bg[2]);
  x.time_offset_s = s.off[0];
  x.clock_drift_ppm = s.drift[0];
  // A drift step moves the offset most at the ends of the span: judged there like the offset.
  const double d_off = std::abs(x.time_offset_s - s.lin.time_offset_s) +
                       1e-6 * std::abs(x.clock_drift_ppm - s.lin.clock_drift_ppm) * max_abs_tau_s(out.intervals);
  const double d_bg = (x.gyro_bias_radps - s.lin.gyro_bias_radps).norm();
  // Re-preintegrate at the new point; stop once the increments are inside the linear range:
  // the first-order offset model errs by ~1/2 |dw/dt| d^2 (5e-9 rad for 20 us at 20 rad/s^2),
  // and a 1e-4 rad/s bias step is handled by the exact Exp(J db) form to ~1e-8 rad.
  // Variance component: rescale the rotation weights to the residual scatter (first rounds).
  const bool rescaled = options.estimate_noise_scale && round < 2 && rescale_rotation_weights(s, out.intervals);
  s.lin = x;
  out.summary.relinearisations = round + 1;
  const bool done = (d_off < 2e-5 && d_bg < 1e-4 && !rescaled) || round == options.max_relinearisations;
  // The last rebuild serves only step 1's own information and residuals: a joint step 2
  // (initialises_step2) preintegrates its own intervals at this solution, and step 1's
  // information (for the self-consistency check) is evaluated on the last intervals, whose
  // linearisation is within the first-order range (the thresholds above).
  if (!done || !s.initialises_step2) out.intervals = build_intervals(s.imu, s.poses, s.lin, options, false);
  return done;
}

// The information of the rotation problem over `intervals` at the parameter blocks.
Information step1_information(Step1Solve& s, const IntervalSet& intervals) {
  const std::unique_ptr<RotationProblem> problem =
      make_rotation_problem(intervals.rotation, s.q, s.bg, s.off, s.drift, &s.manifold, s.options);
  return information_at_solution(*problem->problem, step1_global_blocks(s.q, s.bg, s.off, s.drift, s.options));
}

// finalise: state, variance component, correlation times and information (measured and
// IMU-predicted) at the solution.
void finalise_step1(Step1Solve& s, Step1Result& out) {
  out.state = s.x;
  out.rotation_sigma_scale = s.options.rotation_sigma_scale;
  // How the residuals' correlation in time inflates each sigma (residual_correlation.hpp).
  out.correlation_time = rotation_score_correlation_times(out.intervals.rotation, s.x, s.options.loss_scale,
                                                          s.options.estimate_clock_drift);
  out.information = step1_information(s, out.intervals);
  // The predicted rotations stand in for the measured ones (swapped back after: no copy of the
  // whole interval set).
  std::vector<RotationInterval> rotation = predicted_rotation_intervals(out.intervals, s.x);
  std::swap(out.intervals.rotation, rotation);
  out.predicted_information = step1_information(s, out.intervals);
  std::swap(out.intervals.rotation, rotation);
}

}  // namespace

Step1Result solve_step1(const std::vector<ImuSample>& imu, const std::vector<StampedPose>& poses,
                        double initial_time_offset_s, const SolverOptions& configured, bool initialises_step2,
                        const Step1GiveUp& give_up) {
  const auto t_start = std::chrono::steady_clock::now();
  Step1Result out;
  Step1Solve s(imu, poses, configured, initialises_step2);
  start_step1(s, initial_time_offset_s, out);
  for (int round = 0; round <= s.options.max_relinearisations; ++round) {
    const bool done = solve_step1_round(s, round, out);
    if (round == 0 && give_up && give_up(s.x, out.intervals)) {
      out.gave_up = true;
      break;
    }
    if (done) break;
  }
  finalise_step1(s, out);
  out.summary.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  return out;
}

}  // namespace camimu
