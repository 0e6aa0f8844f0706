// One calibration job, as `camimu calibrate` and each `camimu batch` job run it:
// calibrate -> write the results (never when untrustworthy, so earlier good results survive) ->
// quality gates -> exit code (core/exit_code.hpp). Errors propagate as the typed exceptions.
#pragma once
#include <string>
#include <vector>

#include "camimu/core/exit_code.hpp"
#include "camimu/analysis/calibration_result.hpp"
#include "camimu/pipeline/batch_outcome.hpp"
#include "camimu/pipeline/config.hpp"
#include "camimu/report/write_results.hpp"

namespace camimu {

struct JobOutcome {
  CalibrationResult result;
  std::vector<std::string> files;          // written; empty when untrustworthy
  std::vector<std::string> gate_failures;  // one line per failed gate
  JobStatus status = JobStatus::ok;        // ok | untrustworthy | gate_failed
  ExitCode exit_code = kExitOk;
  double write_s = 0;  // wall time of writing the files
};

// The files to write for `config` into output_dir; timings unless the config says otherwise
// (`timings_default`: calibrate records them, batch does not).
OutputRequest output_request(const CalibrateConfig& config, const std::string& output_dir, bool timings_default);

JobOutcome run_job(const CalibrateConfig& config, const OutputRequest& request);

}  // namespace camimu
