// The batch summary tables (summary.csv, summary.md: one row per job, docs/batch.md) and the
// combined exit code.
#pragma once
#include <string>
#include <vector>

#include "camimu/pipeline/batch_outcome.hpp"
#include "camimu/pipeline/batch_shard.hpp"

namespace camimu {

// Combined exit code: 0 when every job is 0, else the highest job exit code (max over 1..4).
int combined_exit_code(const std::vector<BatchJobOutcome>& outcomes);

std::string batch_summary_csv(const std::vector<BatchJobOutcome>& outcomes);
std::string batch_summary_markdown(const std::vector<BatchJobOutcome>& outcomes);
// summary.csv / summary.md, or summary.shard-K-of-N.csv / .md when a shard was given.
std::string batch_summary_basename(const Shard& shard);

}  // namespace camimu
