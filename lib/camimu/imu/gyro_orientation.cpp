#include "camimu/imu/gyro_orientation.hpp"

#include <algorithm>

#include "camimu/core/parallel.hpp"
#include "camimu/lie/so3.hpp"

namespace camimu {

using Eigen::Quaterniond;
using Eigen::Vector3d;

Vector3d GyroOrientation::step_phi(size_t k) const {
  const std::vector<ImuSample>& s = *imu;
  if (k + 1 >= s.size()) return Vector3d::Zero();
  const double dt = 1e-9 * static_cast<double>(s[k + 1].t_ns - s[k].t_ns);
  return (0.5 * (s[k].gyro_radps + s[k + 1].gyro_radps) - bias_radps) * dt;
}

size_t GyroOrientation::gaps_before(size_t k) const {
  return static_cast<size_t>(std::lower_bound(gap_steps.begin(), gap_steps.end(), k) - gap_steps.begin());
}

GyroOrientation integrate_gyro_orientation(const std::vector<ImuSample>& imu, const Vector3d& bias_radps,
                                           int64_t max_step_ns, int threads) {
  GyroOrientation g;
  g.imu = &imu;
  g.bias_radps = bias_radps;
  const size_t n = imu.size();
  if (n == 0) return g;
  g.gamma.resize(n);
  for (size_t k = 0; k + 1 < n; ++k)
    if (imu[k + 1].t_ns - imu[k].t_ns > max_step_ns) g.gap_steps.push_back(k);
  // Chunk c holds samples [begin_c, end_c): Gamma relative to its first sample, then (second
  // pass) premultiplied by start[c], the orientation at that sample.
  const int t = useful_threads(threads, n, 1 << 16);
  std::vector<Quaterniond> last(static_cast<size_t>(t), Quaterniond::Identity());
  parallel_chunks(n, t, [&](size_t c, size_t begin, size_t end) {
    Quaterniond q = Quaterniond::Identity();
    for (size_t k = begin; k < end; ++k) {
      g.gamma[k] = q;
      q = (q * lie::exp_q(g.step_phi(k))).normalized();  // into the next chunk's first sample
    }
    last[c] = q;
  });
  std::vector<Quaterniond> start(static_cast<size_t>(t), Quaterniond::Identity());
  for (size_t c = 1; c < start.size(); ++c) start[c] = (start[c - 1] * last[c - 1]).normalized();
  if (t > 1)
    parallel_chunks(n, t, [&](size_t c, size_t begin, size_t end) {
      if (c == 0) return;
      for (size_t k = begin; k < end; ++k) g.gamma[k] = start[c] * g.gamma[k];
    });
  return g;
}

}  // namespace camimu
