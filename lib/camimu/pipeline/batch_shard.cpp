// --shard K/N (batch_shard.hpp).
#include "camimu/pipeline/batch_shard.hpp"

#include <cctype>

#include "camimu/core/errors.hpp"

namespace camimu {

Shard parse_shard(const std::string& text) {
  const auto bad = [&]() {
    return UsageError("--shard '" + text + "': expected K/N with 1 <= K <= N, e.g. 2/4 (K = SLURM_ARRAY_TASK_ID)");
  };
  const size_t slash = text.find('/');
  if (slash == std::string::npos || slash == 0 || slash + 1 >= text.size()) throw bad();
  const std::string a = text.substr(0, slash), b = text.substr(slash + 1);
  for (const std::string* s : {&a, &b})
    for (char c : *s)
      if (!std::isdigit(static_cast<unsigned char>(c))) throw bad();
  if (a.size() > 9 || b.size() > 9) throw bad();
  Shard s;
  s.k = std::stoul(a);
  s.n = std::stoul(b);
  s.given = true;
  if (s.n < 1 || s.k < 1 || s.k > s.n) throw bad();
  return s;
}

bool in_shard(size_t job_index, const Shard& shard) { return job_index % shard.n + 1 == shard.k; }

std::vector<size_t> shard_job_indices(size_t job_count, const Shard& shard) {
  std::vector<size_t> out;
  for (size_t i = 0; i < job_count; ++i)
    if (in_shard(i, shard)) out.push_back(i);
  return out;
}

}  // namespace camimu
