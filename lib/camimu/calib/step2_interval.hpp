// Step 2's interval length, chosen from the data instead of the pose rate.
//
// Short intervals let the position noise of the two end poses, doubly differenced, swamp the
// accelerometer (TUM-VI's 120 Hz mocap: a 26-44 mm lever-arm bias; a 30 Hz phone: scale 10 %
// off); long ones let IMU noise, bias drift and correlated pose errors (VIO drift) grow. Which
// wins depends on noise that the trajectory's own statistics cannot fully show (fourth
// differences see white noise only, not drift), so the choice is made on the residuals of the
// model itself:
//  - for each candidate length m (pose steps; 1, 2, 3, 4, 6, 9, 13, ... while the windows last at
//    most 2 s and at least 30 triplets remain), the three-frame rows of non-overlapping windows of
//    m intervals (frame_triplets.hpp), lambda s + Phi p + beta g = gamma, are fitted by least
//    squares on their own (s fixed at s0 for metric trajectories; refitted once without the rows
//    beyond the chi^2_3 1e-6 quantile);
//  - their noise, whatever its source or correlation, is the fitted rows' robust per-axis
//    variance V(m) = mean_axis (1.4826 median|r_axis|)^2;
//  - the predicted covariance of [s,] p, g is V(m) (sum J^T J)^-1, J = [lambda,] Phi, beta;
//  - the noisy poses inside the regressors lambda and Phi bias the fit towards zero (errors in
//    variables) by about their noise variance over their total variance, from the white pose
//    noise: the fourth-difference estimate (sync/pose_noise.hpp) for positions (with free scale,
//    or the larger noise that the fitted scale's attenuation over the lengths shows), and for rotations
//    the smaller of it and the step-1 rotation residuals' scatter with the gyro noise removed (at
//    20 Hz and below real motion leaks into fourth differences); that bias, a / (1 - a) times the
//    fitted value for a relative attenuation a (the fitted value is the attenuated one), adds in
//    quadrature, and a length with a >= 1 cannot win;
//  - m minimises that total for the lever arm, sqrt(trace C_pp + bias_p^2) (metric
//    trajectories), or for the relative scale (free scale).
// The rows of the solve then span m poses, one starting at every pose (m interleaved chains, so
// no pose is wasted), each weighted 1 / m: overlapping rows share their IMU noise.
// solver.step2_interval_s overrides the choice: 0 = consecutive poses, > 0 = that length.
#pragma once
#include <cstddef>
#include <vector>

#include <Eigen/Geometry>

#include "camimu/calib/translation_residual.hpp"
#include "camimu/calib/step2_outputs.hpp"

namespace camimu {

struct Step2Interval {
  double length_s = 0;                        // m x the median pose step
  size_t poses_per_interval = 1;              // m
  bool configured = false;                    // solver.step2_interval_s >= 0
  std::vector<IntervalCandidate> candidates;  // the data-driven choice's table (empty when configured)
  double pose_position_noise = 0;             // white, per axis, units: behind the bias estimates
  // Free scale: per axis, units, what the fitted scale's attenuation over the lengths shows (0:
  // not beyond the white value's); the larger of the two is behind the bias estimates.
  double pose_position_noise_attenuation = 0;
  std::vector<NeighbourLength> neighbours;    // the length check (step2_length_check.cpp), data-driven choice only
  RotationNoiseCheck rotation_noise;          // free scale (step2_length_check.cpp check_rotation_noise)
};

// consecutive: step-2 intervals i -> i + 1 (pose_i, pose_j); s0 the linear start's scale (1 when metric);
// the pose noise per axis in trajectory units and rad (sync/pose_noise.hpp).
// configured_interval_s: < 0 chosen from the data, 0 consecutive poses, > 0 that length.
Step2Interval choose_step2_interval(const std::vector<TranslationInterval>& consecutive,
                                    const std::vector<size_t>& pose_i, const std::vector<size_t>& pose_j,
                                    const Eigen::Quaterniond& q_imu_cam, double s0, bool free_scale,
                                    double pose_position_noise, double pose_rotation_noise_rad,
                                    double median_pose_step_s, double configured_interval_s);

}  // namespace camimu
