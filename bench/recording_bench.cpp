// Benchmark of reading a 1 kHz, 1-hour sensor_msgs/Imu topic from MCAP (3.6 M CDR messages of
// 324 bytes, the values of parse_bench.cpp's CSV), lz4 and zstd chunks, written once with the
// vendored MCAP writer to /tmp/camimu_bench_imu_1khz_1h_<codec>.mcap. Reports the file's bytes per
// second; compare with BM_ReadImuCsvEuroc1kHz1h (issue 21: >= 100 MB/s, within 3x of the CSV).
// Run: ./build/bench/camimu_bench --benchmark_filter='ReadImu'
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <mcap/writer.hpp>

#include "camimu/io/formats.hpp"
#include "camimu/io/topic_readers.hpp"

namespace {

constexpr long kRateHz = 1000;
constexpr long kMessages = kRateHz * 3600;

// sensor_msgs/Imu in CDR (io/ros_messages.hpp): encapsulation, stamp, frame_id "imu0", padding to
// 8, then 37 float64 (orientation, 3 covariances, angular_velocity, linear_acceleration).
std::vector<uint8_t> imu_cdr(int64_t t_ns, const double w[3], const double a[3]) {
  std::vector<uint8_t> b(4 + 24 + 37 * 8, 0);
  b[1] = 1;  // CDR little-endian
  const int32_t sec = static_cast<int32_t>(t_ns / 1000000000);
  const uint32_t nsec = static_cast<uint32_t>(t_ns % 1000000000), len = 5;
  std::memcpy(&b[4], &sec, 4);
  std::memcpy(&b[8], &nsec, 4);
  std::memcpy(&b[12], &len, 4);
  std::memcpy(&b[16], "imu0", 5);
  double f[37] = {};
  f[3] = 1;  // orientation w
  for (int k = 0; k < 3; ++k) f[13 + k] = w[k], f[25 + k] = a[k];
  std::memcpy(&b[28], f, sizeof f);
  return b;
}

const std::string& bench_mcap(mcap::Compression codec, const char* name) {
  static std::map<std::string, std::string> paths;
  std::string& p = paths[name];
  if (!p.empty()) return p;
  p = (std::filesystem::temp_directory_path() / (std::string("camimu_bench_imu_1khz_1h_") + name + ".mcap")).string();
  if (std::filesystem::exists(p + ".complete")) return p;
  mcap::McapWriter writer;
  mcap::McapWriterOptions options("ros2");
  options.compression = codec;
  if (!writer.open(p, options).ok()) return p;
  mcap::Schema schema("sensor_msgs/msg/Imu", "ros2msg", "");
  writer.addSchema(schema);
  mcap::Channel channel("/imu0", "cdr", schema.id);
  writer.addChannel(channel);
  const long long t0_ns = 1403636579758560000LL;
  for (long i = 0; i < kMessages; ++i) {
    const double t = static_cast<double>(i) / kRateHz;
    const double w[3] = {0.8 * std::sin(1.3 * t), -0.6 * std::cos(0.7 * t), 0.3 * std::sin(2.1 * t + 1)};
    const double a[3] = {1.5 * std::sin(0.9 * t), -0.4 + std::cos(1.7 * t), 9.81 + 0.5 * std::sin(3.1 * t)};
    const int64_t t_ns = t0_ns + i * (1000000000LL / kRateHz);
    const std::vector<uint8_t> data = imu_cdr(t_ns, w, a);
    mcap::Message m;
    m.channelId = channel.id;
    m.sequence = static_cast<uint32_t>(i);
    m.logTime = static_cast<mcap::Timestamp>(t_ns + 1000000);
    m.publishTime = m.logTime;
    m.data = reinterpret_cast<const std::byte*>(data.data());
    m.dataSize = data.size();
    if (!writer.write(m).ok()) break;
  }
  writer.close();
  std::FILE* done = std::fopen((p + ".complete").c_str(), "wb");
  if (done) std::fclose(done);
  return p;
}

void read_mcap(benchmark::State& state, mcap::Compression codec, const char* name) {
  const std::string& path = bench_mcap(codec, name);
  const auto bytes = static_cast<int64_t>(std::filesystem::file_size(path));
  camimu::ImuFormat format;
  format.topic.name = "/imu0";
  size_t samples = 0;
  for (auto _ : state) {
    const camimu::ImuSeries series = camimu::read_imu_topic(path, format);
    samples = series.samples.size();
    benchmark::DoNotOptimize(series.samples.data());
  }
  state.SetBytesProcessed(bytes * static_cast<int64_t>(state.iterations()));
  state.counters["samples"] = static_cast<double>(samples);
  state.counters["file_MB"] = static_cast<double>(bytes) / 1e6;
  state.counters["message_MB"] = static_cast<double>(kMessages) * 324 / 1e6;
}

void BM_ReadImuMcapLz41kHz1h(benchmark::State& state) { read_mcap(state, mcap::Compression::Lz4, "lz4"); }
void BM_ReadImuMcapZstd1kHz1h(benchmark::State& state) { read_mcap(state, mcap::Compression::Zstd, "zstd"); }
BENCHMARK(BM_ReadImuMcapLz41kHz1h)->Unit(benchmark::kMillisecond)->Iterations(3)->UseRealTime();
BENCHMARK(BM_ReadImuMcapZstd1kHz1h)->Unit(benchmark::kMillisecond)->Iterations(3)->UseRealTime();

}  // namespace
