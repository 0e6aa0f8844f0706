// End-to-end calibrate() per stage (result.solver.stage_times_s), medians over the iterations:
//  - MH_01_easy ground truth (EuRoC imu0/data.csv + cam0_groundtruth.tum), full and rotation-only;
//    includes the read and hash_inputs stages (calibrate(config)).
//  - a simulated 1-hour 1 kHz IMU / 30 Hz camera recording (preset full), generated in memory once
//    (not timed) and calibrated with calibrate_data (no read / hash stages).
// Counters: <stage>_s per stage and total_s (wall time of the call), all medians.
// Run: ./build-bench/bench/camimu_bench --benchmark_filter=Calibrate
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "camimu/core/log.hpp"
#include "camimu/pipeline/calibrate.hpp"
#include "camimu/sim/simulate.hpp"

namespace {

const char* const kMh01Imu = "/work/shared/data/euroc/MH_01_easy/mav0/imu0/data.csv";
const char* const kMh01Traj = "/work/shared/data/euroc/MH_01_easy/cam0_groundtruth.tum";

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// Runs `run` once per iteration and reports the median of every stage and of the total.
template <typename Run>
void run_stages(benchmark::State& state, Run run) {
  camimu::log::set_level(camimu::log::Level::error);
  std::map<std::string, std::vector<double>> stages;
  std::vector<double> totals;
  std::string status;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    const camimu::CalibrationResult r = run();
    totals.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    for (const auto& [name, t] : r.solver.stage_times_s) stages[name].push_back(t);
    status = camimu::status_name(r.status);
    state.counters["iterations_solver"] = static_cast<double>(r.solver.iterations);
    state.counters["relinearisations"] = static_cast<double>(r.solver.relinearisations);
    state.counters["intervals"] = static_cast<double>(r.solver.intervals_used);
  }
  for (const auto& [name, v] : stages) state.counters[name + "_s"] = median(v);
  state.counters["total_s"] = median(totals);
  state.SetLabel("status " + status);
}

bool mh01_present() { return std::filesystem::exists(kMh01Imu) && std::filesystem::exists(kMh01Traj); }

camimu::CalibrateConfig mh01_config(bool full) {
  camimu::CalibrateConfig c;
  c.imu_path = kMh01Imu;
  c.trajectory_path = kMh01Traj;
  c.estimate_full = full;
  return c;
}

void BM_CalibrateMH01Full(benchmark::State& state) {
  if (!mh01_present()) {
    state.SkipWithError("MH_01_easy files absent under /work/shared/data/euroc");
    return;
  }
  const auto c = mh01_config(true);
  run_stages(state, [&] { return camimu::calibrate(c); });
}
BENCHMARK(BM_CalibrateMH01Full)->Unit(benchmark::kMillisecond)->Iterations(5)->UseRealTime();

void BM_CalibrateMH01RotationOnly(benchmark::State& state) {
  if (!mh01_present()) {
    state.SkipWithError("MH_01_easy files absent under /work/shared/data/euroc");
    return;
  }
  const auto c = mh01_config(false);
  run_stages(state, [&] { return camimu::calibrate(c); });
}
BENCHMARK(BM_CalibrateMH01RotationOnly)->Unit(benchmark::kMillisecond)->Iterations(5)->UseRealTime();

const camimu::sim::SimDataset& sim_one_hour() {
  static const camimu::sim::SimDataset d = [] {
    camimu::sim::SimConfig c = camimu::sim::preset("full");
    c.duration_s = 3600.0;
    c.imu.rate_hz = 1000.0;
    c.camera.rate_hz = 30.0;
    return camimu::sim::simulate(c);
  }();
  return d;
}

void BM_CalibrateSim1h1kHz30Hz(benchmark::State& state) {
  const auto& d = sim_one_hour();  // generated before the timed loop
  camimu::CalibrateConfig c;
  c.imu_path = "sim:imu";
  c.trajectory_path = "sim:trajectory";
  c.estimate_full = true;
  run_stages(state, [&] { return camimu::calibrate_data(d.imu, d.trajectory, c); });
  state.counters["imu_samples"] = static_cast<double>(d.imu.samples.size());
  state.counters["poses"] = static_cast<double>(d.trajectory.poses.size());
}
BENCHMARK(BM_CalibrateSim1h1kHz30Hz)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

}  // namespace
