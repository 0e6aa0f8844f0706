#include "camimu/core/residual_stats.hpp"

#include <algorithm>
#include <cmath>

namespace camimu {

ResidualStats norm_statistics(const std::vector<Eigen::Vector3d>& residuals, double unit_factor) {
  ResidualStats s;
  s.count = residuals.size();
  if (residuals.empty()) return s;
  std::vector<double> n;
  n.reserve(residuals.size());
  double sum = 0, sum_sq = 0;
  for (const auto& r : residuals) {
    const double v = r.norm() * unit_factor;
    n.push_back(v);
    sum += v;
    sum_sq += v * v;
  }
  s.mean = sum / n.size();
  s.rms = std::sqrt(sum_sq / n.size());
  // Order statistics by selection, not a full sort (the same values; 1 h at 30 Hz: 108 k norms).
  // k-th smallest: nth_element at k; the largest of the elements before it is the (k-1)-th.
  auto kth = [&n](size_t k) {
    std::nth_element(n.begin(), n.begin() + static_cast<long>(k), n.end());
    return n[k];
  };
  const size_t mid = n.size() / 2;
  const double upper = kth(mid);
  s.median = n.size() % 2 ? upper : 0.5 * (*std::max_element(n.begin(), n.begin() + static_cast<long>(mid)) + upper);
  s.p95 = kth(std::min(n.size() - 1, static_cast<size_t>(std::ceil(0.95 * n.size())) - 1));
  s.max = *std::max_element(n.begin(), n.end());
  return s;
}

Eigen::Vector3d axis_rms(const std::vector<Eigen::Vector3d>& residuals, double unit_factor) {
  Eigen::Vector3d acc = Eigen::Vector3d::Zero();
  for (const auto& r : residuals) acc += (r * unit_factor).cwiseAbs2();
  if (!residuals.empty()) acc /= static_cast<double>(residuals.size());
  return acc.cwiseSqrt();
}

}  // namespace camimu
