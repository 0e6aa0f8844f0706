#include "camimu/calib/step2_intrinsics.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "camimu/core/log.hpp"

namespace camimu {

namespace {

// Resolution of t_a and the observable bounds of analysis/observability.hpp (the defaults there:
// sigma <= 10 resolutions, normalised score >= 1e-2).
constexpr double kAccelScaleResolution = 1e-3;
constexpr double kObservableResolutions = 10.0;
constexpr double kWeakScore = 1e-2;

struct Marginal {
  double sigma = 0, score = 0;
};

// 1-sigma and normalised score of coordinate i of H (pseudo-inverse of the Jacobi-scaled H,
// eigenvalues below 1e-12 of the largest dropped, as an undetermined direction).
Marginal marginal(const Eigen::MatrixXd& H, double f, Eigen::Index i) {
  const Eigen::Index n = H.rows();
  Eigen::VectorXd d(n);
  for (Eigen::Index k = 0; k < n; ++k) d(k) = H(k, k) > 0 ? 1.0 / std::sqrt(H(k, k)) : 0.0;
  const Eigen::MatrixXd S = d.asDiagonal() * H * d.asDiagonal();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(S);
  const Eigen::VectorXd& lambda = eig.eigenvalues();
  const double lmax = lambda.maxCoeff();
  double inv_ii = 0;  // (S^+)_ii
  for (Eigen::Index k = 0; k < n; ++k) {
    if (!(lambda(k) > 1e-12 * lmax)) {
      if (std::abs(eig.eigenvectors()(i, k)) > 1e-6) return {1e300, 0.0};  // i along a null direction
      continue;
    }
    inv_ii += eig.eigenvectors()(i, k) * eig.eigenvectors()(i, k) / lambda(k);
  }
  if (!(H(i, i) > 0)) return {1e300, 0.0};
  Marginal m;
  m.sigma = std::sqrt(f * inv_ii) * d(i);
  m.score = 1.0 / inv_ii;  // 1 / (H_ii (H^-1)_ii) = 1 / (S^-1)_ii
  return m;
}

bool determined(const Marginal& m) {
  return m.sigma <= kObservableResolutions * kAccelScaleResolution && m.score >= kWeakScore;
}

std::string percent(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.2g %%", 100.0 * x);
  return b;
}

}  // namespace

AccelScaleChoice choose_accel_scale(Step2Solve& s) {
  const SolverOptions saved = s.options;
  s.options.estimate_accel_scale = {true, true, true};
  s.options.accel_scale_isotropic = false;
  const std::vector<GlobalBlock> global = step2_global_blocks(s);
  const Information info = information_of(s, global, s.iv, s.v, nullptr);
  s.options = saved;

  const int dof = info.num_residuals - info.num_parameters;
  const double f = dof > 0 ? std::max(1.0, info.weighted_sum_sq / dof) : 1.0;
  std::array<Eigen::Index, 3> col = {-1, -1, -1};
  for (size_t k = 0; k < info.names.size(); ++k)
    for (int a = 0; a < 3; ++a)
      if (info.names[k] == std::string("accel_scale.") + "xyz"[a]) col[static_cast<size_t>(a)] = static_cast<Eigen::Index>(k);
  AccelScaleChoice c;
  bool every_axis = true;
  for (size_t a = 0; a < 3; ++a) {
    const Marginal m = marginal(info.H, f, col[a]);
    c.sigma_per_axis[a] = m.sigma;
    every_axis = every_axis && determined(m);
  }
  // Common factor: the three t_a columns summed into one (J T, T the map t -> t (1, 1, 1)).
  const Eigen::Index n = info.H.rows();
  Eigen::MatrixXd T = Eigen::MatrixXd::Zero(n, n - 2);
  Eigen::Index j = 0;
  for (Eigen::Index k = 0; k < n; ++k)
    if (k != col[0] && k != col[1] && k != col[2]) T(k, j++) = 1.0;
  for (size_t a = 0; a < 3; ++a) T(col[a], n - 3) = 1.0;
  const Eigen::MatrixXd H_common = T.transpose() * info.H * T;
  const Marginal common = marginal(H_common, f, n - 3);
  c.sigma_common = common.sigma;

  const std::string sig = "predicted 1-sigma per axis " + percent(c.sigma_per_axis[0]) + ", " +
                          percent(c.sigma_per_axis[1]) + ", " + percent(c.sigma_per_axis[2]) + "; common factor " +
                          percent(c.sigma_common);
  if (every_axis) {
    c.axes = {true, true, true};
    c.note = "auto: accelerometer scale estimated per axis (" + sig + ", each determined to 1 %)";
  } else if (determined(common)) {
    c.axes = {true, true, true};
    c.isotropic = true;
    c.note = "auto: one accelerometer scale factor for all axes (" + sig +
             "): the motion determines the common factor to 1 % but not every axis";
  } else {
    c.note = "auto: accelerometer scale held at 1 (" + sig + "): the motion does not determine it to 1 %";
  }
  return c;
}

void apply_accel_scale_choice(const AccelScaleChoice& c, Step2Solve& s, Step2Result& out) {
  s.options.estimate_accel_scale = c.axes;
  s.options.accel_scale_isotropic = c.isotropic;
  if (!s.options.any_accel_scale()) s.options.accel_bias_prior_sigma_mps2 = 0.0;
  out.accel_scale_decision = c.note;
  if (s.options.any_accel_scale()) log::info("imu intrinsics " + c.note);
  else log::warn("imu intrinsics " + c.note);
}

}  // namespace camimu
