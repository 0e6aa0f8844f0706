// Widenings of the information-matrix sigmas (analysis/observability.hpp) for what the
// information matrix does not see: residuals correlated in time, and the errors-in-variables
// bias of step 2's chosen row length.
#pragma once
#include <map>
#include <string>

#include "camimu/calib/step2_interval.hpp"
#include "camimu/core/result.hpp"

namespace camimu {

// Residuals correlated in time: sigma_i <- sigma_i sqrt(tau_i) (calib/residual_correlation.hpp),
// tau per parameter name (rotation.x, ..., log_scale, gravity); also kept in r.sigma.
void apply_correlation_times(const std::map<std::string, double>& tau, CalibrationResult& r);

// The errors-in-variables bias that step 2's length choice estimated for the chosen length
// (calib/step2_interval.hpp: the noisy poses inside the regressors pull the fit towards zero) is
// a systematic uncertainty of unknown sign: it joins the lever-arm and scale sigmas in quadrature
// (the lever arm's, a norm, split evenly over the three axes).
void add_errors_in_variables_bias(const Step2Interval& chosen, CalibrationResult& r);

}  // namespace camimu
