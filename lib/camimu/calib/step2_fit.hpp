// Step 2 judged by its own fit against an independent noise level (docs/math.md, "Step 2's fit").
//
// The variance component of the translation rows is re-estimated from their residuals
// (step2_round.cpp), so it absorbs any misfit; this statistic does not. Each row i -> j of length
// T (seconds) has, from the inputs' own noise alone, per axis the covariance of [r_v, r_p]
//   Sigma_T = sigma_a^2 [[T, T^2/2], [T^2/2, T^3/3]] + [[0, 0], [0, 2 sigma_p^2]]
//   + 2/3 sigma_c^2 G^2 [[T^2, T^3/2], [T^3/2, T^4/4]]
// (white accelerometer noise of density sigma_a integrated once and twice over the row; the
// white position noise sigma_p, metric, of its two end poses; and the start pose's white rotation
// noise sigma_c per axis turning the row's specific-force integrals, |y_v| ~ G T and
// |y_p| ~ G T^2 / 2, an isotropic error d x y having the per-axis variance 2/3 sigma_c^2 |y|^2).
// Gyro noise, bias drift and pose errors that fourth differences do not see are left out: they
// only add, which the bound's model factor carries.
// The measured level is the residuals at the solution whitened by Sigma_T, q_k = sum_axis
// x^T Sigma_T^-1 x (chi^2_6 if the noise were all), and
//   ratio = sqrt(median(q) / median(chi^2_6))
// (robust_variance_factor, calib/step1.hpp), the residuals' level over the expected one.
// Its own uncertainty: the sample median of n chi^2_6 values has the sd 1 / (2 f(m) sqrt(n)),
// f(m) = 0.1233 the density at the median m = 5.348, i.e. 0.758 / sqrt(n) relative; the ratio
// (a square root) 0.379 / sqrt(n). The rows are not independent (overlapping rows share their
// IMU noise; VIO drift correlates neighbours): n is the effective count rows / tau, tau the
// largest integrated autocorrelation time of the whitened components in time order
// (residual_correlation.hpp).
#pragma once
#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "camimu/core/result.hpp"
#include "camimu/core/types.hpp"

namespace camimu {

// White accelerometer noise density from the data's high-frequency part: the means of n
// consecutive samples (tau = n / f) have the variance sigma_a^2 / tau for white noise, and their
// third differences 20 sigma_a^2 / tau (any motion quadratic over three means cancels), so per
// scale sigma_a = sqrt(tau mean_axis (1.4826 median|d_axis|)^2 / 20). Motion and vibration only
// add, so the smallest over n = 1, 2, 4, 8 is taken (a vibrating platform, EuRoC's MAV: 0.057 at
// n = 1, 0.026 at n = 2). An IMU low-passed inside the chip shows less than its density at n = 1
// (the model factor of the bound carries it). 0 for < 64 samples.
double accel_noise_density_from_samples(const std::vector<ImuSample>& imu);

// The smallest density an estimate from the data is taken at: 1e-4 m/s^2/sqrt(Hz) (~10 ug/sqrt(Hz)),
// below navigation-grade accelerometers (consumer MEMS: 60-300 ug/sqrt(Hz)). Only noise-free
// synthetic data come below it, where the rows' residuals are the preintegration's discretisation.
constexpr double kMinAccelNoiseDensityMps2SqrtHz = 1e-4;

// The statistic over rows with raw residuals rv, rp (metric), their lengths dt_s and start poses
// pose_i (for the time order). The bound is filled by step2_fit_bound.
Step2Fit step2_fit(const std::vector<Eigen::Vector3d>& rv, const std::vector<Eigen::Vector3d>& rp,
                   const std::vector<double>& dt_s, const std::vector<size_t>& pose_i, double accel_noise_density,
                   double position_noise_m, double rotation_noise_rad, double gravity_mps2);

// The largest ratio a correct solve gives: the model factor (see the .cpp for its measurement)
// times 1 + 3 ratio_sigma.
double step2_fit_bound(const Step2Fit& fit);

}  // namespace camimu
