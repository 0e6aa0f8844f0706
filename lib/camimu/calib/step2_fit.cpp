#include "camimu/calib/step2_fit.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "camimu/calib/residual_correlation.hpp"
#include "camimu/calib/step1.hpp"
#include "camimu/core/robust_stats.hpp"

namespace camimu {

using Eigen::Vector3d;

namespace {

// How far above the inputs' white noise a correct solve's residuals may lie: the noise the
// expected level leaves out (gyro noise, bias drift, pose errors that fourth differences do not
// see, an IMU low-passed inside the chip). Measured ratios of correct runs (tools/any_rig/cases.py,
// all 20 full-estimate cases): phone D1/D5 SfM 3.26/3.18, TUM-VI room1/room2 mocap 2.67-2.89
// (BMI160, filtered: its density at n = 1 is below the datasheet's), EuRoC ground truth 0.15-0.20,
// EuRoC VIO 0.49-1.32, MH_01 keyframes 0.94-1.03, simulations 0.78-1.25. Misread positions
// (tools/any_rig/misread_variants.py): MH_01 ground truth as the translation of T_cam_world 9.9,
// x1000 1943; TUM-VI room1 the same 228 and 94000, x0.001 1017. 5 lies 1.5x above the largest correct ratio
// and 2x below the smallest misreading caught.
constexpr double kModelFactor = 5.0;

}  // namespace

double accel_noise_density_from_samples(const std::vector<ImuSample>& imu) {
  if (imu.size() < 64) return 0;
  const double span_s = 1e-9 * static_cast<double>(imu.back().t_ns - imu.front().t_ns);
  if (span_s <= 0) return 0;
  const double rate_hz = static_cast<double>(imu.size() - 1) / span_s;
  double best = HUGE_VAL;
  for (const size_t n : {1, 2, 4, 8}) {
    // Means of n consecutive samples (tau = n / f) and their third differences.
    std::vector<Vector3d> mean;
    for (size_t k = 0; k + n <= imu.size(); k += n) {
      Vector3d m = Vector3d::Zero();
      for (size_t i = k; i < k + n; ++i) m += imu[i].accel_mps2;
      mean.push_back(m / static_cast<double>(n));
    }
    if (mean.size() < 16) continue;
    std::vector<Vector3d> d;
    d.reserve(mean.size() - 3);
    for (size_t k = 0; k + 3 < mean.size(); ++k)
      d.push_back(mean[k + 3] - 3.0 * mean[k + 2] + 3.0 * mean[k + 1] - mean[k]);
    const double tau_s = static_cast<double>(n) / rate_hz;
    best = std::min(best, std::sqrt(robust_axis_variance(d) * tau_s / 20.0));
  }
  return std::isfinite(best) ? best : 0.0;
}

Step2Fit step2_fit(const std::vector<Vector3d>& rv, const std::vector<Vector3d>& rp, const std::vector<double>& dt_s,
                   const std::vector<size_t>& pose_i, double accel_noise_density, double position_noise_m,
                   double rotation_noise_rad, double gravity_mps2) {
  Step2Fit fit;
  fit.accel_noise_density_mps2_sqrthz = accel_noise_density;
  fit.position_noise_m = position_noise_m;
  fit.rotation_noise_rad = rotation_noise_rad;
  const size_t n = std::min({rv.size(), rp.size(), dt_s.size(), pose_i.size()});
  if (n < 8 || accel_noise_density <= 0) return fit;
  // Time order (the chains of overlapping rows are interleaved by start pose).
  std::vector<size_t> order(n);
  std::iota(order.begin(), order.end(), size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return pose_i[a] < pose_i[b]; });
  const double sa2 = accel_noise_density * accel_noise_density, sp2 = position_noise_m * position_noise_m;
  // The start pose's rotation error turns the rows' specific-force integrals (|y_v| ~ G T,
  // |y_p| ~ G T^2 / 2): per axis 2/3 sigma_c^2 of their squared length (header).
  const double sr2 = 2.0 / 3.0 * rotation_noise_rad * rotation_noise_rad * gravity_mps2 * gravity_mps2;
  std::vector<double> q(n), var_v(n), var_p(n);
  std::vector<std::vector<double>> z(6, std::vector<double>(n));
  for (size_t i = 0; i < n; ++i) {
    const size_t k = order[i];
    const double T = dt_s[k];
    // Sigma_T per axis (header) and its Cholesky factor L L^T = Sigma_T; z = L^-1 [r_v, r_p].
    const double a = sa2 * T + sr2 * T * T, b = sa2 * T * T / 2 + sr2 * T * T * T / 2,
                 c = sa2 * T * T * T / 3 + sr2 * T * T * T * T / 4 + 2 * sp2;
    const double l11 = std::sqrt(a), l21 = b / l11, l22 = std::sqrt(std::max(c - l21 * l21, 1e-300));
    var_v[i] = a;
    var_p[i] = c;
    double sq = 0;
    for (int ax = 0; ax < 3; ++ax) {
      const double z1 = rv[k](ax) / l11, z2 = (rp[k](ax) - l21 * z1) / l22;
      z[static_cast<size_t>(ax)][i] = z1;
      z[static_cast<size_t>(3 + ax)][i] = z2;
      sq += z1 * z1 + z2 * z2;
    }
    q[i] = sq;
  }
  fit.computed = true;
  fit.rows = n;
  fit.expected_velocity_mps = std::sqrt(median(var_v));
  fit.expected_position_m = std::sqrt(median(var_p));
  fit.measured_velocity_mps = std::sqrt(robust_axis_variance(rv));
  fit.measured_position_m = std::sqrt(robust_axis_variance(rp));
  fit.ratio = std::sqrt(robust_variance_factor(q, 6));
  double tau = 1;
  for (const std::vector<double>& series : z) tau = std::max(tau, integrated_autocorrelation_time(series));
  fit.correlation_time = tau;
  fit.effective_rows = static_cast<double>(n) / tau;
  fit.ratio_sigma = 0.379 / std::sqrt(fit.effective_rows);
  fit.bound = step2_fit_bound(fit);
  return fit;
}

double step2_fit_bound(const Step2Fit& fit) { return kModelFactor * (1.0 + 3.0 * fit.ratio_sigma); }

}  // namespace camimu
