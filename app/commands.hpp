// Each subcommand lives in its own file and registers itself on the CLI11 app.
// `run` is called after parsing when that subcommand was chosen; it returns the exit code.
#pragma once
#include <CLI/CLI.hpp>
#include <functional>

#include "camimu/core/exit_code.hpp"

namespace camimu::app {

struct Command {
  CLI::App* sub = nullptr;
  std::function<int()> run;
};

Command add_calibrate_command(CLI::App& app);
Command add_simulate_command(CLI::App& app);
Command add_batch_command(CLI::App& app);
Command add_inspect_command(CLI::App& app);

// Exit codes: camimu::ExitCode (core/exit_code.hpp), shared with batch.

}  // namespace camimu::app
