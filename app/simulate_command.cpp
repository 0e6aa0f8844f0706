// camimu simulate: write a synthetic dataset with known truth (lib/camimu/sim).
//   camimu simulate --config FILE.yaml --output-dir DIR [--seed N] [--preset NAME]
// The config is optional when --preset is given; command-line values override the config.
#include <cstdio>
#include <memory>
#include <string>

#include <fmt/format.h>

#include "camimu/core/errors.hpp"
#include "camimu/sim/simulate.hpp"
#include "camimu/sim/write_dataset.hpp"
#include "commands.hpp"

namespace camimu::app {
namespace {

struct SimulateOptions {
  std::string config_path;
  std::string output_dir;
  std::string preset_name;
  uint64_t seed = 0;
  bool seed_given = false;
};

std::string vec_text(const Eigen::Vector3d& v) { return fmt::format("[{:.9g}, {:.9g}, {:.9g}]", v.x(), v.y(), v.z()); }

void print_summary(const sim::SimDataset& d, const sim::SimConfig& c, const std::string& dir) {
  const sim::Truth& t = d.truth;
  const auto& q = t.q_imu_cam;
  std::printf("camimu simulate: preset %s, seed %llu, %.6g s\n", c.motion.preset.c_str(),
              static_cast<unsigned long long>(c.seed), c.duration_s);
  std::printf("wrote %s/%s (%zu samples at %.6g Hz, %zu dropped)\n", dir.c_str(), sim::kImuFile, d.imu.samples.size(),
              c.imu.rate_hz, t.dropped_imu_samples);
  std::printf("wrote %s/%s (%zu poses at %.6g Hz, %zu dropped, %zu outliers)\n", dir.c_str(), sim::kTrajectoryFile,
              d.trajectory.poses.size(), c.camera.rate_hz, t.dropped_frames, t.outlier_indices.size());
  std::printf("wrote %s/%s and %s/%s\n", dir.c_str(), sim::kTruthFile, dir.c_str(), sim::kCalibrateConfigFile);
  std::printf("truth: q_imu_cam_xyzw [%.9g, %.9g, %.9g, %.9g]\n", q.x(), q.y(), q.z(), q.w());
  std::printf("       p_imu_cam_m %s\n", vec_text(t.p_imu_cam_m).c_str());
  std::printf("       time_offset_s %.9g  clock_offset_s %.9f  scale %.9g\n", t.time_offset_s, t.clock_offset_s,
              t.scale);
  std::printf("       gyro_bias_radps %s\n", vec_text(t.gyro_bias_radps).c_str());
  std::printf("       accel_bias_mps2 %s\n", vec_text(t.accel_bias_mps2).c_str());
  std::printf("       gravity_world_mps2 %s\n", vec_text(t.gravity_world_mps2).c_str());
  std::printf("next:  camimu calibrate --config %s/%s --output-dir %s/out\n", dir.c_str(), sim::kCalibrateConfigFile,
              dir.c_str());
}

int run_simulate(const SimulateOptions& o) {
  if (o.config_path.empty() && o.preset_name.empty())
    throw UsageError("simulate: give --config FILE.yaml or --preset NAME");
  if (o.output_dir.empty()) throw UsageError("simulate: --output-dir DIR is required");
  sim::SimConfig config =
      o.config_path.empty() ? sim::preset(o.preset_name) : sim::load_sim_config(o.config_path, o.preset_name);
  if (o.seed_given) config.seed = o.seed;
  const sim::SimDataset dataset = sim::simulate(config);
  sim::write_dataset(dataset, config, o.output_dir);
  print_summary(dataset, config, o.output_dir);
  return kExitOk;
}

}  // namespace

Command add_simulate_command(CLI::App& app) {
  auto opts = std::make_shared<SimulateOptions>();
  auto* sub = app.add_subcommand("simulate", "Write a synthetic camera-IMU dataset with known truth");
  sub->add_option("--config", opts->config_path, "Simulation config YAML (see configs/sim_*.yaml, docs/simulate.md)");
  sub->add_option("--output-dir", opts->output_dir, "Folder for imu.csv, trajectory.tum, truth.yaml, calibrate.yaml");
  sub->add_option("--preset", opts->preset_name,
                  "Motion preset: full | planar | yaw-only | single-axis | constant-rate | still "
                  "(overrides the config's preset; the config's other keys still apply)");
  sub->add_option_function<uint64_t>(
      "--seed", [opts](const uint64_t& s) { opts->seed = s, opts->seed_given = true; },
      "Random seed (overrides the config)");
  return {sub, [opts]() { return run_simulate(*opts); }};
}

}  // namespace camimu::app
