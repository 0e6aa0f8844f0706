// The time offset along the recording: fitted over windows, then a line (a clock drift) and a
// test for a step (dropped frames, a clock reset) through them (issue 28; docs/time_alignment.md).
//
// Windows. The camera span is cut into N windows of L = min(25 s, span / 6) (MoCap2GT fits its
// piecewise offset over 20-30 s; at least 6 windows leave the step test 3 degrees of freedom).
// In each, the robust step-1 cost is scanned over the offset (calib/offset_scan.hpp; +-4 half IMU
// periods around the solution, moved on while the minimum is at the edge) with the
// rotation and gyro bias of the solution held, on the window's intervals only, giving the offset
// o_k at the window's middle camera stamp t_k. Its sigma comes from the scanned cost's curvature:
// with F the mean Huber cost of n whitened 3-vector residuals, F ~ F0 + 1/2 F'' (d - d0)^2, the
// summed cost n F has Fisher information n F'' / 2 per unit variance, and the variance factor
// v = F0 / 3 rescales it:  sigma_k^2 = 2 v / (n F'').
//
// Line. Weighted least squares o_k = o_ref + drift (t_k - t_ref), weights 1 / sigma_k^2, with
// t_ref the reference camera stamp; the drift's sigma is widened by sqrt(chi^2 / (N - 2)) when
// the windows scatter beyond their sigmas (SfM and VIO poses: their errors are correlated in time,
// which the per-window sigmas do not see), and its significance limit is then Student's t with
// N - 2 degrees of freedom at the two-sided level of 3 sigma (Cornish-Fisher; 6 windows: 6.0).
// The drift is significant only when it also is in each fit without one window (leave-one-out):
// a single window off the line (EuRoC MH_01's stereo VIO while it initialises: 8.7 ms in the first
// 26 s) made 58 +- 9 ppm otherwise.
//
// Step. For every split j the model o_k = o_ref + drift (t_k - t_ref) + s [k >= j] is fitted,
// the step between windows j - 1 and j, or inside window j (that window, a blend of the two
// levels, then left out of both models); each improvement is judged by the scale-free F statistic
//   F = (chi2_line - chi2_step) / (chi2_step / (M - 3))      (M windows in the fit)
// against the square of Student's t with M - 3 degrees of freedom at a two-sided level of
// 1e-3 / (2N - 3) (Bonferroni over the candidate steps), so per-window sigmas that are off by a
// common factor do not raise false alarms. The step with the largest F / critical is reported.
// A step needs two windows or more on each side: one window off the line (a VIO's first seconds
// while it initialises: EuRoC MH_01's stereo VIO, 8.7 ms) is not a step.
#pragma once
#include <vector>

#include <Eigen/Geometry>

#include "camimu/calib/offset_scan.hpp"
#include "camimu/core/types.hpp"

namespace camimu {

struct OffsetWindow {
  double t_s = 0.0;  // middle camera stamp of the window, seconds (the poses' clock)
  double offset_s = 0.0, sigma_s = 0.0;
  size_t intervals = 0;
};

struct OffsetLine {
  bool valid = false;    // at least 3 windows with a finite sigma
  double t_ref_s = 0.0;  // reference camera stamp, seconds
  double offset_at_ref_s = 0.0;
  double drift = 0.0, drift_sigma = 0.0;  // dimensionless (1e-6 = 1 ppm)
  double chi2 = 0.0;
  size_t dof = 0;
  bool widened = false;             // chi2 > dof: the sigma was widened by the windows' scatter
  double significance_limit = 3.0;  // |drift| / drift_sigma above it is significant
  bool significant = false;         // above the limit, and so in every fit without one window
  // The best single step, and whether the F test found it significant.
  bool step_found = false;
  double step_at_s = 0.0, step_s = 0.0, step_f = 0.0, step_f_critical = 0.0;
};

// Windows over the intervals (pose_i[k] -> pose_j[k]) at rotation q_imu_cam, gyro bias bg and
// the offset time_offset_s (t_imu = t_cam + time_offset_s on these poses' clock); each window's
// scan starts at time_offset_s + 1e-6 start_drift_ppm (t_middle - t_ref_s).
std::vector<OffsetWindow> fit_offset_windows(const std::vector<ImuSample>& imu, const std::vector<StampedPose>& poses,
                                             const std::vector<size_t>& pose_i, const std::vector<size_t>& pose_j,
                                             const Eigen::Quaterniond& q_imu_cam, const Eigen::Vector3d& bg,
                                             double time_offset_s, const OffsetScanOptions& options,
                                             double start_drift_ppm = 0.0, double t_ref_s = 0.0);

// Quantiles for the tests: two-sided standard normal (erfc(z / sqrt 2) = alpha), and Student's t
// from it to 1 / nu^2 (Cornish-Fisher; within 2 % for nu >= 3, 10 % at nu = 4 and 3 sigma).
double normal_quantile_two_sided(double alpha);
double t_quantile(double z, double nu);

// The line and the step test through the windows, referred to t_ref_s.
OffsetLine fit_offset_line(const std::vector<OffsetWindow>& windows, double t_ref_s);

}  // namespace camimu
