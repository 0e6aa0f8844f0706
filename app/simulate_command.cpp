// camimu simulate: placeholder until the simulator lands.
#include "camimu/core/errors.hpp"
#include "commands.hpp"

namespace camimu::app {
Command add_simulate_command(CLI::App& app) {
  auto* sub = app.add_subcommand("simulate", "Write a synthetic dataset with known truth (not available yet)");
  sub->allow_extras();
  return {sub, []() -> int { throw UsageError("'camimu simulate' is not implemented yet in this version"); }};
}
}  // namespace camimu::app
