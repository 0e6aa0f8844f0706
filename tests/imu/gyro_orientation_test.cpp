// The integrated gyro orientation (lib/camimu/imu/gyro_orientation.hpp): the chunked product
// against one running product, against a constant rate's closed form, and its gap count.
#include "camimu/imu/gyro_orientation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "camimu/lie/so3.hpp"

namespace {

using camimu::GyroOrientation;
using camimu::ImuSample;
using camimu::integrate_gyro_orientation;
using Eigen::Quaterniond;
using Eigen::Vector3d;

// 1 kHz samples whose rate turns slowly through all three axes, with a bias added; `gap_at`
// (when non-zero) leaves out the samples of (gap_at, gap_at + 10] ms.
std::vector<ImuSample> samples(size_t n, const Vector3d& bias, size_t gap_at = 0) {
  std::vector<ImuSample> out;
  for (size_t k = 0; k < n; ++k) {
    if (gap_at > 0 && k > gap_at && k <= gap_at + 10) continue;
    const double t = 1e-3 * static_cast<double>(k);
    ImuSample s;
    s.t_ns = 1'000'000'000 + static_cast<int64_t>(k) * 1'000'000;
    s.gyro_radps = Vector3d(std::sin(0.7 * t), std::cos(0.3 * t), 0.5 * std::sin(0.11 * t + 1.0)) + bias;
    out.push_back(s);
  }
  return out;
}

// The product in two chunks (2 x 65 536 samples and more) equals one running product to
// rounding: 2e-13 rad after 140 k steps leaves three orders of magnitude to the 1e-10 bound,
// far below the 1e-4 rad the misfit and the scan resolve.
TEST(GyroOrientation, ChunkedProductMatchesOneRunningProduct) {
  const Vector3d bias(0.01, -0.02, 0.005);
  const std::vector<ImuSample> imu = samples(140'000, bias);
  const GyroOrientation one = integrate_gyro_orientation(imu, bias, INT64_MAX, 1);
  const GyroOrientation two = integrate_gyro_orientation(imu, bias, INT64_MAX, 2);
  ASSERT_EQ(one.size(), imu.size());
  ASSERT_EQ(two.size(), imu.size());
  double worst = 0;
  for (size_t k = 0; k < imu.size(); k += 97)
    worst = std::max(worst, camimu::lie::log_q(Quaterniond(one.gamma[k].conjugate() * two.gamma[k])).norm());
  EXPECT_LT(worst, 1e-10);
  EXPECT_GT(camimu::lie::log_q(one.gamma.back()).norm(), 0.1);  // it did rotate
}

// A constant rate w less the bias: Gamma_k = Exp(k w dt) exactly, and phi_k = w dt.
TEST(GyroOrientation, ConstantRateIsOneExponential) {
  std::vector<ImuSample> imu(2001);
  const Vector3d w(0.3, -0.2, 0.9), bias(0.05, 0.0, -0.1);
  for (size_t k = 0; k < imu.size(); ++k) {
    imu[k].t_ns = static_cast<int64_t>(k) * 1'000'000;
    imu[k].gyro_radps = w + bias;
  }
  const GyroOrientation g = integrate_gyro_orientation(imu, bias);
  EXPECT_NEAR((g.step_phi(5) - 1e-3 * w).norm(), 0.0, 1e-15);
  EXPECT_EQ(g.step_phi(imu.size() - 1), Vector3d::Zero());
  const Quaterniond expected = camimu::lie::exp_q(Vector3d(2.0 * w));  // 2000 steps of 1 ms
  EXPECT_LT(camimu::lie::log_q(Quaterniond(expected.conjugate() * g.gamma.back())).norm(), 1e-12);
}

// Steps longer than max_step_ns are gaps; gaps_before(k) counts those among steps 0 .. k - 1.
TEST(GyroOrientation, CountsGapSteps) {
  const std::vector<ImuSample> imu = samples(1000, Vector3d::Zero(), 400);
  const GyroOrientation g = integrate_gyro_orientation(imu, Vector3d::Zero(), 5'000'000);
  ASSERT_EQ(g.gap_steps.size(), 1u);
  EXPECT_EQ(g.gap_steps.front(), 400u);  // sample 400 -> the next one, 11 ms later
  EXPECT_EQ(g.gaps_before(400), 0u);
  EXPECT_EQ(g.gaps_before(401), 1u);
  EXPECT_EQ(g.gaps_before(g.size() - 1), 1u);
  EXPECT_TRUE(integrate_gyro_orientation(imu).gap_steps.empty());  // no limit: no gap
}

}  // namespace
