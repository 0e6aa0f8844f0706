// Sharding a batch over a cluster (--shard K/N, e.g. one Slurm array task per shard).
#pragma once
#include <cstddef>
#include <string>
#include <vector>

namespace camimu {

// --shard K/N: job i (0-based, manifest order) belongs to shard (i mod N) + 1.
struct Shard {
  size_t k = 1, n = 1;
  bool given = false;  // named summary files (summary.shard-K-of-N.*) when given
};
Shard parse_shard(const std::string& text);  // "K/N", 1 <= K <= N; throws UsageError
bool in_shard(size_t job_index, const Shard& shard);
std::vector<size_t> shard_job_indices(size_t job_count, const Shard& shard);

}  // namespace camimu
