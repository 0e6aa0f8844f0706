// A 1-D scan of the robust step-1 cost over the time offset, so the local solve starts in the
// global robust minimum's basin and not in whichever basin the coarse rate-norm correlation
// (which pose glitches can pull by a camera period) happened to pick.
//
// For an offset d and camera interval k (poses i -> j), with R = R_imu_cam and b_g fixed at the
// closed-form / linear initial values:
//   r_k(d) = Log(dR_k(d)^T R C_k R^T),   C_k = R_world_cam_i^T R_world_cam_j,
// dR_k(d) = Gamma(t_i + d)^T Gamma(t_j + d), Gamma the gyro orientation integrated once over the
// whole IMU stream (bias removed, constant rate within each sample step), so each evaluation is
// O(1). The cost is the robust step-1 cost
//   F(d) = sum_k rho(|r_k(d)|^2 / s_k^2),  s_k^2 = 2 sigma_c^2 + sigma_g^2 dt_k   (per axis),
// rho Huber at options.loss_scale, sigma_c the camera rotation noise per axis, sigma_g the gyro
// noise density. Intervals crossing an IMU gap are skipped; at most kMaxScanIntervals intervals,
// evenly spread, enter (the scan only has to find the basin).
// Grid: +-half_width around the start, where half_width = 3 camera periods (median pose step)
// but at least 3 IMU periods and the coarse correlation peak's half width (a broad peak, from
// smooth motion or high-rate poses, places the coarse offset less well than a pose period), and at
// most the alignment's search window; a coarse pass at
// max(IMU period / 2, half_width / 30), then the IMU half period over +-2 coarse steps around the
// coarse minimum, then a parabola through the fine minimum and its neighbours.
// A drift seed (options.seed_drift): the coarse pass also scores kDriftSeedSegments consecutive
// runs of the intervals on their own. Each run's minimum (bracketed, refined by a parabola) is
// the offset at its mean stamp tau (from options.time_reference_ns), and a line through them,
// d(tau) = d0 + kappa tau, gives the drift kappa when it is beyond 3 sigma of the line's scatter
// and moves the offset by more than a coarse step across the runs (below that the runs'
// minima cannot resolve it). Only the solve's start: step 1 converges to the same minimum from
// it, in fewer rounds (the simulated hour with 50 ppm: 8 iterations over 3 rounds from 0, 3 over
// 2 from the seed, as without a drift).
#pragma once
#include <vector>

#include <Eigen/Geometry>

#include "camimu/calib/solver_options.hpp"
#include "camimu/core/types.hpp"

namespace camimu {

struct OffsetScanOptions {
  double imu_period_s = 0.0;      // the median IMU sample step (required; no scan without it)
  double half_width_s = 0.0;      // 0: 3 median pose steps (at least 3 IMU periods)
  double max_half_width_s = 1.0;  // the alignment's search window
  double min_half_width_s = 0.0;  // the coarse correlation peak's half width (0: none)
  double camera_rotation_noise_rad = 1e-3;
  double gyro_noise_density_radps_sqrthz = 1.6968e-4;
  double loss_scale = 3.0;  // Huber threshold in sigma units
  double max_gap_periods = 5.0;
  int num_threads = 1;  // the grid points of a pass are scored on up to this many threads
  bool seed_drift = false;         // fit the drift seed (header)
  int64_t time_reference_ns = 0;   // the stamp tau is measured from (the poses' clock base)
};

struct OffsetScan {
  double time_offset_s = 0.0;  // minimum of F
  double half_width_s = 0.0, step_s = 0.0;
  size_t intervals = 0;  // intervals that entered the cost
  // At the fine minimum: F, its second difference over the fine step (per s^2; 0 when not
  // concave or at the grid's edge) and the intervals inside the IMU span there.
  double cost_at_minimum = 0.0, curvature_per_s2 = 0.0;
  size_t intervals_inside = 0;
  // The drift seed (header; 0 unless determined) and the offset its line gives at tau = 0, which
  // then replaces the minimum above as the start (a drifting offset smears the whole cost).
  bool drift_seeded = false;
  double drift_seed_ppm = 0.0, drift_seed_sigma_ppm = 0.0, seeded_time_offset_s = 0.0;
};

// The scan's weights and limits from the solver's options (noise, loss, gaps; the camera noise
// estimated from the trajectory when there is one) and the median IMU period.
OffsetScanOptions offset_scan_options(const SolverOptions& options, double imu_period_s);

// poses: already shifted by the clock base; pairs (pose_i[k], pose_j[k]) are the camera intervals.
OffsetScan scan_time_offset(const std::vector<ImuSample>& imu, const std::vector<StampedPose>& poses,
                            const std::vector<size_t>& pose_i, const std::vector<size_t>& pose_j,
                            const Eigen::Quaterniond& q_imu_cam, const Eigen::Vector3d& gyro_bias_radps,
                            double start_offset_s, const OffsetScanOptions& options);

}  // namespace camimu
