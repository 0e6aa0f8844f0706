// camimu batch: many calibrations from one manifest, run in parallel, sharded over a cluster,
// resumable, summarised in one table. Every job runs exactly the pipeline of `camimu calibrate`
// (calibrate() -> write_results() -> untrustworthy() / check_gates()), so the two never disagree.
//
// Manifest (YAML, docs/batch.md):
//   defaults: {...calibrate options...}        # optional, the schema of apply_config_yaml
//   jobs:
//     - name: run1                              # unique, [A-Za-z0-9._-]+
//       imu: ../data/imu0.csv                   # shorthand for {path: ...}, or the full imu map
//       trajectory: {path: traj.tum, format: tum}
//       ...per-job overrides of the defaults (maps merge key by key, lists and scalars replace)
// Relative paths resolve against the manifest's folder. Errors name manifest:line.
#pragma once
#include <yaml-cpp/yaml.h>

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "camimu/pipeline/config.hpp"

namespace camimu {

// Gate options given on the batch command line; they apply to (and override the gates of) every job.
struct BatchGateOverrides {
  std::optional<double> max_rotation_residual_deg, max_sigma_rotation_deg, max_sigma_time_offset_s,
      max_sigma_translation_m;
};

struct BatchJob {
  std::string name;
  size_t index = 0;  // 0-based position in the manifest
  size_t line = 0;   // manifest line of the job entry
  CalibrateConfig config;  // effective options (output_dir not set)
  YAML::Node options;      // defaults merged with the job and the command-line gates (as written)
  std::string fingerprint; // sha256 of the canonical dump of `options`
};

struct BatchManifest {
  std::string path;
  std::vector<BatchJob> jobs;
};

// Loads and validates a manifest. Throws InputError naming manifest:line on unknown keys, bad
// values, missing or duplicate or unsafe job names, missing imu/trajectory paths. Input files are
// not opened here (a missing file is that job's error, not the manifest's).
BatchManifest load_batch_manifest(const std::string& path, const BatchGateOverrides& gates = {});
// The same from YAML text (`source` names it in messages, `base_dir` resolves relative paths).
BatchManifest parse_batch_manifest(const std::string& text, const std::string& source, const std::string& base_dir,
                                   const BatchGateOverrides& gates = {});

// --shard K/N: job i (0-based, manifest order) belongs to shard (i mod N) + 1.
struct Shard {
  size_t k = 1, n = 1;
  bool given = false;  // named summary files (summary.shard-K-of-N.*) when given
};
Shard parse_shard(const std::string& text);  // "K/N", 1 <= K <= N; throws UsageError
bool in_shard(size_t job_index, const Shard& shard);
std::vector<size_t> shard_job_indices(size_t job_count, const Shard& shard);

// Canonical text of a YAML node: maps with sorted keys, one fixed layout. Equal options -> equal text.
std::string canonical_yaml(const YAML::Node& node);

// What one job produced, for the summary table.
struct BatchJobOutcome {
  std::string name;
  std::string status;  // ok | untrustworthy | gate-failed | error | skipped (resume)
  int exit_code = 0;   // the exit code `camimu calibrate` would have returned for this job
  std::string message; // gate failures, error text, ...
  double wall_time_s = 0;
  bool has_result = false;  // the fields below are filled
  std::optional<double> rotation_error_deg, translation_error_m;  // vs expect.T_imu_cam
  Eigen::Vector4d q_imu_cam_xyzw = Eigen::Vector4d(0, 0, 0, 1);
  std::optional<Eigen::Vector3d> p_imu_cam_m;
  double time_offset_s = 0;
  std::optional<double> sigma_rotation_max_deg, sigma_translation_max_m, sigma_time_offset_s;
  std::optional<double> rotation_residual_rms_after_deg, position_residual_rms_after_m;
};

struct BatchOptions {
  std::string output_dir;
  size_t threads = 1;  // worker threads (jobs in parallel)
  Shard shard;
  bool resume = false;
  // Called after each job (from a worker thread, serialised by the runner): done of total.
  std::function<void(size_t done, size_t total, const BatchJobOutcome&)> on_job_done;
};

struct BatchResult {
  std::vector<BatchJobOutcome> outcomes;  // this shard's jobs, manifest order
  int exit_code = 0;                      // combined_exit_code(outcomes)
  std::string summary_csv_path, summary_md_path;
  double wall_time_s = 0;
};

// Runs this shard's jobs on `threads` workers, writes DIR/<name>/ per job, DIR/<name>/job.yaml
// after its results, and the summary files. A failing job never stops the others.
BatchResult run_batch(const BatchManifest& manifest, const BatchOptions& options);

// Runs one job now (no resume check); never throws: errors become the outcome.
BatchJobOutcome run_batch_job(const BatchJob& job, const std::string& output_dir);
// The resume decision: the previous outcome when DIR/<name>/ holds results of the same inputs
// (sha256) and options (fingerprint), else nullopt.
std::optional<BatchJobOutcome> resume_outcome(const BatchJob& job, const std::string& output_dir);

// Combined exit code: 0 when every job is 0, else the highest job exit code (max over 1..4).
int combined_exit_code(const std::vector<BatchJobOutcome>& outcomes);

std::string batch_summary_csv(const std::vector<BatchJobOutcome>& outcomes);
std::string batch_summary_markdown(const std::vector<BatchJobOutcome>& outcomes);
// summary.csv / summary.md, or summary.shard-K-of-N.csv / .md when a shard was given.
std::string batch_summary_basename(const Shard& shard);

}  // namespace camimu
