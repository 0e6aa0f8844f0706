// --imu-intrinsics auto in step 2: which part of the accelerometer scale correction t_a
// (translation_residual.hpp) the motion determines, judged once from the information after the
// first (least-squares) round, then solved once.
//
// At that point (t_a held at 1) the reduced problem is linearised with all three axes of t_a
// free, the accelerometer-bias prior included (below): H over the step-2 globals. A candidate
// model maps t_a to its own coordinates (per axis: the three columns; one common factor,
// t_a = t (1, 1, 1): their sum). With the marginal covariance C = f H^+ (f = max(1, chi2 /
// (m - n)), as analysis/observability.hpp) a coordinate is determined when, as that analysis
// calls a parameter observable, its 1-sigma is at most 10 resolutions (resolution 1e-3, i.e.
// 1 % of the accelerometer reading) and its normalised score 1 / (H_ii (H^+)_ii) is at least
// 1e-2 (the default weak-score threshold). A model is used only when its Gauss-Newton step
// -H^+ g from here (the translation rows are linear in t_a and b_a) is material and plausible:
// it moves t_a from 1 by more than that bound (1 %) and by more than 3 sigma on some axis, and it
// keeps the accelerometer bias within 3 prior sigmas (below). The choice, in order: every axis;
// else the common factor (a phone held upright sees gravity along one axis, which fixes the
// overall factor through |g| but not the other axes); else t_a held at 1.
// The common factor is determined by its marginal sigma alone (no score), and with a free
// trajectory scale, where its error passes into the scale and the lever arm, its step is material
// beyond 1 % alone (no 3 sigma); measured in step2_intrinsics.cpp. Held at 1 while the
// accelerometer reads gravity off, while its step is material, or with a free scale, its cost
// joins the sigmas (held_sensitivity below); estimated,
// what holding the axes' departures from it may cost joins them likewise.
// Materiality, measured on the shared recordings (tools/any_rig): the calibrated IMUs step to
// 0.2-0.5 % (EuRoC MH_01, common factor) and 0.5-0.8 % (TUM-VI room1/2, per axis), moving the
// accelerometer bias by 6-21 sigma for a deviation that rotation and misalignment errors of
// their size also produce; the simulations without intrinsics step to below 0.3 %; an
// accelerometer reading 4 % low (simulated) steps to 4 %.
//
// Bias prior: a common factor and the accelerometer bias along the gravity axis move the specific
// force alike when the attitude hardly changes (D1/D5 phones: weakest direction 0.70 accel_scale
// + 0.56 b_a.x + 0.44 b_a.z). While t_a is estimated, step 2 therefore adds b_a ~ N(0, sigma_b^2 I)
// (options.accel_bias_prior_sigma_mps2; the pipeline's default and its justification are in
// pipeline/calibrate.cpp), which the information above includes.
#pragma once
#include <array>
#include <map>
#include <string>

#include "camimu/calib/step2_solve.hpp"

namespace camimu {

struct AccelScaleChoice {
  std::array<bool, 3> axes = {false, false, false};
  bool isotropic = false;
  std::array<double, 3> sigma_per_axis = {0, 0, 0};  // predicted 1-sigma of t_a per axis (all free)
  double sigma_common = 0;                           // of the common factor
  AccelScaleReason reason = AccelScaleReason::not_decided;
  bool gravity_reading_off = false;  // the accelerometer reads gravity off its size (held only)
  // Held at 1 while the reading is off or the step material, or with a free scale: |S_i| delta, with
  // S = -H_xx^+ H_x,t (1, 1, 1) the parameters' change per unit of the common factor (the
  // consider-parameter sensitivity, from the same information) and delta = max(|step|, sigma,
  // |gravity reading / |g| - 1|) of the common factor: what holding it at 1 may cost each estimate.
  // The common factor estimated: the same over the axes' two departures from it (held at 0),
  // delta_j = max(|step_j|, sigma_j), in quadrature (step2_intrinsics.cpp held_departures_sensitivity).
  std::map<std::string, double> held_sensitivity;
  std::string note;                  // what was decided and why, for people
};

// The decision above at the current state of `s` (s.options is left unchanged).
AccelScaleChoice choose_accel_scale(Step2Solve& s);

// The gyro's scale, held at 1 whenever the gyro matrix is not estimated (auto never estimates it:
// docs/acceptance.md), as a consider parameter: per parameter name, how far each axis' scale
// error may move it, |S_ik| delta_k with S_k = -H_xx^+ H_xk the others' change per unit of axis
// k's scale and delta_k = max(|step_k|, sigma_k) of that axis (its Gauss-Newton step from 1 and its
// marginal sigma, on the information with the gyro matrix's diagonal free), the three axes in
// quadrature. A gyro 1-2 % off per axis passes into R_imu_cam, the lever arm and the scale:
// promise_audit.py --gyro --seed 14 gave 3 wrong ok of 47 (lever arm 4.4 and 4.8 sigma, scale
// 4.5 sigma), none with this cost in the sigmas; the phones D1 / D5, whose gyros read 2.8-3.6 %
// low on one axis (--imu-intrinsics scale), get rotation sigmas of 0.31 deg instead of 0.23,
// against errors of 1.1-1.2 deg from their approximate truth. On the calibrated IMUs' shared cases
// the sigmas widen by at most 1.26x (tools/any_rig/cases.py). Empty without the joint refinement
// (no rotation rows to see the scale) or with the gyro matrix estimated.
// Step 2's last stage (after the length check): it frees s.strided and lends s's rows the
// gyro-matrix Jacobians for a while.
std::map<std::string, double> held_gyro_scale_sensitivity(Step2Solve& s);

// Applies `c` to s.options and records it in `out`.
void apply_accel_scale_choice(const AccelScaleChoice& c, Step2Solve& s, Step2Result& out);

}  // namespace camimu
