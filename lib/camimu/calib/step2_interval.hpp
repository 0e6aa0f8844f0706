// Step 2's interval length, chosen from the noise of the data instead of the pose rate.
//
// A translation row over an interval of length L compares the camera's displacement with the
// preintegrated dp. Its noise is 2 sigma_p^2 from the two end positions (sigma_p per axis,
// metric) plus sigma_a^2 L^3 / 3 from accelerometer white noise (sigma_a the density that weights
// step 2); the lever arm enters through (I - R_i^T R_j) p, which grows as omega L. Over a
// recording of length T, T / L independent rows then carry lever-arm information
//   I(L) ~ (T / L) (omega L)^2 / (2 sigma_p^2 + sigma_a^2 L^3 / 3) = T omega^2 L / (2 sigma_p^2 + sigma_a^2 L^3 / 3),
// maximal where d/dL = 0:  2 sigma_p^2 = (2/3) sigma_a^2 L^3, i.e.
//   L* = (3 sigma_p^2 / sigma_a^2)^(1/3).
// (The scale's information, ~ L^3 / (2 sigma_p^2 + sigma_a^2 L^3 / 3) per unit time, only grows
// with L and has reached 1/2 of its limit at L*; the lever arm's optimum is the tighter one.)
// Intervals are whole numbers of pose steps: m = max(1, round(L* / median pose step)), and every
// pose starts one (m interleaved chains, overlapping), so no pose is wasted. Overlapping rows
// share their IMU noise; each row's weight is divided by m (exact when the IMU noise dominates,
// conservative when the pose noise does).
// sigma_p comes from the trajectory itself (sync/pose_noise.hpp, fourth differences): an upper
// bound, since at low pose rates real motion leaks into it.
//
// Status (2026-12-18): opt-in (solver.step2_interval_s: auto). It is right on simulated white pose
// noise (lever arm 2.6 -> 0.06 mm at 120 Hz) and halves TUM-VI's lever-arm error, but the
// fourth-difference noise misses correlated noise: real VIO (MH_01 stereo) got 41 mm instead of
// 15 mm and phone D1's free scale went 66 % wrong. The default stays consecutive poses until the
// noise estimate covers correlated noise (docs/step2_intervals.md).
#pragma once
#include <cstddef>

namespace camimu {

struct Step2Interval {
  double length_s = 0;          // m x the median pose step
  size_t poses_per_interval = 1;  // m
  double optimal_s = 0;         // L* before rounding (0 when given)
  bool configured = false;      // solver.step2_interval_s
};

// configured_interval_s: > 0 that length, < 0 chosen from the noise (auto), 0 consecutive poses.
Step2Interval choose_step2_interval(double position_noise_m, double accel_noise_density_mps2_sqrthz,
                                    double median_pose_step_s, double configured_interval_s);

}  // namespace camimu
