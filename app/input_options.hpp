// The input options calibrate and inspect share (pipeline/input_options.hpp): registered with a
// subcommand from kInputFlags.
#pragma once
#include <CLI/CLI.hpp>

#include "camimu/pipeline/input_options.hpp"

namespace camimu::app {

void add_input_options(CLI::App* sub, InputArgs& args);

}  // namespace camimu::app
