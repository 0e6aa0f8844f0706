// camimu batch: manifest parsing, sharding, parallel runs with a failing job, gates, resume, summary.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <thread>

#include "camimu/core/errors.hpp"
#include "camimu/pipeline/batch.hpp"
#include "camimu/pipeline/batch_job_record.hpp"
#include "support/paths.hpp"

namespace fs = std::filesystem;
using namespace camimu;

namespace {

void write_text(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << text;
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

// Expects `f` to throw InputError whose message contains `needle`.
template <typename F>
void expect_input_error(F f, const std::string& needle) {
  try {
    f();
    FAIL() << "expected InputError containing '" << needle << "'";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

// A folder with a copy of the bundled sample, so tests may change inputs.
std::string sample_dir(const std::string& tag) {
  const fs::path d = test::make_temp_dir(tag);
  fs::create_directories(d / "data");
  fs::copy_file(fs::path(test::data_dir()) / "imu0.csv", d / "data" / "imu0.csv");
  fs::copy_file(fs::path(test::data_dir()) / "cam0_vio_openvins.tum", d / "data" / "cam0_vio_openvins.tum");
  return d.string();
}

const char* kDefaults = R"(defaults:
  imu: {format: euroc, gyro_noise_density_radps_sqrthz: 1.6968e-4, accel_noise_density_mps2_sqrthz: 2.0e-3}
  trajectory: {format: tum}
  outputs: {report: false, residuals_csv: false}
)";

const BatchJobOutcome& row(const BatchResult& r, const std::string& name) {
  for (const auto& o : r.outcomes)
    if (o.name == name) return o;
  throw std::runtime_error("no row " + name);
}

}  // namespace

TEST(BatchManifest, DefaultsOverridesShorthandAndRelativePaths) {
  const fs::path d = test::make_temp_dir("batch_parse");
  write_text(d / "m" / "manifest.yaml", R"(defaults:
  imu: {format: euroc, gyro_noise_density_radps_sqrthz: 0.001}
  trajectory: {path: shared/traj.tum, format: tum}
  estimate: rotation-only
  solver: {max_iterations: 17}
  outputs: {export: [openvins]}
jobs:
  - name: a
    imu: sub/imu.csv
  - name: b.2_x-Y
    imu: {path: /abs/imu.csv, gyro_noise_density_radps_sqrthz: 0.002}
    trajectory: other.tum
    estimate: full
    outputs: {export: [basalt]}
)");
  const BatchManifest m = load_batch_manifest((d / "m" / "manifest.yaml").string());
  ASSERT_EQ(m.jobs.size(), 2u);
  const CalibrateConfig& a = m.jobs[0].config;
  EXPECT_EQ(m.jobs[0].name, "a");
  EXPECT_EQ(m.jobs[0].index, 0u);
  EXPECT_EQ(a.imu_path, (d / "m" / "sub" / "imu.csv").lexically_normal().string());
  EXPECT_EQ(a.trajectory_path, (d / "m" / "shared" / "traj.tum").lexically_normal().string());
  EXPECT_FALSE(a.estimate_full);
  EXPECT_EQ(a.solver.max_iterations, 17);
  EXPECT_DOUBLE_EQ(a.solver.imu_noise.gyro_noise_density_radps_sqrthz, 0.001);
  EXPECT_EQ(a.exports, std::vector<std::string>{"openvins"});
  EXPECT_EQ(a.solver.num_threads, 1);  // jobs parallelise, each solve is single-threaded

  const CalibrateConfig& b = m.jobs[1].config;
  EXPECT_EQ(b.imu_path, "/abs/imu.csv");
  EXPECT_EQ(b.trajectory_path, (d / "m" / "other.tum").lexically_normal().string());
  EXPECT_TRUE(b.estimate_full);
  EXPECT_EQ(b.solver.max_iterations, 17);  // from the defaults
  EXPECT_DOUBLE_EQ(b.solver.imu_noise.gyro_noise_density_radps_sqrthz, 0.002);
  EXPECT_EQ(b.exports, std::vector<std::string>{"basalt"});  // lists replace, never append
  EXPECT_NE(m.jobs[0].fingerprint, m.jobs[1].fingerprint);
  EXPECT_EQ(m.jobs[0].fingerprint.size(), 64u);
}

TEST(BatchManifest, FingerprintIsCanonicalAndIncludesCommandLineGates) {
  const std::string m1 =
      "jobs:\n  - {name: a, imu: i.csv, trajectory: t.tum, solver: {loss: huber, max_iterations: 5}}\n";
  const std::string m2 =
      "jobs:\n  - trajectory: t.tum\n    solver:\n      max_iterations: 5\n      loss: huber\n    imu: {path: i.csv}\n "
      "   name: a\n";
  const std::string f1 = parse_batch_manifest(m1, "m1", "/x").jobs[0].fingerprint;
  EXPECT_EQ(f1, parse_batch_manifest(m2, "m2", "/x").jobs[0].fingerprint);
  BatchGateOverrides g;
  g.max_sigma_rotation_deg = 0.5;
  const BatchManifest gm = parse_batch_manifest(m1, "m1", "/x", g);
  EXPECT_NE(f1, gm.jobs[0].fingerprint);
  ASSERT_TRUE(gm.jobs[0].config.gates.max_sigma_rotation_deg);
  EXPECT_DOUBLE_EQ(*gm.jobs[0].config.gates.max_sigma_rotation_deg, 0.5);
}

// job.yaml through the one document writer: a job named 2024 and a message "null" are strings
// (quoted, as yaml.safe_load would read them otherwise), the options stay as written (5, huber).
TEST(BatchJobRecord, NumericLookingTextIsQuotedAndOptionsStayAsWritten) {
  const std::string m =
      "jobs:\n  - {name: '2024', imu: i.csv, trajectory: t.tum, solver: {loss: huber, max_iterations: 5}}\n";
  const BatchJob job = parse_batch_manifest(m, "m", "/x").jobs.at(0);
  BatchJobOutcome o;
  o.name = job.name;
  o.message = "null";
  const std::string text = batch_job_record_yaml(job, o);
  EXPECT_NE(text.find("\nname: \"2024\"\n"), std::string::npos) << text;
  EXPECT_NE(text.find("  message: \"null\"\n"), std::string::npos) << text;
  EXPECT_NE(text.find("    max_iterations: 5\n"), std::string::npos) << text;
  EXPECT_NE(text.find("    loss: huber\n"), std::string::npos) << text;
  EXPECT_EQ(text.rfind("# camimu batch job record", 0), 0u) << text;
  EXPECT_EQ(YAML::Load(text)["fingerprint"].as<std::string>(), job.fingerprint);
}

TEST(BatchManifest, CommandLineGatesOverrideManifestGates) {
  const std::string text =
      "defaults: {gates: {max_sigma_rotation_deg: 9, max_rotation_residual_deg: 2}}\n"
      "jobs:\n  - {name: a, imu: i.csv, trajectory: t.tum}\n";
  BatchGateOverrides g;
  g.max_sigma_rotation_deg = 0.25;
  const BatchManifest m = parse_batch_manifest(text, "m", "/x", g);  // keep it alive: q refers into it
  const QualityGates& q = m.jobs[0].config.gates;
  EXPECT_DOUBLE_EQ(*q.max_sigma_rotation_deg, 0.25);
  EXPECT_DOUBLE_EQ(*q.max_rotation_residual_deg, 2.0);
}

TEST(BatchManifest, ErrorsNameManifestLine) {
  const std::string head = "jobs:\n  - name: a\n    imu: i.csv\n    trajectory: t.tum\n";
  // Unknown key in a job (line 5), deep inside a job (line 6), at the top level, in the defaults.
  expect_input_error([&] { parse_batch_manifest(head + "  - name: b\n    imu_path: x\n", "m.yaml", "/x"); },
                     "m.yaml:6");
  expect_input_error(
      [&] {
        parse_batch_manifest(head + "  - name: b\n    imu: i.csv\n    trajectory: {path: t, colour: 1}\n", "m.yaml",
                             "/x");
      },
      "m.yaml:7");
  expect_input_error([&] { parse_batch_manifest("job:\n  - {name: a}\n", "m.yaml", "/x"); }, "m.yaml:1");
  expect_input_error([&] { parse_batch_manifest("defaults:\n  estimate: full\n  bogus: 1\n" + head, "m.yaml", "/x"); },
                     "m.yaml:3");
  // Duplicate names (also differing only by case), unsafe names, missing name or paths.
  expect_input_error(
      [&] { parse_batch_manifest(head + "  - name: a\n    imu: i.csv\n    trajectory: t.tum\n", "m.yaml", "/x"); },
      "m.yaml:5");
  expect_input_error(
      [&] { parse_batch_manifest(head + "  - name: A\n    imu: i.csv\n    trajectory: t.tum\n", "m.yaml", "/x"); },
      "duplicate job name");
  expect_input_error([&] { parse_batch_manifest("jobs:\n  - {name: a/b, imu: i, trajectory: t}\n", "m.yaml", "/x"); },
                     "m.yaml:2");
  expect_input_error([&] { parse_batch_manifest("jobs:\n  - {name: '..', imu: i, trajectory: t}\n", "m.yaml", "/x"); },
                     "not a safe folder name");
  expect_input_error([&] { parse_batch_manifest("jobs:\n  - {imu: i, trajectory: t}\n", "m.yaml", "/x"); },
                     "needs a name");
  expect_input_error([&] { parse_batch_manifest("jobs:\n  - {name: a, imu: i}\n", "m.yaml", "/x"); },
                     "no trajectory path");
  expect_input_error([&] { parse_batch_manifest("jobs: [\n", "m.yaml", "/x"); }, "invalid YAML");
  expect_input_error([&] { load_batch_manifest("/nonexistent/manifest.yaml"); }, "/nonexistent/manifest.yaml");
}

TEST(BatchShard, EveryJobRunsInExactlyOneShard) {
  for (size_t n : {1u, 2u, 3u, 7u}) {
    std::vector<int> count(10, 0);
    for (size_t k = 1; k <= n; ++k) {
      const Shard s = parse_shard(std::to_string(k) + "/" + std::to_string(n));
      for (size_t i : shard_job_indices(10, s)) ++count[i];
    }
    for (size_t i = 0; i < 10; ++i) EXPECT_EQ(count[i], 1) << "job " << i << " with N=" << n;
  }
  EXPECT_EQ(shard_job_indices(10, parse_shard("2/4")), (std::vector<size_t>{1, 5, 9}));
  EXPECT_TRUE(shard_job_indices(3, parse_shard("7/7")).empty());
  for (const char* bad : {"", "0/4", "5/4", "2", "2/0", "a/b", "1/", "/3", "-1/3", "1/2/3", " 1/2"})
    EXPECT_THROW(parse_shard(bad), UsageError) << bad;
  EXPECT_EQ(batch_summary_basename(Shard{}), "summary");
  EXPECT_EQ(batch_summary_basename(parse_shard("2/4")), "summary.shard-2-of-4");
}

TEST(BatchExitCode, HighestJobCodeWins) {
  auto outcomes = [](std::vector<int> codes) {
    std::vector<BatchJobOutcome> v;
    for (int c : codes) v.push_back(BatchJobOutcome{}), v.back().exit_code = c;
    return v;
  };
  EXPECT_EQ(combined_exit_code({}), 0);
  EXPECT_EQ(combined_exit_code(outcomes({0, 0})), 0);
  EXPECT_EQ(combined_exit_code(outcomes({0, 1, 0})), 1);
  EXPECT_EQ(combined_exit_code(outcomes({2, 1})), 2);
  EXPECT_EQ(combined_exit_code(outcomes({0, 4, 2, 3})), 4);
}

TEST(BatchRun, FailingJobDoesNotStopTheOthers) {
  const fs::path d = sample_dir("batch_run");
  write_text(d / "manifest.yaml", std::string(kDefaults) + R"(jobs:
  - name: full
    imu: data/imu0.csv
    trajectory: data/cam0_vio_openvins.tum
  - name: missing-input
    imu: data/no_such_imu.csv
    trajectory: data/cam0_vio_openvins.tum
  - name: rotation-only
    imu: data/imu0.csv
    trajectory: data/cam0_vio_openvins.tum
    estimate: rotation-only
)");
  const BatchManifest m = load_batch_manifest((d / "manifest.yaml").string());
  BatchOptions opt;
  opt.output_dir = (d / "out").string();
  opt.threads = 2;
  size_t callbacks = 0;
  opt.on_job_done = [&](size_t done, size_t total, const BatchJobOutcome&) {
    ++callbacks;
    EXPECT_LE(done, total);
    EXPECT_EQ(total, 3u);
  };
  const BatchResult r = run_batch(m, opt);
  EXPECT_EQ(callbacks, 3u);
  ASSERT_EQ(r.outcomes.size(), 3u);
  EXPECT_EQ(r.outcomes[0].name, "full");  // manifest order, whichever finished first
  EXPECT_EQ(r.outcomes[1].name, "missing-input");
  EXPECT_EQ(r.outcomes[2].name, "rotation-only");

  for (const char* name : {"full", "rotation-only"}) {
    const BatchJobOutcome& o = row(r, name);
    EXPECT_EQ(o.status, JobStatus::ok) << name << ": " << o.message;
    EXPECT_EQ(o.exit_code, 0) << name;
    EXPECT_TRUE(fs::exists(d / "out" / name / "calibration.yaml")) << name;
    EXPECT_TRUE(fs::exists(d / "out" / name / "camchain-imucam.yaml")) << name;
    EXPECT_TRUE(fs::exists(d / "out" / name / "job.yaml")) << name;
    EXPECT_TRUE(o.has_result);
  }
  EXPECT_TRUE(row(r, "full").p_imu_cam_m.has_value());
  EXPECT_FALSE(row(r, "rotation-only").p_imu_cam_m.has_value());
  const BatchJobOutcome& bad = row(r, "missing-input");
  EXPECT_EQ(bad.status, JobStatus::error);
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.message.find("no_such_imu.csv"), std::string::npos) << bad.message;
  EXPECT_FALSE(fs::exists(d / "out" / "missing-input" / "calibration.yaml"));
  EXPECT_EQ(r.exit_code, 2);

  // summary.csv: the header and one row per job, in manifest order.
  const std::vector<std::string> csv = lines_of(read_text(d / "out" / "summary.csv"));
  ASSERT_EQ(csv.size(), 4u);
  EXPECT_EQ(csv[0].rfind("name,status,exit_code,rotation_error_deg,", 0), 0u) << csv[0];
  EXPECT_NE(csv[0].find("q_imu_cam_xyzw"), std::string::npos);
  EXPECT_NE(csv[0].find("wall_time_s,message"), std::string::npos);
  EXPECT_EQ(csv[1].rfind("full,ok,0,", 0), 0u) << csv[1];
  EXPECT_EQ(csv[2].rfind("missing-input,error,2,", 0), 0u) << csv[2];
  EXPECT_EQ(csv[3].rfind("rotation-only,ok,0,", 0), 0u) << csv[3];
  const std::string md = read_text(d / "out" / "summary.md");
  EXPECT_NE(md.find("| missing-input | error | 2 |"), std::string::npos) << md;
  EXPECT_NE(md.find("Combined exit code 2"), std::string::npos);
}

TEST(BatchRun, GateFailureAndExpectationAndShardSummaryName) {
  const fs::path d = sample_dir("batch_gate");
  write_text(d / "manifest.yaml", std::string(kDefaults) + R"(jobs:
  - name: impossible
    imu: data/imu0.csv
    trajectory: data/cam0_vio_openvins.tum
    estimate: rotation-only
    expect:
      T_imu_cam:
        - [0.0148655429818, -0.999880929698, 0.00414029679422, -0.0216401454975]
        - [0.999557249008, 0.0149672133247, 0.025715529948, -0.064676986768]
        - [-0.0257744366974, 0.00375618835797, 0.999660727178, 0.00981073058949]
        - [0, 0, 0, 1]
      tolerance_deg: 0.5
    gates: {max_sigma_rotation_deg: 1.0e-9}
  - name: other-shard
    imu: data/no_such.csv
    trajectory: data/no_such.tum
)");
  const BatchManifest m = load_batch_manifest((d / "manifest.yaml").string());
  BatchOptions opt;
  opt.output_dir = (d / "out").string();
  opt.threads = 2;
  opt.shard = parse_shard("1/2");  // only job 0
  const BatchResult r = run_batch(m, opt);
  ASSERT_EQ(r.outcomes.size(), 1u);
  const BatchJobOutcome& o = r.outcomes[0];
  EXPECT_EQ(o.status, JobStatus::gate_failed) << o.message;
  EXPECT_EQ(o.exit_code, 4);
  EXPECT_NE(o.message.find("max_sigma_rotation_deg"), std::string::npos) << o.message;
  ASSERT_TRUE(o.rotation_error_deg);
  EXPECT_LT(*o.rotation_error_deg, 0.5);  // the sample agrees with EuRoC's T_BS
  EXPECT_EQ(r.exit_code, 4);
  EXPECT_TRUE(fs::exists(d / "out" / "summary.shard-1-of-2.csv"));
  EXPECT_TRUE(fs::exists(d / "out" / "summary.shard-1-of-2.md"));
  EXPECT_FALSE(fs::exists(d / "out" / "summary.csv"));
  EXPECT_FALSE(fs::exists(d / "out" / "other-shard"));
  const std::vector<std::string> csv = lines_of(read_text(d / "out" / "summary.shard-1-of-2.csv"));
  ASSERT_EQ(csv.size(), 2u);
  EXPECT_EQ(csv[1].rfind("impossible,gate-failed,4,", 0), 0u) << csv[1];
}

TEST(BatchRun, ResumeSkipsUnchangedJobsAndRerunsChangedOnes) {
  const fs::path d = sample_dir("batch_resume");
  const std::string jobs_v1 = R"(jobs:
  - name: same
    imu: data/imu0.csv
    trajectory: data/cam0_vio_openvins.tum
    estimate: rotation-only
  - name: changed
    imu: data/imu0.csv
    trajectory: data/cam0_vio_openvins.tum
    estimate: rotation-only
)";
  write_text(d / "manifest.yaml", std::string(kDefaults) + jobs_v1);
  BatchOptions opt;
  opt.output_dir = (d / "out").string();
  opt.threads = 2;
  opt.resume = true;  // nothing to resume yet: runs everything
  const BatchResult r1 = run_batch(load_batch_manifest((d / "manifest.yaml").string()), opt);
  ASSERT_EQ(r1.exit_code, 0) << r1.outcomes[0].message << r1.outcomes[1].message;
  EXPECT_EQ(row(r1, "same").status, JobStatus::ok);
  const fs::path cal_same = d / "out" / "same" / "calibration.yaml",
                 cal_changed = d / "out" / "changed" / "calibration.yaml";
  const auto t_same = fs::last_write_time(cal_same), t_changed = fs::last_write_time(cal_changed);
  std::this_thread::sleep_for(std::chrono::milliseconds(20));

