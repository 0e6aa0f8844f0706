// Noise-free, bias-free IMU readings integrate back to the trajectory they were generated from.
#include <gtest/gtest.h>

#include "camimu/lie/so3.hpp"
#include "camimu/sim/body_state.hpp"
#include "camimu/sim/simulate.hpp"
#include "sim_test_util.hpp"

namespace camimu::sim {
namespace {

struct State {
  Eigen::Quaterniond q;  // R_world_imu
  Eigen::Vector3d v, p;
};
struct Rate {
  Eigen::Vector4d dq;  // d/dt of q's coefficients (x, y, z, w)
  Eigen::Vector3d dv, dp;
};

// q' = 1/2 q (x) [omega, 0];  v' = R f + g;  p' = v.
Rate rate(const State& s, const ImuSample& m, const Eigen::Vector3d& g) {
  Eigen::Quaterniond w(0.0, m.gyro_radps.x(), m.gyro_radps.y(), m.gyro_radps.z());
  Rate r;
  r.dq = 0.5 * (s.q * w).coeffs();
  r.dv = s.q.normalized() * m.accel_mps2 + g;
  r.dp = s.v;
  return r;
}

State step(const State& s, const Rate& r, double h) {
  State o;
  o.q.coeffs() = s.q.coeffs() + h * r.dq;
  o.v = s.v + h * r.dv;
  o.p = s.p + h * r.dp;
  return o;
}

class ImuIntegration : public ::testing::TestWithParam<std::string> {};

// RK4 over pairs of 2 kHz samples: samples 2j, 2j+1, 2j+2 are the start, midpoint and end of a
// 1 ms step. RK4's global error is O(h^4) ~ 1e-12 times derivatives of order 10-100, so over 5 s
// the drift stays below ~1e-9; the bounds 1e-7 rad / 1e-6 m / 1e-6 m/s leave a wide margin while
// still catching any model inconsistency (a wrong J_r or a missing term gives errors > 1e-3).
TEST_P(ImuIntegration, Rk4ReproducesTrajectory) {
  SimConfig c = test::noise_free(GetParam(), 5.0);
  c.imu.rate_hz = 2000.0;
  const SimDataset d = simulate(c);
  const Eigen::Vector3d g = gravity_world_mps2(c);
  const BodyState s0 = body_state(c, 0.0);
  State s{Eigen::Quaterniond(s0.R_world_imu), s0.v_world_mps, s0.p_world_imu_m};
  const auto& m = d.imu.samples;
  const double h = 2.0 / c.imu.rate_hz;
  for (size_t j = 0; j + 2 < m.size(); j += 2) {
    const Rate k1 = rate(s, m[j], g);
    const Rate k2 = rate(step(s, k1, h / 2), m[j + 1], g);
    const Rate k3 = rate(step(s, k2, h / 2), m[j + 1], g);
    const Rate k4 = rate(step(s, k3, h), m[j + 2], g);
    s.q.coeffs() += h / 6 * (k1.dq + 2 * k2.dq + 2 * k3.dq + k4.dq);
    s.q.normalize();
    s.v += h / 6 * (k1.dv + 2 * k2.dv + 2 * k3.dv + k4.dv);
    s.p += h / 6 * (k1.dp + 2 * k2.dp + 2 * k3.dp + k4.dp);
    const BodyState truth = body_state(c, static_cast<double>(m[j + 2].t_ns - c.imu.start_ns) * 1e-9);
    if ((j + 2) % 2000 == 0 || j + 4 >= m.size()) {
      const double rot_err = lie::log(Eigen::Matrix3d(truth.R_world_imu.transpose() * s.q.toRotationMatrix())).norm();
      ASSERT_LT(rot_err, 1e-7) << GetParam() << " at sample " << j + 2;
      ASSERT_LT((truth.p_world_imu_m - s.p).norm(), 1e-6) << GetParam() << " at sample " << j + 2;
      ASSERT_LT((truth.v_world_mps - s.v).norm(), 1e-6) << GetParam() << " at sample " << j + 2;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(AllPresets, ImuIntegration, ::testing::ValuesIn(preset_names()), [](const auto& info) {
  std::string n = info.param;
  for (auto& ch : n)
    if (ch == '-') ch = '_';
  return n;
});

}  // namespace
}  // namespace camimu::sim
