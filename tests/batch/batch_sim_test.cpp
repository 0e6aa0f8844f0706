// camimu batch over simulated datasets: good, degenerate and bad-input jobs get the right statuses
// and exit codes, and rerunning the same manifest writes byte-identical per-job results.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "camimu/core/log.hpp"
#include "camimu/pipeline/batch.hpp"
#include "camimu/sim/simulate.hpp"
#include "camimu/sim/write_dataset.hpp"
#include "support/paths.hpp"

namespace fs = std::filesystem;
using namespace camimu;

namespace {

std::string read_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void simulate_to(const std::string& preset, uint64_t seed, const fs::path& dir, double duration_s = 30.0) {
  sim::SimConfig c = sim::preset(preset);
  c.seed = seed;
  c.duration_s = duration_s;
  sim::write_dataset(sim::simulate(c), c, dir.string());
}

TEST(BatchSim, StatusesExitCodesAndByteIdenticalReruns) {
  log::set_level(log::Level::quiet);
  const fs::path root = test::make_temp_dir("batch_sim");
  simulate_to("full", 1, root / "good1");
  simulate_to("full", 2, root / "good2");
  simulate_to("yaw-only", 3, root / "yaw");
  fs::create_directories(root / "bad");
  std::ofstream(root / "bad" / "imu.csv") << "#t,wx,wy,wz,ax,ay,az\n1,0,0,0,0,0\n";  // 6 fields
  const std::string manifest =
      "defaults:\n"
      "  imu: {gyro_noise_density_radps_sqrthz: 1.6968e-4, accel_noise_density_mps2_sqrthz: 2.0e-3}\n"
      "jobs:\n"
      "  - {name: good1, imu: good1/imu.csv, trajectory: good1/trajectory.tum}\n"
      "  - {name: good2, imu: good2/imu.csv, trajectory: good2/trajectory.tum}\n"
      "  - {name: yaw, imu: yaw/imu.csv, trajectory: yaw/trajectory.tum}\n"
      "  - {name: bad, imu: bad/imu.csv, trajectory: good1/trajectory.tum}\n";
  std::ofstream(root / "manifest.yaml") << manifest;

  auto run = [&](const std::string& out) {
    const BatchManifest m = load_batch_manifest((root / "manifest.yaml").string());
    BatchOptions o;
    o.output_dir = (root / out).string();
    o.threads = 2;
    return run_batch(m, o);
  };
  const BatchResult a = run("out_a");
  ASSERT_EQ(a.outcomes.size(), 4u);
  EXPECT_EQ(a.outcomes[0].status, JobStatus::ok);
  EXPECT_EQ(a.outcomes[0].exit_code, 0);
  EXPECT_EQ(a.outcomes[1].exit_code, 0);
  // yaw-only: translation along the yaw axis unobservable -> not trustworthy (3), nothing written.
  EXPECT_EQ(a.outcomes[2].status, JobStatus::untrustworthy) << a.outcomes[2].message;
  EXPECT_EQ(a.outcomes[2].exit_code, 3);
  EXPECT_FALSE(fs::exists(root / "out_a" / "yaw" / "calibration.yaml"));
  // Bad input: line 2 has 6 fields -> input error (2) naming file:line; the others are unaffected.
  EXPECT_EQ(a.outcomes[3].status, JobStatus::error);
  EXPECT_EQ(a.outcomes[3].exit_code, 2);
  EXPECT_NE(a.outcomes[3].message.find("imu.csv:2"), std::string::npos) << a.outcomes[3].message;
  EXPECT_EQ(a.exit_code, 3);  // the highest job code

  // Same inputs, same manifest: byte-identical results (no wall-clock times unless asked).
  const BatchResult b = run("out_b");
  for (const char* job : {"good1", "good2"})
    for (const char* file : {"calibration.yaml", "camchain-imucam.yaml", "residuals.csv", "report.html"}) {
      const std::string fa = read_bytes(root / "out_a" / job / file);
      ASSERT_FALSE(fa.empty()) << job << "/" << file;
      EXPECT_EQ(fa, read_bytes(root / "out_b" / job / file)) << job << "/" << file << " differs between runs";
    }
  EXPECT_EQ(b.exit_code, 3);
}

// Two workers, three jobs that each warn: every job's warnings reach stderr. 10 s of the `full`
// simulation, seeds 1-3, with 1 % of the poses made glitches (each job warns that it left them
// out), read through a generic column map, so each job's readings diagnosis runs its quieted
// trial solves (pipeline/readings.cpp). With a process-wide log level those trials silenced the
// other job's warnings, and two interleaved save/restores left the level at error: `batch --jobs
// 2` printed none of the three (`--jobs 1` all three). Each warning is looked up in the job's
// calibration.yaml, so the test does not depend on which warnings these simulations give.
TEST(BatchSim, EveryJobsWarningsReachStderrWithTwoWorkers) {
  const log::Scoped level(log::Level::warn);
  const fs::path root = test::make_temp_dir("batch_sim_warnings");
  std::string manifest =
      "defaults:\n"
      "  imu: {gyro_noise_density_radps_sqrthz: 1.6968e-4, accel_noise_density_mps2_sqrthz: 2.0e-3}\n"
      "jobs:\n";
  const std::vector<std::string> jobs = {"w1", "w2", "w3"};
  for (size_t k = 0; k < jobs.size(); ++k) {
    sim::SimConfig c = sim::preset("full");
    c.seed = k + 1;
    c.duration_s = 10.0;
    c.camera.outlier_fraction = 0.01;
    sim::write_dataset(sim::simulate(c), c, (root / jobs[k]).string());
    manifest += "  - {name: " + jobs[k] + ", imu: " + jobs[k] + "/imu.csv, trajectory: {path: " + jobs[k] +
                "/trajectory.tum, format: generic, delimiter: space, time_unit: s, columns: {t: 0, position: [1, 2, "
                "3], quaternion_xyzw: [4, 5, 6, 7]}}}\n";
  }
  std::ofstream(root / "manifest.yaml") << manifest;
  BatchOptions o;
  o.output_dir = (root / "out").string();
  o.threads = 2;
  testing::internal::CaptureStderr();
  const BatchResult result = run_batch(load_batch_manifest((root / "manifest.yaml").string()), o);
  const std::string err = testing::internal::GetCapturedStderr();
  ASSERT_EQ(result.outcomes.size(), jobs.size());
  for (const std::string& job : jobs) {
    const YAML::Node warnings = YAML::LoadFile((root / "out" / job / "calibration.yaml").string())["warnings"];
    ASSERT_TRUE(warnings && warnings.size() > 0) << job << " gave no warning: the test needs one per job";
    for (const YAML::Node& w : warnings) {
      const std::string line = "camimu: warning: [" + job + "] " + w.as<std::string>();
      EXPECT_NE(err.find(line), std::string::npos) << "missing on stderr: " << line << "\nstderr:\n" << err;
    }
  }
}

}  // namespace
