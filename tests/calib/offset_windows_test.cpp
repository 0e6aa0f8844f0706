// The line and the step test through offset windows (calib/offset_windows.hpp), on synthetic
// windows with known drift, steps and an outlying window.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "camimu/calib/offset_windows.hpp"

namespace camimu {
namespace {

// n windows 25 s apart from t = 0, offset 10 ms + drift (t - t_ref) + steps, white noise of
// sigma_s (and the same sigma reported), seeded.
std::vector<OffsetWindow> windows(size_t n, double drift, double sigma_s, unsigned seed = 3) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, sigma_s);
  std::vector<OffsetWindow> w(n);
  for (size_t k = 0; k < n; ++k) {
    w[k].t_s = 12.5 + 25.0 * static_cast<double>(k);
    w[k].offset_s = 0.010 + drift * (w[k].t_s - 150.0) + noise(rng);
    w[k].sigma_s = sigma_s;
  }
  return w;
}

TEST(OffsetWindows, LineRecoversTheDriftWithinItsSigma) {
  const OffsetLine line = fit_offset_line(windows(12, 50e-6, 1e-4), 150.0);
  ASSERT_TRUE(line.valid);
  EXPECT_NEAR(line.drift, 50e-6, 3 * line.drift_sigma);
  EXPECT_NEAR(line.offset_at_ref_s, 0.010, 1e-4);
  EXPECT_TRUE(line.significant);
  EXPECT_FALSE(line.step_found);
}

// No drift: not significant (3 sigma on white windows fails 0.27 % of the time; the seed is fixed).
TEST(OffsetWindows, NoDriftIsNotSignificant) {
  const OffsetLine line = fit_offset_line(windows(12, 0.0, 1e-4), 150.0);
  ASSERT_TRUE(line.valid);
  EXPECT_FALSE(line.significant);
  EXPECT_FALSE(line.step_found);
}

// A 5 ms step between windows 5 and 6, and one inside window 6 (that window then a blend of both
// levels): found, placed at the boundary / the window, and sized.
TEST(OffsetWindows, StepsBetweenAndInsideWindowsAreFound) {
  std::vector<OffsetWindow> between = windows(12, 0.0, 1e-4), inside = between;
  for (size_t k = 6; k < 12; ++k) between[k].offset_s += 0.005;
  for (size_t k = 7; k < 12; ++k) inside[k].offset_s += 0.005;
  inside[6].offset_s += 0.0025;
  const OffsetLine b = fit_offset_line(between, 150.0), i = fit_offset_line(inside, 150.0);
  EXPECT_TRUE(b.step_found);
  EXPECT_NEAR(b.step_at_s, 150.0, 1e-9);
  EXPECT_NEAR(b.step_s, 0.005, 5e-4);
  EXPECT_TRUE(i.step_found);
  EXPECT_NEAR(i.step_at_s, inside[6].t_s, 1e-9);
  EXPECT_NEAR(i.step_s, 0.005, 5e-4);
}

// One window far off the line (a VIO's first seconds): neither a drift nor a step.
TEST(OffsetWindows, OneOutlyingWindowIsNeitherDriftNorStep) {
  std::vector<OffsetWindow> w = windows(7, 0.0, 1e-4);
  w[0].offset_s -= 0.0087;
  const OffsetLine line = fit_offset_line(w, 75.0);
  ASSERT_TRUE(line.valid);
  EXPECT_FALSE(line.significant);
  EXPECT_FALSE(line.step_found);
}

// The quantiles behind the tests against tabulated values.
TEST(OffsetWindows, Quantiles) {
  EXPECT_NEAR(normal_quantile_two_sided(0.0027), 3.0, 2e-3);
  EXPECT_NEAR(normal_quantile_two_sided(0.05), 1.95996, 1e-4);
  EXPECT_NEAR(t_quantile(normal_quantile_two_sided(0.05), 10.0), 2.228, 0.01);  // t_10, 97.5 %
  EXPECT_NEAR(t_quantile(normal_quantile_two_sided(0.001), 9.0), 4.781, 0.15);  // t_9, 99.95 %
}

}  // namespace
}  // namespace camimu
