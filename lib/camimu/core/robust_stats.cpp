#include "camimu/core/robust_stats.hpp"

#include <algorithm>
#include <cmath>

namespace camimu {

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

double robust_axis_variance(const std::vector<Eigen::Vector3d>& e) {
  constexpr double kMadToSigma = 1.4826;
  double var = 0;
  std::vector<double> x(e.size());
  for (int a = 0; a < 3; ++a) {
    for (size_t k = 0; k < e.size(); ++k) x[k] = std::abs(e[k](a));
    var += std::pow(kMadToSigma * median(x), 2);
  }
  return var / 3.0;
}

}  // namespace camimu
