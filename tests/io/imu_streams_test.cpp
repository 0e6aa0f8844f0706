// Tests of the split IMU reader (io/imu_streams.hpp): the accelerometer interpolated exactly onto
// the gyro's stamps at equal and different rates, gyro samples without an accelerometer value
// dropped into a reported gap, delimiter detection, units, the per-stream statistics, and the
// errors (streams on different clocks, a line of the wrong layout).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>

#include "camimu/core/errors.hpp"
#include "camimu/core/log.hpp"
#include "camimu/io/imu_streams.hpp"
#include "support/paths.hpp"

namespace camimu {
namespace {

class ImuStreamsTest : public ::testing::Test {
 protected:
  void SetUp() override { log::set_level(log::Level::quiet); }
  void TearDown() override { log::set_level(log::Level::warn); }
  std::string write(const std::string& name, const std::string& content) {
    if (dir_.empty()) dir_ = test::make_temp_dir("io_streams");
    const std::string path = dir_ + "/" + name;
    std::ofstream(path, std::ios::binary) << content;
    return path;
  }
  // `n` lines "t x y z" at t = t0 + k * step_ns with values f(t) (a linear function of t, which
  // linear interpolation must reproduce exactly up to rounding).
  template <class F>
  std::string stream(int n, int64_t t0, int64_t step_ns, F f, const char* sep = " ") {
    std::string s;
    char buf[160];
    for (int k = 0; k < n; ++k) {
      const int64_t t = t0 + k * step_ns;
      const Eigen::Vector3d v = f(1e-9 * static_cast<double>(t - t0));
      std::snprintf(buf, sizeof buf, "%lld%s%.17g%s%.17g%s%.17g\n", static_cast<long long>(t), sep, v.x(), sep, v.y(),
                    sep, v.z());
      s += buf;
    }
    return s;
  }
  std::string dir_;
};

Eigen::Vector3d gyro_of(double t) { return {0.1 + t, -0.2, 0.3 * t}; }
Eigen::Vector3d accel_of(double t) { return {0.5 * t, 9.81, -1 + 2 * t}; }

TEST_F(ImuStreamsTest, EqualStampsMergeSampleBySample) {
  const std::string g = write("g.txt", stream(100, 1000000000, 10000000, gyro_of));
  const std::string a = write("a.txt", stream(100, 1000000000, 10000000, accel_of));
  const ImuSeries s = read_imu_streams(g, a, ImuFormat{});
  ASSERT_EQ(s.samples.size(), 100u);
  for (size_t i = 0; i < s.samples.size(); ++i) {
    const double t = 0.01 * static_cast<double>(i);
    EXPECT_TRUE(s.samples[i].gyro_radps.isApprox(gyro_of(t), 1e-14)) << i;
    EXPECT_LT((s.samples[i].accel_mps2 - accel_of(t)).norm(), 1e-12) << i;
  }
  ASSERT_EQ(s.streams.size(), 2u);
  EXPECT_EQ(s.streams[0].name, "gyro");
  EXPECT_EQ(s.streams[0].count, 100u);
  EXPECT_NEAR(s.streams[0].rate_hz, 100.0, 1e-9);
  EXPECT_EQ(s.streams[0].jitter_s, 0.0);
  EXPECT_EQ(s.streams[0].dropped, 0u);
  EXPECT_TRUE(s.gaps.empty());
}

TEST_F(ImuStreamsTest, AccelAtAnotherRateIsInterpolatedToTheGyroStamps) {
  // Gyro 200 Hz, accel 60 Hz, offset by 1 ms: interpolation of a linear signal is exact.
  const std::string g = write("g.txt", stream(400, 1000000000, 5000000, gyro_of));
  const std::string a = write("a.txt", stream(100, 999000000, 16666667, [](double t) { return accel_of(t - 0.001); }));
  const ImuSeries s = read_imu_streams(g, a, ImuFormat{});
  // Gyro stamps past the accelerometer's last (0.999 + 99 x 0.016666667 = 2.649 s) are dropped:
  // the gyro's 1.000 .. 2.645 s are kept.
  const size_t kept = 330;
  ASSERT_EQ(s.samples.size(), kept);
  EXPECT_EQ(s.streams[0].dropped, 400u - kept);
  for (size_t i = 0; i < s.samples.size(); ++i) {
    const double t = 0.005 * static_cast<double>(i);
    EXPECT_LT((s.samples[i].accel_mps2 - accel_of(t)).norm(), 1e-9) << i;
  }
  EXPECT_NEAR(s.streams[1].rate_hz, 60.0, 1e-3);
  EXPECT_FALSE(s.warnings.empty());  // the dropped samples are reported
}

TEST_F(ImuStreamsTest, GyroSamplesInAnAccelGapAreDroppedAndTheGapReported) {
  std::string accel = stream(50, 1000000000, 10000000, accel_of);                         // 1.00 .. 1.49 s
  accel += stream(50, 1800000000, 10000000, [](double t) { return accel_of(t + 0.8); });  // 1.80 .. 2.29 s
  const std::string g = write("g.txt", stream(130, 1000000000, 10000000, gyro_of));       // 1.00 .. 2.29 s
  const ImuSeries s = read_imu_streams(g, write("a.txt", accel), ImuFormat{});
  EXPECT_EQ(s.streams[0].dropped, 30u);  // 1.50 .. 1.79 s
  EXPECT_EQ(s.samples.size(), 100u);
  ASSERT_EQ(s.gaps.size(), 1u);
  EXPECT_EQ(s.gaps[0].start_ns, 1490000000);
  EXPECT_EQ(s.gaps[0].end_ns, 1800000000);
  EXPECT_EQ(s.gaps[0].line, 81u);  // the gyro file's line of the first sample after the gap
  EXPECT_EQ(s.streams[1].gaps, 1u);
}

TEST_F(ImuStreamsTest, DelimiterIsDetectedAndUnitsConverted) {
  const std::string g =
      write("g.csv", "t,x,y,z\n" + stream(
                                       20, 0, 10000000, [](double) { return Eigen::Vector3d(90, 0, -180); }, ","));
  const std::string a = write("a.txt", stream(
                                           20, 0, 10000000, [](double) { return Eigen::Vector3d(0, 0, 1); }, "\t"));
  ImuFormat f;
  f.gyro_unit = GyroUnit::degps;
  f.accel_unit = AccelUnit::g;
  const ImuSeries s = read_imu_streams(g, a, f);
  ASSERT_EQ(s.samples.size(), 20u);
  EXPECT_NEAR(s.samples[3].gyro_radps.x(), M_PI / 2, 1e-15);
  EXPECT_NEAR(s.samples[3].gyro_radps.z(), -M_PI, 1e-15);
  EXPECT_NEAR(s.samples[3].accel_mps2.z(), 9.80665, 1e-15);
}

TEST_F(ImuStreamsTest, StreamsOnDifferentClocksAreAnError) {
  const std::string g = write("g.txt", stream(20, 1000000000, 10000000, gyro_of));
  const std::string a = write("a.txt", stream(20, 5000000000, 10000000, accel_of));
  try {
    read_imu_streams(g, a, ImuFormat{});
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.path(), a);
    EXPECT_NE(e.message().find("do not overlap the gyro's"), std::string::npos) << e.message();
    EXPECT_NE(e.message().find("one clock"), std::string::npos) << e.message();
  }
}

TEST_F(ImuStreamsTest, WrongLayoutNamesTheDelimiterThatFits) {
  const std::string g = write("g.txt", "100 0.1 0.2 0.3\n200 0.1 0.2 0.3\n");
  const std::string a = write("a.txt", "100 0.1 0.2 0.3\n200 0.1 0.2 0.3\n");
  ImuFormat f;
  f.gyro_stream.delimiter = ',';
  try {
    read_imu_streams(g, a, f);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.path(), g);
    EXPECT_EQ(e.line(), 1u);
    EXPECT_EQ(e.message(),
              "expected at least 4 comma-separated fields, got 1; the line has 4 space-separated fields: set "
              "imu.gyro.delimiter, or see `camimu inspect`");
  }
  f = ImuFormat{};
  try {
    read_imu_streams(g, write("bad.txt", "100 0.1 x 0.3\n"), f);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "a_y");
  }
}

}  // namespace
}  // namespace camimu
