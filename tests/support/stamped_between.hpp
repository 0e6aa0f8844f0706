// The part of a stamped stream (IMU samples or poses) between two instants: a recording whose IMU
// starts late or stops early, or streams that overlap only in part.
#pragma once
#include <cstdint>
#include <vector>

namespace camimu::test {

// The elements whose t_ns lies in [t0_ns + from_s, t0_ns + to_s), in order.
template <class Stamped>
std::vector<Stamped> stamped_between(const std::vector<Stamped>& v, int64_t t0_ns, double from_s, double to_s) {
  std::vector<Stamped> out;
  for (const Stamped& x : v) {
    const double t = 1e-9 * static_cast<double>(x.t_ns - t0_ns);
    if (t >= from_s && t < to_s) out.push_back(x);
  }
  return out;
}

}  // namespace camimu::test
