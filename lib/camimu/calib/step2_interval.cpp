#include "camimu/calib/step2_interval.hpp"

#include <algorithm>
#include <cmath>

#include "camimu/calib/frame_triplets.hpp"
#include "camimu/core/robust_stats.hpp"

namespace camimu {
namespace {

constexpr double kMaxWindowS = 2.0;  // longer windows: IMU bias drift dominates (and few rows)
constexpr size_t kMinTriplets = 30;

// One candidate length's fit: its table row and what the errors-in-variables bias needs.
struct LengthFit {
  IntervalCandidate c;
  double V = 0, p_fit_norm = 0;
  double noise_lambda_per_var = 0, total_lambda = 0, noise_phi_per_var = 0, total_phi = 0;
  double s_fit = 0, sigma_s = 0;  // the fitted scale and its sigma (free scale)
};

// Sizes up to the 7 unknowns below, on the stack (no allocation per row: about 280 k rows over
// the lengths of 1 h at 30 Hz).
using RowJacobian = Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, 7>;
using Normal = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 7, 7>;
using Unknowns = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 7, 1>;

// The rows' linear model J x = b over x = [s,] p, g (n = 7 with free scale, else 6; p starts at
// column cp): J = [lambda,] Phi, beta and b = gamma [- lambda s0].
struct RowModel {
  int n = 6, cp = 0;
  std::vector<RowJacobian> J;
  std::vector<Eigen::Vector3d> b;
};

RowModel row_model(const std::vector<FrameTriplet>& rows, double s0, bool free_scale) {
  RowModel model;
  model.n = free_scale ? 7 : 6;  // [s], p (3), g (3)
  model.cp = free_scale ? 1 : 0;
  const int n = model.n, cp = model.cp;
  std::vector<RowJacobian>& J = model.J;
  std::vector<Eigen::Vector3d>& b = model.b;
  J.assign(rows.size(), RowJacobian(3, n));
  b.resize(rows.size());
  for (size_t k = 0; k < rows.size(); ++k) {
    const FrameTriplet& t = rows[k];
    b[k] = t.gamma;
    if (free_scale) J[k].col(0) = t.lambda;
    else b[k] -= t.lambda * s0;
    J[k].block<3, 3>(0, cp) = t.Phi;
    J[k].block<3, 3>(0, cp + 3) = t.beta;
  }
  return model;
}

// Least squares N x = J^T b over the used rows, twice: the second pass without the rows whose
// |r|^2 exceeds 30.66 V (the chi^2_3 1e-6 quantile of the first fit's robust per-axis variance V).
// False when N is not positive definite. V, p_fit_norm = |p| and N are the last pass's.
bool fit_rows_twice(const RowModel& model, double& V, double& p_fit_norm, Normal& N, double& s_fit) {
  const int n = model.n, cp = model.cp;
  const std::vector<RowJacobian>& J = model.J;
  const std::vector<Eigen::Vector3d>& b = model.b;
  const size_t rows = J.size();
  std::vector<char> use(rows, 1);
  bool ok = true;
  for (int pass = 0; pass < 2 && ok; ++pass) {
    N = Normal::Zero(n, n);
    Unknowns rhs = Unknowns::Zero(n);
    for (size_t k = 0; k < rows; ++k)
      if (use[k]) {
        N += J[k].transpose() * J[k];
        rhs += J[k].transpose() * b[k];
      }
    const Eigen::LDLT<Normal> ldlt(N);
    if (ldlt.info() != Eigen::Success) {
      ok = false;
      break;
    }
    const Unknowns x = ldlt.solve(rhs);
    p_fit_norm = x.segment<3>(cp).norm();
    s_fit = cp > 0 ? x(0) : 0.0;
    std::vector<Eigen::Vector3d> used_residuals;
    std::vector<double> sq(rows);
    for (size_t k = 0; k < rows; ++k) {
      const Eigen::Vector3d r = J[k] * x - b[k];
      sq[k] = r.squaredNorm();
      if (use[k]) used_residuals.push_back(r);
    }
    V = robust_axis_variance(used_residuals);
    for (size_t k = 0; k < rows; ++k) use[k] = sq[k] <= 30.66 * V;
  }
  return ok;
}

// Errors in the regressors (the noisy poses inside lambda and Phi) bias a least-squares fit
// towards zero by about noise variance / total variance of the regressor; with white pose
// noise sigma_P (units) and sigma_R (rad) per axis, lambda and each column of Phi carry
// noise of variance sigma^2 (t12^2 + (t12 + t23)^2 + t23^2) per axis. The relative bias times
// the fitted value adds to the predicted sigma in quadrature (score_candidates, once sigma_P is
// known).
void add_regressor_noise(const std::vector<FrameTriplet>& rows, LengthFit& f) {
  for (const FrameTriplet& t : rows) {
    const double k2 = t.t12 * t.t12 + (t.t12 + t.t23) * (t.t12 + t.t23) + t.t23 * t.t23;
    f.noise_lambda_per_var += 3 * k2;
    f.total_lambda += t.lambda.squaredNorm();
    f.noise_phi_per_var += 9 * k2;
    f.total_phi += t.Phi.squaredNorm();
  }
}

// Each length is fitted on its own rows (least squares, then once more without the rows
// beyond the chi^2_3 1e-6 quantile of the first fit's robust scatter): judged at a start
// fitted elsewhere, long windows would show that start's own error (it grows as L^2 through
// lambda and L^3 through beta) instead of their noise. The predicted covariance is
// C = V (sum J^T J)^-1. False when the fit fails (no candidate for this length).
bool fit_length(const std::vector<FrameTriplet>& rows, size_t m, double step_s, double s0, bool free_scale,
                LengthFit& f) {
  const RowModel model = row_model(rows, s0, free_scale);
  const int n = model.n, cp = model.cp;
  double V = 0, p_fit_norm = 0, s_fit = 0;
  Normal N;
  const bool ok = fit_rows_twice(model, V, p_fit_norm, N, s_fit);
  if (!ok || !(V > 0)) return false;
  const Eigen::LDLT<Normal> ldlt(N);
  if (ldlt.info() != Eigen::Success) return false;
  const Normal C = V * ldlt.solve(Normal::Identity(n, n));
  add_regressor_noise(rows, f);
  f.p_fit_norm = p_fit_norm;
  f.V = V;
  IntervalCandidate& c = f.c;
  c.poses_per_interval = m;
  c.length_s = static_cast<double>(m) * step_s;
  c.triplets = rows.size();
  c.row_sigma = std::sqrt(V);
  c.sigma_p_m = std::sqrt(std::max(0.0, C.block<3, 3>(cp, cp).trace()));
  c.sigma_scale_rel = free_scale && s0 > 0 ? std::sqrt(std::max(0.0, C(0, 0))) / s0 : 0.0;
  f.s_fit = s_fit;
  f.sigma_s = free_scale ? std::sqrt(std::max(0.0, C(0, 0))) : 0.0;
  return true;
}

// The position noise that the scale's own dependence on the row length shows (free scale).
// Errors in variables attenuate each length's fitted scale: E[s(m)] = s (1 - g(m) sigma^2), with
// g(m) = noise_lambda_per_var / total_lambda the white-noise geometry of that length's rows
// (add_regressor_noise) and sigma^2 the pose noise's variance per axis. The fourth differences
// see only the white part of that noise; SfM's errors are correlated over frames, so at the
// lengths that matter they are larger (phones D1/D5: sigma^2 2-4e-3 and about 1e-3 units^2 from
// every length of 0.07-0.3 s alike, against 4.8e-4 and 2.7e-4 from fourth differences; the
// scale at the 0.3 s rows then came out 2-3 % low, its bias predicted 0.3-0.4 %). So
// s(m) = a - c g(m) is fitted over the lengths, weighted by their sigmas, and sigma^2 = c / a.
// Lengths attenuated by more than half are left out (refitted once): there the first-order
// model is poor, and correlated noise is smaller at short lags than at long ones. 0 when the
// slope is not positive beyond 3 of its sigmas (white noise: the fourth differences' value
// stands) or fewer than three lengths remain.
double attenuation_noise_variance(const std::vector<LengthFit>& fits) {
  auto g = [](const LengthFit& f) { return f.noise_lambda_per_var / f.total_lambda; };
  std::vector<char> use(fits.size(), 1);
  double sigma2 = 0;
  for (int pass = 0; pass < 2; ++pass) {
    Eigen::Matrix2d N = Eigen::Matrix2d::Zero();
    Eigen::Vector2d rhs = Eigen::Vector2d::Zero();
    int n = 0;
    for (size_t k = 0; k < fits.size(); ++k) {
      const LengthFit& f = fits[k];
      if (!use[k] || !(f.sigma_s > 0) || !(f.total_lambda > 0)) continue;
      const Eigen::Vector2d j(1.0, -g(f));
      const double w = 1.0 / (f.sigma_s * f.sigma_s);
      N += w * j * j.transpose();
      rhs += w * j * f.s_fit;
      ++n;
    }
    const Eigen::LDLT<Eigen::Matrix2d> ldlt(N);
    if (n < 3 || ldlt.info() != Eigen::Success) return 0.0;
    const Eigen::Vector2d x = ldlt.solve(rhs);  // [a, c]
    const double sigma_c = std::sqrt(std::max(0.0, ldlt.solve(Eigen::Vector2d(0, 1))(1)));
    if (!(x(0) > 0) || !(x(1) > 3 * sigma_c)) return 0.0;
    sigma2 = x(1) / x(0);
    for (size_t k = 0; k < fits.size(); ++k)
      use[k] = fits[k].total_lambda > 0 && g(fits[k]) * sigma2 <= 0.5;
  }
  return sigma2;
}

// Errors in variables attenuate a fit: E[x_fit] = (1 - a) x, a = noise variance / total variance
// of its regressor (add_regressor_noise). The bias is a x = a / (1 - a) x_fit: the fitted value is
// the attenuated one, so a x_fit alone would shrink with the fit itself (1 pose step at 30 Hz with
// 0.6 deg of orientation noise per pose and slow motion: a ~ 1, the lever arm fitted at 1.2 mm
// against 69 mm, and a x_fit = 1.2 mm let that length win; step 2 then put the lever arm at 3 mm
// and R_imu_cam 1.3 deg off at 11 sigma, status ok: tools/any_rig/promise_audit.py --hard --metric
// --seed 5, recordings 7 and 9). Infinite at a >= 1: the rows cannot determine it.
double attenuation_bias(double a) { return a < 1 ? a / (1 - a) : HUGE_VAL; }

// Each fit's errors-in-variables bias joins its sigma in quadrature: score =
// hypot(sigma_scale_rel, bias_scale_rel) with free scale, else hypot(sigma_p, bias_p). The lowest
// finite score wins.
void score_candidates(std::vector<LengthFit>& fits, bool free_scale, double sigma_P, double pose_rotation_noise_rad,
                      Step2Interval& out) {
  double best = HUGE_VAL;
  for (LengthFit& f : fits) {
    IntervalCandidate& c = f.c;
    const double bias_scale_rel =
        f.total_lambda > 0 ? attenuation_bias(f.noise_lambda_per_var * sigma_P * sigma_P / f.total_lambda) : HUGE_VAL;
    const double bias_phi_rel =
        f.total_phi > 0
            ? attenuation_bias(f.noise_phi_per_var * pose_rotation_noise_rad * pose_rotation_noise_rad / f.total_phi)
            : HUGE_VAL;
    c.bias_p_m = std::isfinite(bias_phi_rel) ? bias_phi_rel * f.p_fit_norm : HUGE_VAL;
    c.bias_scale_rel = free_scale ? bias_scale_rel : 0.0;
    out.candidates.push_back(c);
    const double score =
        free_scale ? std::hypot(c.sigma_scale_rel, c.bias_scale_rel) : std::hypot(c.sigma_p_m, c.bias_p_m);
    if (std::isfinite(score) && score < best) {
      best = score;
      out.poses_per_interval = c.poses_per_interval;
      out.length_s = c.length_s;
    }
  }
  // No length determines it: the longest, whose motion is largest against the noise.
  if (!std::isfinite(best) && !out.candidates.empty()) {
    out.poses_per_interval = out.candidates.back().poses_per_interval;
    out.length_s = out.candidates.back().length_s;
  }
}

}  // namespace

Step2Interval choose_step2_interval(const std::vector<TranslationInterval>& iv, const std::vector<size_t>& pose_i,
                                    const std::vector<size_t>& pose_j, const Eigen::Quaterniond& q_imu_cam, double s0,
                                    bool free_scale, double pose_position_noise, double pose_rotation_noise_rad,
                                    double step_s, double configured_s) {
  Step2Interval out;
  if (!(step_s > 0)) return out;
  if (configured_s >= 0) {
    out.configured = true;
    out.poses_per_interval =
        configured_s > 0 ? static_cast<size_t>(std::max(1.0, std::round(configured_s / step_s))) : 1;
    out.length_s = static_cast<double>(out.poses_per_interval) * step_s;
    return out;
  }
  std::vector<LengthFit> fits;
  const CameraImuRotations rotations = camera_imu_rotations(iv, q_imu_cam);
  for (size_t m = 1; static_cast<double>(m) * step_s <= kMaxWindowS; m = m < 4 ? m + 1 : m + m / 2) {
    const std::vector<FrameTriplet> rows = frame_triplets(iv, pose_i, pose_j, rotations, 0.0, m);
    if (rows.size() < kMinTriplets) break;
    LengthFit f;
    if (fit_length(rows, m, step_s, s0, free_scale, f)) fits.push_back(f);
  }
  // The position noise is the fourth-difference one, or with free scale the larger one that the
  // scale's attenuation over the lengths shows (correlated noise). (Bounding it by the shortest
  // rows' scatter, like the rotation noise by step 1's residuals, made the phones' SfM choose
  // 67-133 ms rows and their scale 4-5 % off: their noise is correlated, larger at longer lags
  // than the white part the shortest rows show.)
  out.pose_position_noise = pose_position_noise;
  out.pose_position_noise_attenuation = free_scale ? std::sqrt(attenuation_noise_variance(fits)) : 0.0;
  const double sigma_P = std::max(pose_position_noise, out.pose_position_noise_attenuation);
  score_candidates(fits, free_scale, sigma_P, pose_rotation_noise_rad, out);
  if (out.candidates.empty()) {
    out.poses_per_interval = 1;
    out.length_s = step_s;
  }
  return out;
}

}  // namespace camimu
