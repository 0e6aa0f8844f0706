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
  std::sort(n.begin(), n.end());
  s.mean = sum / n.size();
  s.rms = std::sqrt(sum_sq / n.size());
  s.median = n.size() % 2 ? n[n.size() / 2] : 0.5 * (n[n.size() / 2 - 1] + n[n.size() / 2]);
  s.p95 = n[std::min(n.size() - 1, static_cast<size_t>(std::ceil(0.95 * n.size())) - 1)];
  s.max = n.back();
  return s;
}

Eigen::Vector3d axis_rms(const std::vector<Eigen::Vector3d>& residuals, double unit_factor) {
  Eigen::Vector3d acc = Eigen::Vector3d::Zero();
  for (const auto& r : residuals) acc += (r * unit_factor).cwiseAbs2();
  if (!residuals.empty()) acc /= static_cast<double>(residuals.size());
  return acc.cwiseSqrt();
}

}  // namespace camimu
