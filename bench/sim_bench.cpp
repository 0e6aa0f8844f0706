// Simulating and writing a 1-hour dataset at 1 kHz IMU / 30 Hz camera (target: < 10 s).
#include <benchmark/benchmark.h>

#include <filesystem>

#include "camimu/sim/simulate.hpp"
#include "camimu/sim/write_dataset.hpp"

namespace {

camimu::sim::SimConfig one_hour_config() {
  camimu::sim::SimConfig c = camimu::sim::preset("full");
  c.duration_s = 3600.0;
  c.imu.rate_hz = 1000.0;
  c.camera.rate_hz = 30.0;
  return c;
}

void BM_SimulateOneHour(benchmark::State& state) {
  const auto c = one_hour_config();
  for (auto _ : state) {
    auto d = camimu::sim::simulate(c);
    benchmark::DoNotOptimize(d.imu.samples.data());
  }
}
BENCHMARK(BM_SimulateOneHour)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

void BM_SimulateAndWriteOneHour(benchmark::State& state) {
  const auto c = one_hour_config();
  const auto dir = (std::filesystem::temp_directory_path() / "camimu_sim_bench").string();
  for (auto _ : state) {
    const auto d = camimu::sim::simulate(c);
    camimu::sim::write_dataset(d, c, dir);
  }
  state.counters["imu_bytes"] = static_cast<double>(std::filesystem::file_size(dir + "/imu.csv"));
  std::filesystem::remove_all(dir);
}
BENCHMARK(BM_SimulateAndWriteOneHour)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

}  // namespace
