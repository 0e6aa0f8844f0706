#include "camimu/calib/residual_correlation.hpp"

#include <algorithm>

namespace camimu {

double integrated_autocorrelation_time(const std::vector<double>& in) {
  const size_t n = in.size();
  if (n < 8) return 1.0;
  double mean = 0;
  for (double x : in) mean += x;
  mean /= static_cast<double>(n);
  std::vector<double> s(n);
  for (size_t k = 0; k < n; ++k) s[k] = in[k] - mean;
  double c0 = 0;
  for (double x : s) c0 += x * x;
  if (!(c0 > 0)) return 1.0;
  double tau = 1.0;
  for (size_t l = 1; l <= n / 4; ++l) {
    double c = 0;
    for (size_t k = 0; k + l < n; ++k) c += s[k] * s[k + l];
    tau += 2.0 * c / c0;  // normalised by N (the biased estimator): its tail is damped
    if (static_cast<double>(l) >= 5.0 * tau) break;
  }
  return std::max(1.0, tau);
}

void ScoreSeries::add(const Eigen::MatrixXd& J, const Eigen::VectorXd& r_in, double clip) {
  Eigen::VectorXd r = r_in;
  const double norm = r.norm();
  if (clip > 0 && norm > clip) r *= clip / norm;
  scores.emplace_back(J.transpose() * r);
}

std::map<std::string, double> ScoreSeries::correlation_times() const {
  std::map<std::string, double> out;
  for (size_t i = 0; i < names.size(); ++i) {
    std::vector<double> x;
    x.reserve(scores.size());
    for (const auto& s : scores) x.push_back(s(static_cast<Eigen::Index>(i)));
    out[names[i]] = integrated_autocorrelation_time(x);
  }
  return out;
}

}  // namespace camimu
