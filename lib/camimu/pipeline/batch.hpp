// camimu batch: many calibrations from one manifest, run in parallel, sharded over a cluster,
// resumable, summarised in one table. Every job runs exactly the pipeline of `camimu calibrate`
// (calibrate() -> write_results() -> untrustworthy() / check_gates()), so the two never disagree.
//
// This header is the whole batch API; the parts live in batch_manifest.hpp, batch_shard.hpp,
// batch_outcome.hpp, batch_job_record.hpp and batch_summary.hpp.
// The manifest format: batch_manifest.hpp and docs/batch.md.
#pragma once
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "camimu/pipeline/batch_job_record.hpp"
#include "camimu/pipeline/batch_manifest.hpp"
#include "camimu/pipeline/batch_outcome.hpp"
#include "camimu/pipeline/batch_shard.hpp"
#include "camimu/pipeline/batch_summary.hpp"

namespace camimu {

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

}  // namespace camimu
