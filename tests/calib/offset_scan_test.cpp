// The offset scan's drift seed (calib/offset_scan.hpp) on camimu's simulator: a drifting clock is
// seeded near its drift and the offset at the reference stamp, a steady one is not seeded.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <vector>

#include "camimu/calib/offset_scan.hpp"
#include "camimu/sim/simulate.hpp"

namespace camimu {
namespace {

struct Seeded {
  OffsetScan scan;
  sim::Truth truth;
};

// The scan at the true rotation and gyro bias, from the true offset at the reference stamp, over
// 300 s of the full preset at 200 Hz IMU / 20 Hz poses (the first drift target).
Seeded scan(double ppm) {
  sim::SimConfig s = sim::preset("full");
  s.duration_s = 300.0;
  s.imu.rate_hz = 200.0;
  s.camera.rate_hz = 20.0;
  s.camera.time_offset_s = 0.012;
  s.camera.clock_drift_ppm = ppm;
  const sim::SimDataset d = sim::simulate(s);
  const int64_t clock_ns = static_cast<int64_t>(std::llround(d.truth.clock_offset_s * 1e9));
  std::vector<StampedPose> poses = d.trajectory.poses;
  for (auto& p : poses) p.t_ns += clock_ns;
  std::vector<size_t> pose_i, pose_j;
  for (size_t k = 0; k + 1 < poses.size(); ++k) pose_i.push_back(k), pose_j.push_back(k + 1);
  OffsetScanOptions o;
  o.imu_period_s = 1.0 / s.imu.rate_hz;
  o.seed_drift = true;
  o.time_reference_ns = d.truth.time_reference_ns + clock_ns;
  return {scan_time_offset(d.imu.samples, poses, pose_i, pose_j, d.truth.q_imu_cam, d.truth.gyro_bias_radps,
                           d.truth.time_offset_s, o),
          d.truth};
}

// 200 ppm is 60 ms across the recording, 12 coarse steps of 5 ms (the scan's +-0.15 s over 30): the
// runs' minima, each refined by a parabola, place the line within a percent (measured 201.3 ppm
// +- 0.37, the offset 0.003 ms off). Bounds: 5 % of the drift (10 ppm, what step 1 then converges from
// in its usual two rounds) and one IMU period on the offset.
TEST(OffsetScan, DriftingClockIsSeeded) {
  const Seeded s = scan(200.0);
  std::cout << "[drift seed] " << s.scan.drift_seed_ppm << " +- " << s.scan.drift_seed_sigma_ppm
            << " ppm, offset error " << 1e3 * (s.scan.seeded_time_offset_s - s.truth.time_offset_s) << " ms"
            << std::endl;
  ASSERT_TRUE(s.scan.drift_seeded);
  EXPECT_NEAR(s.scan.drift_seed_ppm, 200.0, 10.0);
  EXPECT_GT(s.scan.drift_seed_sigma_ppm, 0.0);
  EXPECT_NEAR(s.scan.seeded_time_offset_s, s.truth.time_offset_s, 5e-3);
}

// No drift: the runs' line moves the offset by less than a coarse step, so no seed (step 1 starts at
// 0 ppm as before).
TEST(OffsetScan, SteadyClockIsNotSeeded) {
  const Seeded s = scan(0.0);
  EXPECT_FALSE(s.scan.drift_seeded);
  EXPECT_EQ(s.scan.drift_seed_ppm, 0.0);
}

}  // namespace
}  // namespace camimu
