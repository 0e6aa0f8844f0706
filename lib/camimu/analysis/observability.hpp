// Uncertainty and observability from the information matrix at the solution (tangent space).
//
// Covariance: Sigma = H^+ * f, with the variance factor f = max(1, chi2 / (m - n)) so sigmas are
// never smaller than the residual scatter supports.
// Per-parameter score: the fraction of a parameter's information that survives marginalising
// every other parameter, s_i = 1 / (H_ii (H^-1)_ii) in [0, 1] (1 = independent of the others,
// 0 = fully confounded). A parameter is
//   unobservable  if s_i < thresholds.unobservable or sigma_i > 100 resolution_i,
//   weak          if s_i < thresholds.weak        or sigma_i >  10 resolution_i,
//   observable    otherwise,
// where resolution_i is the smallest change that matters (1e-3 rad, 1 ms, 1 mm, ...).
// The weakest directions are eigenvectors of the column-normalised D H D (D = diag(H)^-1/2),
// described by their largest components in parameter names. Excitation (per IMU axis): rms
// angular rate and angular acceleration, and the rotation each axis accumulates.
#pragma once
#include <string>
#include <vector>

#include "camimu/calib/information.hpp"
#include "camimu/calib/step1_state.hpp"
#include "camimu/analysis/calibration_result.hpp"
#include "camimu/analysis/observability_options.hpp"
#include "camimu/calib/solver_options.hpp"

namespace camimu {

// Smallest change of a parameter dimension that matters, in its tangent unit (1e-3 rad of
// rotation, 1e-3 rad/s, 1 ms, 2 mm, 0.02 m/s^2, 1e-3 rad of gravity direction, 1e-3 of log scale
// = 0.1 %): the unit of the sigma criterion above.
double parameter_resolution(const std::string& name);

struct ParameterVerdicts {
  std::vector<ParameterObservability> per_dimension;  // one per name in Information::names
  Eigen::MatrixXd covariance;                         // H^+ * variance factor
  double variance_factor = 1.0;
  std::vector<WeakDirection> weakest;
};

// Covariance from `measured`; verdicts and weakest directions from `predicted` (the same problem
// on IMU-predicted camera data, see calib/predicted_intervals.hpp), so noise cannot make an
// unobservable direction look determined.
ParameterVerdicts analyse_information(const Information& measured, const Information& predicted,
                                      const ObservabilityThresholds& thresholds);

// Time-offset excitation: the change of the mean angular rate between consecutive camera
// intervals against the change gyro white noise alone would produce,
//   snr = rms|w_{k+1} - w_k| / (sqrt(6) sigma_g / sqrt(dt)),
// the time offset is invisible when the rate does not change (constant rate) or changes only
// at the noise level. Pose intervals shorter than 50 ms are first merged into blocks of at least
// 50 ms, so the statistic does not fall with the pose rate (observability.cpp).
double time_offset_excitation_snr(const RateSeries& rates, double gyro_noise_density_radps_sqrthz);

// Rate / acceleration / accumulated rotation per IMU axis, from the gyro (bias removed).
void excitation(const std::vector<ImuSample>& imu, const Eigen::Vector3d& gyro_bias_radps, ObservabilityReport& out);

// Fills r.sigma and r.observability, downgrades r.status to "degenerate" where a requested
// parameter is unobservable, and adds advice.
// `hold` (optional) receives the unobservable directions: eigenvectors of the resolution-scaled
// predicted information S H S (S = diag(resolution)) whose 1-sigma exceeds 100 resolutions, plus
// the time-offset axis when its excitation is at the noise level. Hold values are left default.
void apply_uncertainty_and_observability(const Information& info, const Information& predicted,
                                         const std::vector<ImuSample>& imu, const std::vector<StampedPose>& poses,
                                         const Step1State& state, const SolverOptions& solver,
                                         const ObservabilityThresholds& thresholds, bool estimate_full,
                                         CalibrationResult& r, HoldSpec* hold = nullptr);

}  // namespace camimu
