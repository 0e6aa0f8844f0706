#include "camimu/calib/step2_interval.hpp"

#include <algorithm>
#include <cmath>

#include "camimu/calib/frame_triplets.hpp"
#include "camimu/core/robust_stats.hpp"

namespace camimu {
namespace {

constexpr double kMaxWindowS = 2.0;     // longer windows: IMU bias drift dominates (and few rows)
constexpr size_t kMinTriplets = 30;

}  // namespace

Step2Interval choose_step2_interval(const std::vector<TranslationInterval>& iv, const std::vector<size_t>& pose_i,
                                    const std::vector<size_t>& pose_j, const Eigen::Quaterniond& q_imu_cam, double s0,
                                    bool free_scale, double pose_position_noise, double pose_rotation_noise_rad,
                                    double step_s, double configured_s) {
  Step2Interval out;
  if (!(step_s > 0)) return out;
  if (configured_s >= 0) {
    out.configured = true;
    out.poses_per_interval = configured_s > 0 ? static_cast<size_t>(std::max(1.0, std::round(configured_s / step_s))) : 1;
    out.length_s = static_cast<double>(out.poses_per_interval) * step_s;
    return out;
  }
  const int n = free_scale ? 7 : 6;  // [s], p (3), g (3)
  const int cp = free_scale ? 1 : 0;
  double best = HUGE_VAL;
  struct Fit {
    IntervalCandidate c;
    double V = 0, p_fit_norm = 0;
    double noise_lambda_per_var = 0, total_lambda = 0, noise_phi_per_var = 0, total_phi = 0;
  };
  std::vector<Fit> fits;
  for (size_t m = 1; static_cast<double>(m) * step_s <= kMaxWindowS; m = m < 4 ? m + 1 : m + m / 2) {
    const std::vector<FrameTriplet> rows = frame_triplets(iv, pose_i, pose_j, q_imu_cam, 0.0, m);
    if (rows.size() < kMinTriplets) break;
    // Each length is fitted on its own rows (least squares, then once more without the rows
    // beyond the chi^2_3 1e-6 quantile of the first fit's robust scatter): judged at a start
    // fitted elsewhere, long windows would show that start's own error (it grows as L^2 through
    // lambda and L^3 through beta) instead of their noise.
    std::vector<Eigen::Matrix<double, 3, Eigen::Dynamic>> J(rows.size(), Eigen::Matrix<double, 3, Eigen::Dynamic>(3, n));
    std::vector<Eigen::Vector3d> b(rows.size());
    for (size_t k = 0; k < rows.size(); ++k) {
      const FrameTriplet& t = rows[k];
      b[k] = t.gamma;
      if (free_scale) J[k].col(0) = t.lambda;
      else b[k] -= t.lambda * s0;
      J[k].block<3, 3>(0, cp) = t.Phi;
      J[k].block<3, 3>(0, cp + 3) = t.beta;
    }
    std::vector<char> use(rows.size(), 1);
    double V = 0, p_fit_norm = 0;
    Eigen::MatrixXd N;
    bool ok = true;
    for (int pass = 0; pass < 2 && ok; ++pass) {
      N = Eigen::MatrixXd::Zero(n, n);
      Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n);
      for (size_t k = 0; k < rows.size(); ++k)
        if (use[k]) {
          N += J[k].transpose() * J[k];
          rhs += J[k].transpose() * b[k];
        }
      const Eigen::LDLT<Eigen::MatrixXd> ldlt(N);
      if (ldlt.info() != Eigen::Success) {
        ok = false;
        break;
      }
      const Eigen::VectorXd x = ldlt.solve(rhs);
      p_fit_norm = x.segment<3>(cp).norm();
      std::vector<Eigen::Vector3d> used_residuals;
      std::vector<double> sq(rows.size());
      for (size_t k = 0; k < rows.size(); ++k) {
        const Eigen::Vector3d r = J[k] * x - b[k];
        sq[k] = r.squaredNorm();
        if (use[k]) used_residuals.push_back(r);
      }
      V = robust_axis_variance(used_residuals);
      for (size_t k = 0; k < rows.size(); ++k) use[k] = sq[k] <= 30.66 * V;
    }
    if (!ok || !(V > 0)) continue;
    const Eigen::LDLT<Eigen::MatrixXd> ldlt(N);
    if (ldlt.info() != Eigen::Success) continue;
    const Eigen::MatrixXd C = V * ldlt.solve(Eigen::MatrixXd::Identity(n, n));
    // Errors in the regressors (the noisy poses inside lambda and Phi) bias a least-squares fit
    // towards zero by about noise variance / total variance of the regressor; with white pose
    // noise sigma_P (units) and sigma_R (rad) per axis, lambda and each column of Phi carry
    // noise of variance sigma^2 (t12^2 + (t12 + t23)^2 + t23^2) per axis. The relative bias times
    // the fitted value adds to the predicted sigma in quadrature (below, once sigma_P is known).
    Fit f;
    for (const FrameTriplet& t : rows) {
      const double k2 = t.t12 * t.t12 + (t.t12 + t.t23) * (t.t12 + t.t23) + t.t23 * t.t23;
      f.noise_lambda_per_var += 3 * k2;
      f.total_lambda += t.lambda.squaredNorm();
      f.noise_phi_per_var += 9 * k2;
      f.total_phi += t.Phi.squaredNorm();
    }
    f.p_fit_norm = p_fit_norm;
    f.V = V;
    IntervalCandidate& c = f.c;
    c.poses_per_interval = m;
    c.length_s = static_cast<double>(m) * step_s;
    c.triplets = rows.size();
    c.row_sigma = std::sqrt(V);
    c.sigma_p_m = std::sqrt(std::max(0.0, C.block<3, 3>(cp, cp).trace()));
    c.sigma_scale_rel = free_scale && s0 > 0 ? std::sqrt(std::max(0.0, C(0, 0))) / s0 : 0.0;
    fits.push_back(f);
  }
  // The position noise stays the fourth-difference one. (Bounding it by the shortest rows'
  // scatter, like the rotation noise by step 1's residuals, made the phones' SfM choose 67-133 ms
  // rows and their scale 4-5 % off: their noise is correlated, larger at longer lags than the
  // white part the shortest rows show.)
  const double sigma_P = pose_position_noise;
  out.pose_position_noise = sigma_P;
  for (Fit& f : fits) {
    IntervalCandidate& c = f.c;
    const double bias_scale_rel = f.total_lambda > 0 ? std::min(1.0, f.noise_lambda_per_var * sigma_P * sigma_P / f.total_lambda) : 1.0;
    const double bias_phi_rel =
        f.total_phi > 0 ? std::min(1.0, f.noise_phi_per_var * pose_rotation_noise_rad * pose_rotation_noise_rad / f.total_phi) : 1.0;
    c.bias_p_m = bias_phi_rel * f.p_fit_norm;
    c.bias_scale_rel = free_scale ? bias_scale_rel : 0.0;
    out.candidates.push_back(c);
    const double score = free_scale ? std::hypot(c.sigma_scale_rel, c.bias_scale_rel) : std::hypot(c.sigma_p_m, c.bias_p_m);
    if (std::isfinite(score) && score < best) {
      best = score;
      out.poses_per_interval = c.poses_per_interval;
      out.length_s = c.length_s;
    }
  }
  if (out.candidates.empty()) {
    out.poses_per_interval = 1;
    out.length_s = step_s;
  }
  return out;
}

}  // namespace camimu
