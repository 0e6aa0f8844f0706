// Benchmark of read_imu_csv on a generated 1 kHz, 1-hour EuRoC-format IMU file (3.6 M lines,
// ~330 MB, written once to /tmp/camimu_bench_imu_1khz_1h.csv). Reports bytes_per_second.
// Build with -DCAMIMU_BUILD_BENCH=ON; run: ./build/bench/camimu_bench --benchmark_filter=ReadImu
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include "camimu/io/formats.hpp"
#include "camimu/io/imu_csv.hpp"

namespace {

constexpr long kRateHz = 1000;
constexpr long kDurationS = 3600;
constexpr long kLines = kRateHz * kDurationS;

// Writes the file unless a complete copy already exists; returns its path.
const std::string& bench_imu_file() {
  static const std::string path = [] {
    const std::string p = (std::filesystem::temp_directory_path() / "camimu_bench_imu_1khz_1h.csv").string();
    const std::string done_marker = p + ".complete";
    if (std::filesystem::exists(done_marker) && std::filesystem::exists(p)) return p;
    std::FILE* f = std::fopen(p.c_str(), "wb");
    if (!f) return p;
    std::fputs(
        "#timestamp [ns],w_RS_S_x [rad s^-1],w_RS_S_y [rad s^-1],w_RS_S_z [rad s^-1],"
        "a_RS_S_x [m s^-2],a_RS_S_y [m s^-2],a_RS_S_z [m s^-2]\n",
        f);
    const long long t0_ns = 1403636579758560000LL;
    for (long i = 0; i < kLines; ++i) {
      const double t = static_cast<double>(i) / kRateHz;
      std::fprintf(f, "%lld,%.10f,%.10f,%.10f,%.10f,%.10f,%.10f\n", t0_ns + i * (1000000000LL / kRateHz),
                   0.8 * std::sin(1.3 * t), -0.6 * std::cos(0.7 * t), 0.3 * std::sin(2.1 * t + 1),
                   1.5 * std::sin(0.9 * t), -0.4 + std::cos(1.7 * t), 9.81 + 0.5 * std::sin(3.1 * t));
    }
    std::fclose(f);
    if (std::FILE* m = std::fopen(done_marker.c_str(), "wb")) std::fclose(m);
    return p;
  }();
  return path;
}

void BM_ReadImuCsvEuroc1kHz1h(benchmark::State& state) {
  const std::string& path = bench_imu_file();
  const auto bytes = static_cast<int64_t>(std::filesystem::file_size(path));
  const camimu::ImuFormat format;  // euroc
  size_t samples = 0;
  for (auto _ : state) {
    const camimu::ImuSeries series = camimu::read_imu_csv(path, format);
    samples = series.samples.size();
    benchmark::DoNotOptimize(series.samples.data());
  }
  state.SetBytesProcessed(bytes * static_cast<int64_t>(state.iterations()));
  state.counters["samples"] = static_cast<double>(samples);
  state.counters["file_MB"] = static_cast<double>(bytes) / 1e6;
}
BENCHMARK(BM_ReadImuCsvEuroc1kHz1h)->Unit(benchmark::kMillisecond)->Iterations(3)->UseRealTime();

}  // namespace