  // Same manifest except one option of 'changed' (a gate it passes).
  std::string jobs_v2 = jobs_v1 + "    gates: {max_rotation_residual_deg: 45}\n";
  write_text(d / "manifest.yaml", std::string(kDefaults) + jobs_v2);
  const BatchResult r2 = run_batch(load_batch_manifest((d / "manifest.yaml").string()), opt);
  EXPECT_EQ(r2.exit_code, 0);
  const BatchJobOutcome& same = row(r2, "same");
  EXPECT_EQ(same.status, JobStatus::skipped_resume);
  EXPECT_EQ(same.exit_code, 0);
  EXPECT_TRUE(same.has_result);  // read back from the previous calibration.yaml
  EXPECT_NEAR(same.q_imu_cam_xyzw[3], row(r1, "same").q_imu_cam_xyzw[3], 1e-9);
  ASSERT_TRUE(same.rotation_residual_rms_after_deg);
  EXPECT_EQ(fs::last_write_time(cal_same), t_same);
  EXPECT_EQ(row(r2, "changed").status, JobStatus::ok);
  EXPECT_NE(fs::last_write_time(cal_changed), t_changed);
  const std::vector<std::string> csv = lines_of(read_text(d / "out" / "summary.csv"));
  ASSERT_EQ(csv.size(), 3u);
  EXPECT_EQ(csv[1].rfind("same,skipped (resume),0,", 0), 0u) << csv[1];

