// Widenings of the information-matrix sigmas (analysis/observability.hpp) for what the
// information matrix does not see: residuals correlated in time, and the errors-in-variables
// bias of step 2's chosen row length.
#pragma once
#include <map>
#include <string>

#include "camimu/calib/step2_interval.hpp"
#include "camimu/analysis/calibration_result.hpp"

namespace camimu {

// Residuals correlated in time: sigma_i <- sigma_i sqrt(tau_i) (calib/residual_correlation.hpp),
// tau per parameter name (rotation.x, ..., log_scale, gravity); also kept in r.sigma.
void apply_correlation_times(const std::map<std::string, double>& tau, CalibrationResult& r);

// The errors-in-variables bias that step 2's length choice estimated for the chosen length
// (calib/step2_interval.hpp: the noisy poses inside the regressors pull the fit towards zero) is
// a systematic uncertainty of unknown sign: it joins the lever-arm and scale sigmas in quadrature
// (the lever arm's, a norm, split evenly over the three axes).
void add_errors_in_variables_bias(const Step2Interval& chosen, CalibrationResult& r);

// Step 2's length check (calib/step2_length_check.cpp) re-solved at the neighbouring lengths n.
// Under noise alone their lever arms differ from the chosen one by less than both sigmas together;
// what they differ by beyond that is a systematic of the pose source that depends on the row
// length, of unknown sign. Per axis i, with sigma_i the sigma so far and sigma_n,i the
// neighbour's own, times sqrt(tau_i) as the chosen one's:
//   s_i^2 = mean_n max(0, (p_i - p_n,i)^2 - sigma_i^2 - tau_i sigma_n,i^2),   sigma_i <- hypot(sigma_i, s_i);
// the scale (free scale) alike with tau of log_scale. s_i is kept in r.step2.length_sensitivity_m.
// Call after apply_correlation_times and add_errors_in_variables_bias.
void add_length_sensitivity(const Step2Interval& chosen, CalibrationResult& r);

// A held accelerometer scale's cost (r.imu_intrinsics.held_scale_sensitivity, by parameter name)
// joined in quadrature to the rotation, translation, accelerometer bias, time offset and scale
// sigmas: sigma_i <- hypot(sigma_i, |S_i| delta) (calib/step2_intrinsics.hpp).
void add_held_accel_scale(CalibrationResult& r);

// The gyro's scale held at 1 (r.imu_intrinsics.gyro_scale_held_sensitivity,
// calib/step2_intrinsics.hpp held_gyro_scale_sensitivity) alike.
void add_held_gyro_scale(CalibrationResult& r);

}  // namespace camimu
