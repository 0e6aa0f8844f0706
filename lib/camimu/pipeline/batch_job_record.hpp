// DIR/<name>/job.yaml, the record a batch job writes after its results, and the --resume
// decision that reads it back.
#pragma once
#include <optional>
#include <string>

#include "camimu/pipeline/batch_manifest.hpp"
#include "camimu/pipeline/batch_outcome.hpp"

namespace camimu {

// DIR/<name>: the job's output folder.
std::string batch_job_dir(const std::string& output_dir, const std::string& name);
// The text of job.yaml: name, fingerprint, manifest index, absolute input paths, the outcome and
// the canonical options.
std::string batch_job_record_yaml(const BatchJob& job, const BatchJobOutcome& o);
// The resume decision: the previous outcome when DIR/<name>/ holds results of the same inputs
// (sha256) and options (fingerprint), else nullopt.
std::optional<BatchJobOutcome> resume_outcome(const BatchJob& job, const std::string& output_dir);

}  // namespace camimu
