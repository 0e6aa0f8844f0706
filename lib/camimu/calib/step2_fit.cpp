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
// see, an IMU low-passed inside the chip, whose density the data then underestimate). Measured
// ratios of correct runs with the velocity-free values (tools/any_rig/cases.py, all 20
// full-estimate cases, the kept time scale): TUM-VI room1/room2 mocap 4.7-5.8 over composites of
// 2-5 rows (BMI160, filtered: its data density 0.0011 is below the calibrated 0.0028, with which
// room1 gives 3.4), phone D1/D5 SfM 4.2/4.4, EuRoC ground truth 0.21-0.24, EuRoC VIO 0.61-2.1,
// MH_01 keyframes 1.35-1.45, simulations 0.90-1.01 (10 s `full` with defaults, seeds 1-7:
// 0.91-1.03). Misread positions (tools/any_rig/misread_variants.py): MH_01 ground truth as the
// translation of T_cam_world 22, x1000 3094; TUM-VI room1 the same 378 and 9315, x0.001 427. K = 5 with the
// 3-sigma term lies 1.07x above the largest correct ratio (TUM-VI room1, 5.76 against 6.21) and
// 4x below the smallest misreading caught by the ratio (MH_01 translation, 22 against 5.2).
constexpr double kModelFactor = 5.0;

// A composite of `span` rows along the chain from row a (header): V = sum_j R_j r_v,j,
// P = sum_j (R_j r_p,j + T_j sum_{i<j} R_i r_v,i), L = sum_j T_j, and the rotation terms
// sum_j (T_j kbar_j)^2 with kbar_j the mean over row j of the accelerometer kernel in d (t / L
// over the first composite, (L - t) / L over the second).
struct Composite {
  Vector3d V = Vector3d::Zero(), P = Vector3d::Zero(), D = Vector3d::Zero();  // D: sum of P_j - P_i
  double L = 0, rot_first = 0, rot_second = 0;
  size_t next = 0;  // the row after the composite (valid when has_next)
  bool has_next = false;
};

// The composite from row a into out; false when the chain ends first. starting: the row starting
// at each pose (-1: none); D only with_scale.
bool compose(const Step2FitRows& rows, const std::vector<long>& starting, size_t span, bool with_scale, size_t a,
             Composite& out) {
  Composite c;
  std::vector<double> T;
  size_t k = a;
  for (size_t j = 0; j < span; ++j) {
    const Vector3d wv = rows.R_world_imu_i[k] * rows.rv[k], wp = rows.R_world_imu_i[k] * rows.rp[k];
    c.P += wp + rows.dt_s[k] * c.V;
    c.V += wv;
    c.L += rows.dt_s[k];
    if (with_scale) c.D += rows.displacement[k];
    T.push_back(rows.dt_s[k]);
    const long next = starting[rows.pose_j[k]];
    c.has_next = next >= 0;
    if (next < 0 && j + 1 < span) return false;
    if (next >= 0) k = static_cast<size_t>(next);
  }
  c.next = k;
  if (c.L <= 0) return false;
  double s0 = 0;
  for (const double Tj : T) {
    const double mid = s0 + Tj / 2;
    c.rot_first += std::pow(Tj * mid / c.L, 2);
    c.rot_second += std::pow(Tj * (c.L - mid) / c.L, 2);
    s0 += Tj;
  }
  out = c;
  return true;
}

// The velocity-free values d in time order, their variances per axis, whitened components z and
// q = |z|^2, and with the scale's column (with_scale) the sums of the scale's slope (header).
struct FitValues {
  std::vector<Vector3d> d;
  std::vector<double> q, var_d;
  bool with_scale = false;
  double i_sD = 0, sD_sD = 0;  // sums over the values of (sD - d).sD / var, (|sD|^2 - its noise) / var
  std::vector<Vector3d> sDs;
  std::vector<std::vector<double>> z = std::vector<std::vector<double>>(3);
};

