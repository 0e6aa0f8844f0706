#include "camimu/calib/step2_interval.hpp"

#include <algorithm>
#include <cmath>

namespace camimu {

Step2Interval choose_step2_interval(double sigma_p, double sigma_a, double step_s, double configured_s) {
  Step2Interval out;
  if (!(step_s > 0)) return out;
  double L = configured_s;
  if (configured_s > 0) {
    out.configured = true;
  } else if (configured_s < 0 && sigma_p > 0 && sigma_a > 0) {
    L = std::cbrt(3.0 * sigma_p * sigma_p / (sigma_a * sigma_a));
    out.optimal_s = L;
  } else {
    L = step_s;
  }
  out.poses_per_interval = static_cast<size_t>(std::max(1.0, std::round(L / step_s)));
  out.length_s = static_cast<double>(out.poses_per_interval) * step_s;
  return out;
}

}  // namespace camimu
