// How much time-correlated residuals inflate each parameter's sigma.
//
// Real trajectories (VIO drift, mocap filtering, SfM smoothing) and unmodelled IMU bias drift
// leave the residuals correlated in time, while the information matrix counts each interval as
// independent. What matters for a parameter is not the residuals' own correlation but that of
// its score, the per-interval gradient s_k = (J_k^T psi(r_k))_i (r_k whitened, psi the robust
// loss's clipping, J_k the tangent Jacobian): the motion decorrelates the score of R_imu_cam or
// the lever arm even where a bias drift makes the residuals themselves smooth. The long-run
// variance of sum_k s_k is tau_i times its independent value, with tau_i the integrated
// autocorrelation time of the score series:
//   rho(l) = sum_k s_k s_{k+l} / sum_k s_k^2   (mean-removed),   tau = 1 + 2 sum_{l=1}^{M} rho(l),
// M by Sokal's automatic window (the smallest lag with M >= 5 tau(M), at most N / 4). This is the
// diagonal of the sandwich (HAC) covariance in the parameters' own scale: sigma_i <- sigma_i
// sqrt(tau_i), tau_i >= 1 (never shrunk).
#pragma once
#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace camimu {

// tau of one scalar series (1 for fewer than 8 values).
double integrated_autocorrelation_time(const std::vector<double>& series);

// Accumulates per-interval scores and names their components.
struct ScoreSeries {
  std::vector<std::string> names;       // one per column
  std::vector<Eigen::VectorXd> scores;  // time order

  // Adds J^T psi(r): r whitened, clipped to norm `clip` (Huber's psi; clip <= 0: none).
  void add(const Eigen::MatrixXd& J, const Eigen::VectorXd& r, double clip);
  // tau per name (only those in `only`, when given).
  std::map<std::string, double> correlation_times(const std::vector<std::string>& only = {}) const;
};

}  // namespace camimu