  // A changed input file re-runs the job; without --resume everything runs.
  { std::ofstream(d / "data" / "cam0_vio_openvins.tum", std::ios::app) << "\n"; }
  BatchOptions once = opt;
  once.shard = parse_shard("1/2");  // only 'same'
  const BatchResult r3 = run_batch(load_batch_manifest((d / "manifest.yaml").string()), once);
  ASSERT_EQ(r3.outcomes.size(), 1u);
  EXPECT_EQ(r3.outcomes[0].status, JobStatus::ok) << r3.outcomes[0].message;
  EXPECT_NE(fs::last_write_time(cal_same), t_same);
}

TEST(BatchRun, ResumeKeepsThePreviousExitCode) {
  const fs::path d = sample_dir("batch_resume_gate");
  write_text(d / "manifest.yaml", std::string(kDefaults) + R"(jobs:
  - name: g
    imu: data/imu0.csv
    trajectory: data/cam0_vio_openvins.tum
    estimate: rotation-only
)");
  BatchGateOverrides gates;
  gates.max_rotation_residual_deg = 1e-9;  // from the command line
  BatchOptions opt;
  opt.output_dir = (d / "out").string();
  opt.threads = 1;
  const BatchResult r1 = run_batch(load_batch_manifest((d / "manifest.yaml").string(), gates), opt);
  EXPECT_EQ(r1.exit_code, 4);
  opt.resume = true;
  const BatchResult r2 = run_batch(load_batch_manifest((d / "manifest.yaml").string(), gates), opt);
  EXPECT_EQ(r2.outcomes[0].status, JobStatus::skipped_resume);
  EXPECT_EQ(r2.outcomes[0].exit_code, 4);  // a failed gate stays failed
  EXPECT_NE(r2.outcomes[0].message.find("gate-failed"), std::string::npos) << r2.outcomes[0].message;
  EXPECT_EQ(r2.exit_code, 4);
  // Other command-line gates: a different fingerprint, the job runs again.
  const BatchResult r3 = run_batch(load_batch_manifest((d / "manifest.yaml").string()), opt);
  EXPECT_EQ(r3.outcomes[0].status, JobStatus::ok);
  EXPECT_EQ(r3.exit_code, 0);
}

