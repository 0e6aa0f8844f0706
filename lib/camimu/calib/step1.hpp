// Step 1: R_imu_cam, gyro bias, time offset and (when estimated) clock drift from the gyro and the
// camera orientations. Stages: closed-form rotation (SVD), linear gyro bias, the offset scan, then
// Ceres solves over all intervals' rotation residuals as one compressed block
// (rotation_normal_equations.hpp; RotationCost is the same residual per interval, for the tests),
// re-preintegrating whenever bias, offset or drift leave the linear range.
// No Ceres in this interface: the problem-building parts are in calib/step1_problem.hpp.
#pragma once
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "camimu/calib/information.hpp"
#include "camimu/calib/offset_scan.hpp"
#include "camimu/calib/rotation_residual.hpp"
#include "camimu/calib/solver_options.hpp"
#include "camimu/calib/step1_state.hpp"
#include "camimu/core/types.hpp"

namespace camimu {

struct RotationInit {
  Eigen::Quaterniond q_imu_cam = Eigen::Quaterniond::Identity();
  Eigen::Vector3d singular_values = Eigen::Vector3d::Zero();  // of sum phi_imu phi_cam^T
  size_t windows_used = 0;
  double axis_conditioning = 0.0;  // s2 / s1: near 0 when all rotation is about one axis
};

struct SolveSummary {
  int iterations = 0;
  int relinearisations = 0;
  bool converged = false;
  std::string termination;
  double time_s = 0.0;
  double final_cost = 0.0;
};

// Camera-interval data that every later stage reuses.
struct IntervalSet {
  std::vector<RotationInterval> rotation;
  std::vector<Preintegrated> preintegrated;  // parallel to rotation; empty in rotation-only sets (step 1)
  std::vector<size_t> pose_i, pose_j;  // indices into the pose vector
  size_t dropped_gap = 0;              // intervals crossing an IMU gap
  size_t dropped_span = 0;             // intervals outside the IMU span
};

int64_t median_imu_period_ns(const std::vector<ImuSample>& imu);

// Preintegrates the camera intervals i -> i + stride at the given linearisation point. Every pose
// starts one (stride interleaved chains, overlapping for stride > 1), or, with 0 < chains <
// stride, only the poses of `chains` evenly spread phases (i mod stride).
// The offset-coupling rates come from the gyro at lin.q_imu_cam (see set_gyro_rates).
IntervalSet build_intervals(const std::vector<ImuSample>& imu, const std::vector<StampedPose>& poses,
                            const Step1State& lin, const SolverOptions& options, bool with_accel_terms,
                            size_t stride = 1, size_t chains = 0);

// The rotation row of one preintegrated camera interval a -> b at the linearisation point (its
// offset coupling rates are set by set_gyro_rates).
RotationInterval rotation_row(const Preintegrated& pre, const StampedPose& a, const StampedPose& b,
                              const Step1State& lin, const SolverOptions& options);

// The largest |s - t_ref| over the intervals' ends (RotationInterval::tau_i_s, tau_j_s): how far
// from the reference stamp a drift moves the offset most.
double max_abs_tau_s(const IntervalSet& set);

// Which start phases (i mod stride) begin a row: all when chains is 0 or >= stride, else `chains`
// spread evenly (build_intervals, calib/composed_intervals.hpp).
std::vector<char> chain_phases(size_t stride, size_t chains);

// The camera angular rates at each interval's ends that couple the time offset into the rotation
// residual (RotationInterval::w_i_radps, w_j_radps), from the gyro: w = R_imu_cam^T omega_imu
// (bias-corrected at the linearisation), not from differences of the poses, whose noise shares
// the residual's own pose noise and biases the offset at high pose rates (TUM-VI, 120 Hz).
void set_gyro_rates(IntervalSet& set, const Eigen::Quaterniond& q_imu_cam);

// Closed-form R_imu_cam from windows of about options.init_window_s, their IMU rotations composed
// from the (rotation-mode) intervals; windows with a missing interval are skipped.
RotationInit initial_rotation(const IntervalSet& intervals, const std::vector<StampedPose>& poses,
                              const SolverOptions& options);

Eigen::Vector3d initial_gyro_bias(const IntervalSet& intervals, const Eigen::Quaterniond& q_imu_cam);

// The raw residual per interval at a state, in chunks on num_threads threads (the same for any count).
std::vector<Eigen::Vector3d> rotation_residuals(const IntervalSet& intervals, const Step1State& state,
                                               int num_threads = 1);

struct Step1Result {
  Step1State initial;  // after the closed-form init and linear bias
  Step1State state;    // solution
  RotationInit rotation_init;
  OffsetScan offset_scan;  // the start of the offset (half_width_s 0 when not scanned)
  IntervalSet intervals;   // at the final linearisation point (the previous one when initialising step 2)
  SolveSummary summary;
  Information information;            // rotation(3), gyro_bias(3), time_offset(1), estimated blocks only
  Information predicted_information;  // same blocks, IMU-predicted camera data (observability)
  double rotation_sigma_scale = 1.0;  // estimated variance component (see SolverOptions)
  // Per parameter name, how the residuals' correlation in time inflates its variance
  // (residual_correlation.hpp): sigma_i <- sigma_i sqrt(tau_i).
  std::map<std::string, double> correlation_time;
  std::vector<std::string> warnings;
  bool gave_up = false;  // solve_step1's give_up ended the solve after its first round
};

// Robust variance factor of whitened residuals with `dof` components each:
// median(|r|^2) / median(chi^2_dof), the median from the Wilson-Hilferty approximation.
double robust_variance_factor(const std::vector<double>& squared_norms, int dof);

// initialises_step2: a joint step 2 follows (at most 25 iterations per round, no rebuild of the
// intervals at the solution: step 2 preintegrates its own).
// give_up, when set, is asked once, at the first round's solution and intervals: true ends the
// solve there (Step1Result::gave_up; the caller refuses inputs that disagree that far, and the
// further rounds would cost several times a good run's step 1 on misread inputs).
using Step1GiveUp = std::function<bool(const Step1State& x, const IntervalSet& intervals)>;
Step1Result solve_step1(const std::vector<ImuSample>& imu, const std::vector<StampedPose>& poses,
                        double initial_time_offset_s, const SolverOptions& options, bool initialises_step2 = false,
                        const Step1GiveUp& give_up = nullptr);

// Score correlation times (residual_correlation.hpp) of the rotation rows at `x`, per parameter:
// rotation.x/y/z, gyro_bias.x/y/z, time_offset_s and, with_drift, clock_drift.
std::map<std::string, double> rotation_score_correlation_times(const std::vector<RotationInterval>& intervals,
                                                               const Step1State& x, double loss_scale, bool with_drift);

}  // namespace camimu
