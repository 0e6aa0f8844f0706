#include "camimu/calib/residual_correlation.hpp"

#include <algorithm>

#include "camimu/core/fft.hpp"

namespace camimu {

namespace {

// c[i] = sum_k s_k s_{k+l+i} for i < count (count <= 4), each summed over k in increasing order,
// so each has the bits it has when summed alone. Four lags at once share the loads of s_k and keep
// four additions in flight: 3x faster than one lag at a time over 3 637 values (MH_01's rows;
// 8 series of 100 lags, 1.8 ms against 0.6 ms).
void direct_lags(const std::vector<double>& s, size_t l, size_t count, double c[4]) {
  const size_t n = s.size();
  const double* v = s.data();
  c[0] = c[1] = c[2] = c[3] = 0;
  const size_t common = n - (l + count - 1);  // every k below is in range for all the lags
  if (count == 4) {
    for (size_t k = 0; k < common; ++k) {
      const double a = v[k];
      const double* w = v + k + l;
      c[0] += a * w[0];
      c[1] += a * w[1];
      c[2] += a * w[2];
      c[3] += a * w[3];
    }
  } else {
    for (size_t k = 0; k < common; ++k)
      for (size_t i = 0; i < count; ++i) c[i] += v[k] * v[k + l + i];
  }
  for (size_t i = 0; i < count; ++i)
    for (size_t k = common; k + l + i < n; ++k) c[i] += v[k] * v[k + l + i];
}

}  // namespace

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
  // four at a time (direct_lags), then all at once by FFT. Measured at 10^5 intervals: a direct
  // lag costs ~0.1 ms, the FFT ~30 ms, so beyond ~300 lags the FFT is cheaper; without it a
  // series at tau ~ 2000 took 0.5 s.
  constexpr size_t kDirectLags = 256;
  std::vector<double> c;  // c[l + n - 1], once computed by FFT
  double tau = 1.0;
  double direct[4];  // the direct sums of lags l0 .. l0 + 3, l0 = 1, 5, 9, ...
  for (size_t l = 1; l <= n / 4; ++l) {
    double cl = 0;
    if (l <= kDirectLags) {
      if ((l - 1) % 4 == 0) direct_lags(s, l, std::min<size_t>(4, std::min(kDirectLags, n / 4) - l + 1), direct);
      cl = direct[(l - 1) % 4];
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
