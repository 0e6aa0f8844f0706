#include "camimu/calib/residual_correlation.hpp"

#include <algorithm>

#include "camimu/core/fft.hpp"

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
  // The lag sums c(l) = sum_k s_k s_{k+l}: directly for the first lags (most series stop there),
  // then all at once by FFT. Measured at 10^5 intervals: a direct lag costs ~0.1 ms, the FFT
  // ~30 ms, so beyond ~300 lags the FFT is cheaper; without it a series at tau ~ 2000 took 0.5 s.
  constexpr size_t kDirectLags = 256;
  std::vector<double> c;  // c[l + n - 1], once computed by FFT
  double tau = 1.0;
  for (size_t l = 1; l <= n / 4; ++l) {
    double cl = 0;
    if (l <= kDirectLags) {
      for (size_t k = 0; k + l < n; ++k) cl += s[k] * s[k + l];
    } else {
      if (c.empty()) {
        const Spectrum f = fft_of(s, next_power_of_two(2 * n));
        c = cross_correlation(f, f, n, n);
      }
      cl = c[l + n - 1];
    }
    tau += 2.0 * cl / c0;  // normalised by N (the biased estimator): its tail is damped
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

std::map<std::string, double> ScoreSeries::correlation_times(const std::vector<std::string>& only) const {
  std::map<std::string, double> out;
  for (size_t i = 0; i < names.size(); ++i) {
    if (!only.empty() && std::find(only.begin(), only.end(), names[i]) == only.end()) continue;
    std::vector<double> x;
    x.reserve(scores.size());
    for (const auto& s : scores) x.push_back(s(static_cast<Eigen::Index>(i)));
    out[names[i]] = integrated_autocorrelation_time(x);
  }
  return out;
}

}  // namespace camimu
