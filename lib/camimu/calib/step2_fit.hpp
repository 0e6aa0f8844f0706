// Step 2 judged by its own fit against an independent noise level (docs/math.md, "Step 2's fit").
//
// The variance component of the translation rows is re-estimated from their residuals
// (step2_round.cpp), so it absorbs any misfit; this statistic does not. It judges the rows at the
// solution through what the solved velocities cannot change. In world frame the rows i -> j are
//   R_i r_v = v_j - v_i - g T - R_i dv',   R_i r_p = p_bj - p_bi - v_i T - g T^2 / 2 - R_i dp'
// (dv', dp' the bias-corrected preintegration), so for two consecutive rows a -> c of a chain
// (c starting where a ends)
//   d = R_c r_p,c / T_c - R_a r_p,a / T_a + R_a r_v,a
// holds no velocity: v_a,i cancels between R_a r_p,a / T_a and R_a r_v,a, v_c,i between R_a r_v,a
// and R_c r_p,c / T_c. It is the positions' mean velocity over row c minus that over row a, minus
// the IMU's velocity change between them. Over a chain of n rows these are n - 1 independent
// 3-vectors, all of the 6n residuals' content that 3(n + 1) free velocities leave (so no solved
// velocity's noise enters, and no model of how they were solved is needed). The same holds for
// composites of `span` consecutive rows, V = sum_j R_j r_v,j, P = sum_j (R_j r_p,j + T_j
// sum_{i<j} R_i r_v,i), L = sum_j T_j (the residuals of one row over the composite: they are
// linear in the rows'), with d = P_c / L_c - P_a / L_a + V_a. Per axis, from the inputs' white
// noise alone,
//   var d = sigma_a^2 (L_a + L_c) / 3 + sigma_p^2 (1/L_a^2 + (1/L_a + 1/L_c)^2 + 1/L_c^2)
//         + 2/3 sigma_c^2 G^2 sum_j (T_j kbar_j)^2:
// the accelerometer's white noise of density sigma_a enters with the kernel t/L_a over the first
// composite and (L_c - t)/L_c over the second; the white position noise sigma_p (metric) of the
// three poses with the coefficients 1/L_a, -(1/L_a + 1/L_c), 1/L_c; each row's start rotation
// noise sigma_c per axis turns its own specific-force integral in d, of length ~ G T_j kbar_j
// (kbar_j the kernel's mean over row j; span 1: G T_a/2 and G T_c/2), an isotropic error d x y
// having the per-axis variance 2/3 sigma_c^2 |y|^2. Gyro noise within a row, bias drift, the
// start rotation acting on the lever arm and pose errors that fourth differences do not see are
// left out: they only add, which the bound's model factor carries.
// The measured level is the d whitened per axis, q = sum_axis d^2 / var d (chi^2_3 if the noise
// were all), and
//   ratio = sqrt(median(q) / median(chi^2_3))
// (robust_variance_factor, calib/step1.hpp), the residuals' level over the expected one.
// Its own uncertainty: the sample median of n chi^2_3 values has the sd 1 / (2 f(m) sqrt(n)),
// f(m) = 0.1880 the density at the median m = 2.366, i.e. 1.124 / sqrt(n) relative; the ratio
// (a square root) 0.562 / sqrt(n). The values are not independent (consecutive d share a row;
// interleaved chains share their IMU noise; VIO drift correlates neighbours): n is the effective
// count values / tau, tau the largest integrated autocorrelation time of the whitened components
// in time order (residual_correlation.hpp).
#pragma once
#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "camimu/calib/step2_outputs.hpp"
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

// Step 2's rows at the solution (Step2Result): raw residuals rv, rp (metric, in frame i), each
// row's start rotation R_world_imu_i, length dt_s and poses.
struct Step2FitRows {
  const std::vector<Eigen::Vector3d>& rv;
  const std::vector<Eigen::Vector3d>& rp;
  const std::vector<Eigen::Matrix3d>& R_world_imu_i;
  const std::vector<double>& dt_s;
  const std::vector<size_t>& pose_i;
  const std::vector<size_t>& pose_j;
  const std::vector<Eigen::Vector3d>& displacement;  // P_j - P_i (world, trajectory units), the scale's column
  double scale = 1;                                  // the solved scale s (p_b = s P - R p_bc)
};

// The scale the values ask for, with no solve: d is linear in s through the positions,
// d(s (1 + e)) = d + e s D with D = (sum_c (P_j - P_i)) / L_c - (sum_a (P_j - P_i)) / L_a, so
// 1 + e is the slope of the IMU's part I = sD - d on sD. sD carries the positions' noise (var_pos
// per axis, the position term of var d), which would pull a plain least-squares slope towards 0
// (regression dilution), so its expected white part is taken out (errors in variables):
//   1 + e = sum I.sD / var / sum (|sD|^2 - 3 var_pos) / var,
// its sigma ratio_e sqrt(tau / sum (|sD|^2 - 3 var_pos) / var) (ratio_e the values' measured level
// with e applied, tau their correlation time), and scale_fit = s (1 + e); none when the
// denominator is not positive (the positions' noise is all of D). A fixed scale far from it says
// the positions are not in the unit read (Step2Fit::scale_misfit).
//
// The statistic over the velocity-free values d of composites of `span` rows, one per row the
// chain lets start two composites (header). The bound is filled by step2_fit_bound.
Step2Fit step2_fit(const Step2FitRows& rows, double accel_noise_density, double position_noise_m,
                   double rotation_noise_rad, double gravity_mps2, size_t span = 1);

// The composite length at which the accelerometer's noise in d equals the positions' (equal
// composites of length L: 2L/3 sigma_a^2 = 6 sigma_p^2 / L^2, L* = (9 sigma_p^2 / sigma_a^2)^(1/3)),
// in rows of the median length: below it a misfit hides in the positions' noise, which shrinks
// like 1/L^2 while a missing motion grows like L; above it the accelerometer's noise grows like L
// and what the model leaves out of it (low-frequency error) with it. At least 1; at most
// rows / 16 (16 disjoint composites).
size_t balanced_span(const std::vector<double>& dt_s, double accel_noise_density, double position_noise_m);

// The largest ratio a correct solve gives: the model factor (see the .cpp for its measurement)
// times 1 + 3 ratio_sigma.
double step2_fit_bound(const Step2Fit& fit);

}  // namespace camimu
