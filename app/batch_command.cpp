// camimu batch: placeholder until the batch capability lands (issue: batch runs).
#include "camimu/core/errors.hpp"
#include "commands.hpp"

namespace camimu::app {
Command add_batch_command(CLI::App& app) {
  auto* sub = app.add_subcommand("batch", "Calibrate many datasets from a manifest (not available yet)");
  sub->allow_extras();
  return {sub, []() -> int { throw UsageError("'camimu batch' is not implemented yet in this version"); }};
}
}  // namespace camimu::app