// Over the first n rows, with the noise terms sa2 = sigma_a^2, sp2 = sigma_p^2 and
// sr2 = 2/3 sigma_c^2 G^2.
FitValues velocity_free_values(const Step2FitRows& rows, size_t n, size_t span, double sa2, double sp2, double sr2) {
  // The row starting at each pose (the chains: a row's successor starts at its end pose).
  const size_t poses = 1 + std::max(*std::max_element(rows.pose_i.begin(), rows.pose_i.begin() + static_cast<long>(n)),
                                    *std::max_element(rows.pose_j.begin(), rows.pose_j.begin() + static_cast<long>(n)));
  std::vector<long> starting(poses, -1);
  for (size_t k = 0; k < n; ++k) starting[rows.pose_i[k]] = static_cast<long>(k);
  // Time order (the chains of overlapping rows are interleaved by start pose).
  std::vector<size_t> order(n);
  std::iota(order.begin(), order.end(), size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return rows.pose_i[a] < rows.pose_i[b]; });
  FitValues v;
  v.with_scale = rows.displacement.size() >= n;
  v.d.reserve(n);
  v.q.reserve(n);
  v.var_d.reserve(n);
  for (size_t i = 0; i < n; ++i) {
    Composite first, second;
    if (!compose(rows, starting, span, v.with_scale, order[i], first) || !first.has_next ||
        !compose(rows, starting, span, v.with_scale, first.next, second))
      continue;
    // d = P_c / L_c - P_a / L_a + V_a and its variance per axis (header).
    const double La = first.L, Lc = second.L;
    const Vector3d value = second.P / Lc - first.P / La + first.V;
    const double var_pos = sp2 * (1 / (La * La) + std::pow(1 / La + 1 / Lc, 2) + 1 / (Lc * Lc));
    const double var = sa2 * (La + Lc) / 3 + var_pos + sr2 * (first.rot_first + second.rot_second);
    v.d.push_back(value);
    v.var_d.push_back(var);
    if (v.with_scale) {
      const Vector3d sD = rows.scale * (second.D / Lc - first.D / La);
      v.sDs.push_back(sD);
      v.i_sD += (sD - value).dot(sD) / var;
      v.sD_sD += (sD.squaredNorm() - 3 * var_pos) / var;
    }
    double sq = 0;
    for (int ax = 0; ax < 3; ++ax) {
      const double zi = value(ax) / std::sqrt(var);
      v.z[static_cast<size_t>(ax)].push_back(zi);
      sq += zi * zi;
    }
    v.q.push_back(sq);
  }
  return v;
}

}  // namespace

double accel_noise_density_from_samples(const std::vector<ImuSample>& imu) {
  if (imu.size() < 64) return 0;
  const double span_s = 1e-9 * static_cast<double>(imu.back().t_ns - imu.front().t_ns);
  if (span_s <= 0) return 0;
  const double rate_hz = static_cast<double>(imu.size() - 1) / span_s;
  double best = HUGE_VAL;
  for (const size_t n : {1, 2, 4, 8}) {
    // Third differences of means of n consecutive samples (tau = n / f): up to ~65 k of them,
    // spread evenly over the recording (every one on the shared recordings, 28-37 k samples; the
    // hour at 1 kHz took 1.1 s for all 3.6 M, a robust variance needs far fewer).
    const size_t blocks = imu.size() / n;
    if (blocks < 16) continue;
    const size_t stride = std::max<size_t>(1, blocks / 65536);
    auto mean = [&](size_t b) {
      Vector3d m = Vector3d::Zero();
      for (size_t i = b * n; i < (b + 1) * n; ++i) m += imu[i].accel_mps2;
      return Vector3d(m / static_cast<double>(n));
    };
    std::vector<Vector3d> d;
    d.reserve(blocks / stride + 1);
    for (size_t b = 0; b + 3 < blocks; b += stride)
      d.push_back(mean(b + 3) - 3.0 * mean(b + 2) + 3.0 * mean(b + 1) - mean(b));
    const double tau_s = static_cast<double>(n) / rate_hz;
    best = std::min(best, std::sqrt(robust_axis_variance(d) * tau_s / 20.0));
  }
  return std::isfinite(best) ? best : 0.0;
}