TEST(BatchSummary, CsvQuotesMessages) {
  BatchJobOutcome o;
  o.name = "x";
  o.status = JobStatus::error;
  o.exit_code = 2;
  o.message = "a, \"b\"";
  const std::vector<std::string> csv = lines_of(batch_summary_csv({o}));
  ASSERT_EQ(csv.size(), 2u);
  EXPECT_EQ(csv[1], "x,error,2,,,,,,,,,,,,0.00,\"a, \"\"b\"\"\"");
  const std::string md = batch_summary_markdown({o});
  EXPECT_NE(md.find("| x | error | 2 |"), std::string::npos);
}

// The summary's time_offset_error_s: (clock_offset_s + time_offset_s) - expect.time_offset_s, as
// the gate compares it; empty without that expectation; read back from calibration.yaml alike.
TEST(BatchSummary, TimeOffsetExpectationErrorColumn) {
  CalibrationResult r;
  r.time_offset_s = 0.0125;
  r.clock_offset_s = 3.0;
  QualityGates g;
  BatchJobOutcome none;
  fill_from_result(none, r, g);
  EXPECT_FALSE(none.time_offset_error_s);
  g.expect_time_offset_s = 3.01;
  BatchJobOutcome o;
  o.name = "j";
  o.status = JobStatus::ok;
  fill_from_result(o, r, g);
  ASSERT_TRUE(o.time_offset_error_s);
  EXPECT_NEAR(*o.time_offset_error_s, 0.0025, 1e-12);
  const std::vector<std::string> csv = lines_of(batch_summary_csv({o}));
  ASSERT_EQ(csv.size(), 2u);
  EXPECT_NE(csv[0].find(",translation_error_m,time_offset_error_s,"), std::string::npos) << csv[0];
  EXPECT_EQ(csv[1].rfind("j,ok,0,,,0.0025,", 0), 0u) << csv[1];
  BatchJobOutcome y;
  fill_from_calibration_yaml(
      y, YAML::Load("q_imu_cam_xyzw: [0, 0, 0, 1]\ntime_offset_s: 0.0125\nclock_offset_s: 3.0\n"), g);
  ASSERT_TRUE(y.time_offset_error_s);
  EXPECT_NEAR(*y.time_offset_error_s, 0.0025, 1e-12);
}

// The markdown's last line counts each job once: skipped (resume) jobs are not also "exit 0".
TEST(BatchSummary, SkippedJobsAreCountedOnce) {
  std::vector<BatchJobOutcome> jobs(5);
  for (size_t k = 0; k < jobs.size(); ++k) {
    jobs[k].name = "j" + std::to_string(k);
    jobs[k].status = JobStatus::skipped_resume;
  }
  jobs[3].status = JobStatus::ok;
  jobs[4].status = JobStatus::gate_failed;
  jobs[4].exit_code = 4;
  const std::string md = batch_summary_markdown(jobs);
  EXPECT_NE(md.find("5 jobs: 1 exit 0, 1 failed, 3 skipped (resume)."), std::string::npos) << md;
}
