// calibrate -> write -> gates -> exit code (run_job.hpp).
#include "camimu/pipeline/run_job.hpp"

#include <chrono>

#include "camimu/core/log.hpp"
#include "camimu/core/parallel.hpp"
#include "camimu/pipeline/calibrate.hpp"
#include "camimu/pipeline/gates.hpp"
#include "camimu/report/exports.hpp"

namespace camimu {

OutputRequest output_request(const CalibrateConfig& config, const std::string& output_dir, bool timings_default) {
  OutputRequest req;
  req.output_dir = output_dir;
  req.exports = config.exports;
  req.residuals_csv = config.residuals_csv;
  req.report = config.report;
  req.timings = config.timings.value_or(timings_default);
  return req;
}

JobOutcome run_job(const CalibrateConfig& config, const OutputRequest& request) {
  // The job's worker threads (core/parallel.hpp), started once: parallel_chunks hands its chunks
  // to them instead of starting threads (142 on MH_01, 23-43 us each here).
  WorkerPool workers(config.solver.num_threads - 1);
  const WorkerPool::Use use(&workers);
  JobOutcome o;
  o.result = calibrate(config);
  if (untrustworthy(o.result, config)) {
    o.status = JobStatus::untrustworthy;
    o.exit_code = kExitUntrustworthy;
    return o;
  }
  for (const auto& w : export_warnings(o.result, request.exports)) o.result.warnings.push_back(w);
  const auto t0 = std::chrono::steady_clock::now();
  log::progress("write: " + request.output_dir);
  o.files = write_results(o.result, request);
  o.write_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  o.gate_failures = check_gates(o.result, config.gates);
  o.status = o.gate_failures.empty() ? JobStatus::ok : JobStatus::gate_failed;
  o.exit_code = o.gate_failures.empty() ? kExitOk : kExitGateFailed;
  return o;
}

}  // namespace camimu