Step2Fit step2_fit(const Step2FitRows& rows, double accel_noise_density, double position_noise_m,
                   double rotation_noise_rad, double gravity_mps2, size_t span) {
  Step2Fit fit;
  fit.accel_noise_density_mps2_sqrthz = accel_noise_density;
  fit.position_noise_m = position_noise_m;
  fit.rotation_noise_rad = rotation_noise_rad;
  const size_t n = std::min({rows.rv.size(), rows.rp.size(), rows.R_world_imu_i.size(), rows.dt_s.size(),
                             rows.pose_i.size(), rows.pose_j.size()});
  if (n < 8 || accel_noise_density <= 0 || span < 1) return fit;
  const double sa2 = accel_noise_density * accel_noise_density, sp2 = position_noise_m * position_noise_m;
  const double sr2 = 2.0 / 3.0 * rotation_noise_rad * rotation_noise_rad * gravity_mps2 * gravity_mps2;
  const FitValues values = velocity_free_values(rows, n, span, sa2, sp2, sr2);
  if (values.q.size() < 8) return fit;
  fit.computed = true;
  fit.rows = values.q.size();
  fit.span = span;
  fit.expected_velocity_mps = std::sqrt(median(values.var_d));
  fit.measured_velocity_mps = std::sqrt(robust_axis_variance(values.d));
  // The rows' own position residuals, for the reader (not judged: the solved velocities move them).
  std::vector<double> var_p(n);
  for (size_t k = 0; k < n; ++k) var_p[k] = sa2 * std::pow(rows.dt_s[k], 3) / 3 + 2 * sp2;
  fit.expected_position_m = std::sqrt(median(var_p));
  fit.measured_position_m =
      std::sqrt(robust_axis_variance(std::vector<Vector3d>(rows.rp.begin(), rows.rp.begin() + static_cast<long>(n))));
  fit.ratio = std::sqrt(robust_variance_factor(values.q, 3));
  double tau = 1;
  for (const std::vector<double>& series : values.z) tau = std::max(tau, integrated_autocorrelation_time(series));
  fit.correlation_time = tau;
  fit.effective_rows = static_cast<double>(values.q.size()) / tau;
  fit.ratio_sigma = 0.562 / std::sqrt(fit.effective_rows);
  fit.bound = step2_fit_bound(fit);
  if (values.with_scale && values.sD_sD > 0) {
    // The values' level once the scale is fitted scales the sigma (the fixed scale's misfit, if
    // a scale explains it, is not noise).
    const double e = values.i_sD / values.sD_sD - 1;
    std::vector<double> q_free(values.d.size());
    for (size_t i = 0; i < values.d.size(); ++i)
      q_free[i] = (values.d[i] + e * values.sDs[i]).squaredNorm() / values.var_d[i];
    fit.scale_fit = rows.scale * (1 + e);
    fit.scale_fit_sigma = rows.scale * std::sqrt(robust_variance_factor(q_free, 3) * tau / values.sD_sD);
  }
  return fit;
}

size_t balanced_span(const std::vector<double>& dt_s, double accel_noise_density, double position_noise_m) {
  if (dt_s.size() < 32 || accel_noise_density <= 0) return 1;
  const double T = median(dt_s);
  if (T <= 0) return 1;
  const double L = std::cbrt(9 * position_noise_m * position_noise_m / (accel_noise_density * accel_noise_density));
  const double m = std::ceil(L / T);
  return static_cast<size_t>(std::clamp(m, 1.0, static_cast<double>(dt_s.size() / 16)));
}

double step2_fit_bound(const Step2Fit& fit) { return kModelFactor * (1.0 + 3.0 * fit.ratio_sigma); }

}  // namespace camimu
