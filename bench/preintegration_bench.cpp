// preintegrate() throughput on a simulated 1 kHz IMU (preset full, 120 s), for consecutive
// windows of 33 ms (30 Hz camera) and 50 ms (20 Hz), per CovarianceMode none / rotation / full.
// items_per_second = IMU samples integrated per second.
// Run: ./build-bench/bench/camimu_bench --benchmark_filter=Preintegrate
#include <benchmark/benchmark.h>

#include <cstdint>
#include <vector>

#include "camimu/imu/preintegration.hpp"
#include "camimu/sim/simulate.hpp"

namespace {

const camimu::ImuSeries& imu_1khz() {
  static const camimu::ImuSeries imu = [] {
    camimu::sim::SimConfig c = camimu::sim::preset("full");
    c.duration_s = 120.0;
    c.imu.rate_hz = 1000.0;
    return camimu::sim::simulate(c).imu;
  }();
  return imu;
}

void BM_Preintegrate(benchmark::State& state) {
  const auto mode = static_cast<camimu::CovarianceMode>(state.range(0));
  const int64_t window_ns = state.range(1) * 1'000'000;
  const auto& samples = imu_1khz().samples;
  const int64_t t_begin = samples.front().t_ns + 1'000'000;
  const int64_t t_end = samples.back().t_ns - 1'000'000;
  const camimu::ImuNoise noise;
  const Eigen::Vector3d bg(0.001, -0.002, 0.0008), ba(0.02, -0.015, 0.03);
  const int64_t max_step_ns = 5'000'000;
  int64_t samples_done = 0, windows = 0, invalid = 0;
  for (auto _ : state) {
    size_t hint = 0;
    for (int64_t t = t_begin; t + window_ns <= t_end; t += window_ns) {
      const camimu::Preintegrated p =
          camimu::preintegrate(samples, t, t + window_ns, bg, ba, noise, max_step_ns, &hint, mode);
      benchmark::DoNotOptimize(p.dR.data());
      benchmark::DoNotOptimize(p.covariance.data());
      invalid += p.valid ? 0 : 1;
      ++windows;
      samples_done += window_ns / 1'000'000;  // 1 kHz: one sample per ms
    }
  }
  state.SetItemsProcessed(samples_done);
  state.counters["windows_per_s"] = benchmark::Counter(static_cast<double>(windows), benchmark::Counter::kIsRate);
  state.counters["invalid"] = static_cast<double>(invalid);
}
// Args: {CovarianceMode (0 none, 1 rotation, 2 full), window ms}.
BENCHMARK(BM_Preintegrate)
    ->ArgNames({"cov", "window_ms"})
    ->ArgsProduct({{0, 1, 2}, {33, 50}})
    ->Unit(benchmark::kMillisecond);

}  // namespace
