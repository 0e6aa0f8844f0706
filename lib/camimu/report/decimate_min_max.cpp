// Min/max decimation of report.html's series (declared in html_report.hpp).
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "camimu/report/html_report.hpp"

namespace camimu {

Decimated decimate_min_max(const std::vector<double>& x, const std::vector<std::vector<double>>& series,
                           size_t buckets) {
  Decimated d;
  const size_t n = x.size();
  if (buckets == 0 || n <= 2 * buckets || !(x.back() > x.front())) {
    d.x = x;
    d.series = series;
    return d;
  }
  d.series.resize(series.size());
  const double x0 = x.front(), span = x.back() - x.front();
  size_t i = 0;
  while (i < n) {
    const size_t b = std::min(buckets - 1, static_cast<size_t>((x[i] - x0) / span * static_cast<double>(buckets)));
    size_t e = i + 1;
    while (e < n && std::min(buckets - 1, static_cast<size_t>((x[e] - x0) / span * static_cast<double>(buckets))) == b)
      ++e;
    // Bucket [i, e): two points, at its first and last x.
    d.x.push_back(x[i]);
    d.x.push_back(x[e - 1]);
    for (size_t s = 0; s < series.size(); ++s) {
      const auto& v = series[s];
      size_t lo = n, hi = n;
      for (size_t k = i; k < e && k < v.size(); ++k) {
        if (!std::isfinite(v[k])) continue;
        if (lo == n || v[k] < v[lo]) lo = k;
        if (hi == n || v[k] > v[hi]) hi = k;
      }
      if (lo == n) {
        d.series[s].push_back(std::numeric_limits<double>::quiet_NaN());
        d.series[s].push_back(std::numeric_limits<double>::quiet_NaN());
      } else {
        d.series[s].push_back(v[std::min(lo, hi)]);
        d.series[s].push_back(v[std::max(lo, hi)]);
      }
    }
    i = e;
  }
  return d;
}

}  // namespace camimu
