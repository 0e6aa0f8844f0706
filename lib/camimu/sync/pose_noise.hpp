// What a trajectory says about its own noise, and which of its poses are glitches, before any
// IMU data is used.
//
// Noise. With poses at nearly uniform spacing, the fourth difference of a smooth signal is
// ~ f''''(t) dt^4 (negligible at camera rates) while white per-pose noise of sigma per axis gives
// a fourth difference of variance (1 + 16 + 36 + 16 + 1) sigma^2 = 70 sigma^2. So
//   sigma = 1.4826 median|d4| / sqrt(70)     (per axis, robust: MAD of a zero-mean series)
// for the positions, and for the orientations on the rotation increments
// delta_k = Log(R_k^T R_{k+1}) (a third difference of the increments is a fourth difference of
// the orientation noise, expressed in the local frame). Only runs of five poses whose four steps
// are within 1.5x of the median step enter (a dropped frame or a gap is not noise).
//
// Glitches. Pose k is predicted from its neighbours by interpolation (slerp / lerp at its own
// stamp); its prediction error e_k is ~ acceleration x dt^2 / 4 plus noise of variance
// 1.5 sigma^2 per axis. A pose is a glitch when, in rotation or in position, both
//  - |e_k|^2 exceeds the chi^2_3 quantile at 1e-6 (30.66, so a Gaussian trajectory of 10^5 poses
//    loses < 0.1 pose on average) times the robust per-axis variance of e itself
//    (1.4826 median|e_axis|)^2: the scale comes from the data, so high pose rates, noisy SfM and
//    smooth motion capture are judged alike; and
//  - |e_k| exceeds the motion between its two neighbours (|Log(R_{k-1}^T R_{k+1})|, resp.
//    |p_{k+1} - p_{k-1}|): smooth motion cannot put a pose further from the interpolation than
//    its neighbours are from each other unless it reverses within two frames. Real trajectories
//    are heavy-tailed (fast turns): the first test alone removed 1-10 % of the poses of EuRoC's
//    and TUM-VI's ground truth and of real VIO (measured on the shared recordings).
// A glitch pushes its
// neighbours' errors to about half its own, so only the largest error of each run of flagged
// poses is removed per pass, and the test is repeated (up to 4 passes). Poses next to a gap
// (a step > 3.5x the median: more than two missing frames) are never judged: interpolation
// across a gap says nothing. Across one or two missing frames it does (the span test above still
// holds), and it must: with 5 % of the frames dropped, one glitch in ten sits next to a drop, and
// when such poses were not judged (the bound was 2x, which a one-frame drop exceeds by the
// stamps' rounding), 8 of 56 glitches of 5 deg and 0.2 m stayed in and step 2 took R_imu_cam
// 0.8 deg off at 13 sigma, status ok (tools/any_rig/promise_audit.py --glitches --seed 8).
// Measured with 3.5x on the shared cases (tools/any_rig/cases.py; poses removed, 2x -> 3.5x):
// the simulated glitches (29, 56, 29 of them) 26 -> 27, 52 -> 55, 26 -> 27 (the rest sit next to
// another glitch); EuRoC ground truth 5 -> 6 (V2_01), 7 -> 8 (MH_01); its VIO 6-8 -> 8-10, 2 -> 4;
// MH_01 keyframes (irregular steps, now judged) 12-14 -> 19-27; TUM-VI mocap 106 -> 109 (room1),
// 313 -> 336 (room2); the phones unchanged. No estimate moved beyond its bounds (cases.py).
#pragma once
#include <cstddef>
#include <string>
#include <vector>

#include "camimu/core/types.hpp"

namespace camimu {

struct PoseNoise {
  double rotation_noise_rad = 0.0;  // per axis, per pose
  double position_noise = 0.0;      // per axis, per pose, trajectory units
  double median_step_s = 0.0;
  size_t runs_used = 0;  // five-pose runs behind the estimates
};

PoseNoise estimate_pose_noise(const std::vector<StampedPose>& poses);

struct PoseGlitches {
  std::vector<StampedPose> kept;                                  // the trajectory without the glitch poses
  std::vector<size_t> removed;                                    // indices into the input, ascending
  std::vector<double> removed_t_s;                                // their stamps, seconds after the first pose
  double rotation_threshold_rad = 0.0, position_threshold = 0.0;  // |e| limits of the last pass
};

PoseGlitches remove_pose_glitches(const std::vector<StampedPose>& poses);

}  // namespace camimu
