// The batch runner (batch.hpp): this shard's jobs on worker threads, then the summaries.
#include "camimu/pipeline/batch.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <filesystem>
#include <mutex>
#include <thread>

#include "camimu/core/errors.hpp"
#include "camimu/core/exit_code.hpp"
#include "camimu/core/log.hpp"
#include "camimu/pipeline/calibrate.hpp"
#include "camimu/pipeline/run_job.hpp"
#include "camimu/report/output_dir.hpp"
#include "camimu/report/write_results.hpp"

namespace fs = std::filesystem;

namespace camimu {
namespace {

std::string join(const std::vector<std::string>& v, const std::string& sep) {
  std::string s;
  for (size_t i = 0; i < v.size(); ++i) s += (i ? sep : "") + v[i];
  return s;
}

}  // namespace

BatchJobOutcome run_batch_job(const BatchJob& job, const std::string& output_dir) {
  BatchJobOutcome o;
  o.name = job.name;
  const auto t0 = std::chrono::steady_clock::now();
  const std::string dir = batch_job_dir(output_dir, job.name);
  try {
    CalibrateConfig config = job.config;
    config.output_dir = dir;
    validate_calibrate_config(config);
    // A stale record must never vouch for results this run is about to replace.
    std::error_code ec;
    fs::remove(fs::path(dir) / "job.yaml", ec);
    log::info("[" + job.name + "] calibrating");
    // Batch outputs carry no wall-clock times unless the manifest asks (outputs.timings: true), so
    // two runs over the same inputs write byte-identical files.
    const JobOutcome job_outcome = run_job(config, output_request(config, dir, false));
    const CalibrationResult& r = job_outcome.result;
    for (const auto& w : r.warnings) log::warn("[" + job.name + "] " + w);
    fill_from_result(o, r, config.gates);
    o.status = job_outcome.status;
    o.exit_code = job_outcome.exit_code;
    if (job_outcome.exit_code == kExitUntrustworthy) {
      o.message = std::string("calibration not trustworthy: status ") + status_name(r.status);
      if (!r.observability.advice.empty()) o.message += "; " + join(r.observability.advice, "; ");
    } else {
      o.message = join(job_outcome.gate_failures, "; ");
    }
    o.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    fs::create_directories(dir, ec);  // an untrustworthy job wrote no results, but keeps its record
    write_file_atomic((fs::path(dir) / "job.yaml").string(), batch_job_record_yaml(job, o));
  } catch (const InputError& e) {
    o.status = JobStatus::error, o.exit_code = kExitInput, o.message = e.what();
  } catch (const UsageError& e) {
    o.status = JobStatus::error, o.exit_code = kExitInput, o.message = e.what();
  } catch (const CalibrationError& e) {
    o.status = JobStatus::error, o.exit_code = kExitUntrustworthy,
    o.message = std::string("calibration not trustworthy: ") + e.what();
  } catch (const std::exception& e) {
    o.status = JobStatus::error, o.exit_code = kExitInternal, o.message = std::string("internal error: ") + e.what();
  } catch (...) {
    o.status = JobStatus::error, o.exit_code = kExitInternal, o.message = "internal error: unknown exception";
  }
  o.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (o.exit_code != 0)
    log::error("[" + job.name + "] " + job_status_name(o.status) + " (exit " + std::to_string(o.exit_code) +
               "): " + o.message);
  return o;
}

BatchResult run_batch(const BatchManifest& manifest, const BatchOptions& options) {
  if (options.output_dir.empty()) throw UsageError("batch: an output directory is required (--output-dir)");
  const auto t0 = std::chrono::steady_clock::now();
  std::error_code ec;
  fs::create_directories(options.output_dir, ec);
  if (ec || !fs::is_directory(options.output_dir))
    throw InputError(options.output_dir, 0, "", "cannot create the output directory: " + ec.message());

  const std::vector<size_t> indices = shard_job_indices(manifest.jobs.size(), options.shard);
  BatchResult result;
  result.outcomes.resize(indices.size());
  std::atomic<size_t> next{0};
  std::mutex done_mutex;
  size_t done = 0;

  auto worker = [&]() {
    for (size_t i = next++; i < indices.size(); i = next++) {
      const BatchJob& job = manifest.jobs[indices[i]];
      BatchJobOutcome o;
      try {
        const auto tj = std::chrono::steady_clock::now();
        std::optional<BatchJobOutcome> skipped;
        if (options.resume) skipped = resume_outcome(job, options.output_dir);
        if (skipped) {
          o = *skipped;
          o.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - tj).count();
          log::info("[" + job.name + "] skipped (resume): results of the same inputs and options exist");
        } else {
          o = run_batch_job(job, options.output_dir);
        }
      } catch (const std::exception& e) {  // never lose a worker (run_batch_job does not throw)
        o.name = job.name, o.status = JobStatus::error, o.exit_code = kExitInternal,
        o.message = std::string("internal error: ") + e.what();
      }
      std::lock_guard<std::mutex> lock(done_mutex);
      result.outcomes[i] = o;
      ++done;
      if (options.on_job_done) {
        try {
          options.on_job_done(done, indices.size(), o);
        } catch (...) {}
      }
    }
  };
  const size_t n_threads = std::max<size_t>(1, std::min(options.threads, indices.size()));
  if (n_threads == 1) {
    worker();
  } else {
    std::vector<std::thread> pool;
    for (size_t t = 0; t < n_threads; ++t) pool.emplace_back(log::carry(worker));  // at the caller's level
    for (auto& t : pool) t.join();
  }

  result.exit_code = combined_exit_code(result.outcomes);
  const std::string base = (fs::path(options.output_dir) / batch_summary_basename(options.shard)).string();
  result.summary_csv_path = base + ".csv";
  result.summary_md_path = base + ".md";
  write_file_atomic(result.summary_csv_path, batch_summary_csv(result.outcomes));
  write_file_atomic(result.summary_md_path, batch_summary_markdown(result.outcomes));
  result.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

}  // namespace camimu
