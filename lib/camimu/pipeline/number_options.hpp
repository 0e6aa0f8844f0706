// The plain-number options of calibrate that have both a command-line flag and a config key.
#pragma once
#include <array>
#include <optional>
#include <string>

#include "camimu/pipeline/config.hpp"

namespace camimu {

// One row per option: its config key (yaml_map.key), its flag and help line, the setting it
// sets. Read by calibrate's command line (app/calibrate_command.cpp: the flags, their checks and
// the copy into the config), the config parser (config.cpp: each map's allowed keys, the reading
// and range check of each key) and tests/pipeline/number_options_test.cpp (README.md and
// docs/config.md name every row; the flag overrides the key).
struct NumberOption {
  const char* yaml_map;  // "time_offset"
  const char* key;       // "search_window_s"
  const char* flag;      // "--time-offset-window"
  const char* help;
  void (*set)(CalibrateConfig& c, double v);  // the setting (and what records that it was given)
  std::optional<double> (*value)(const CalibrateConfig& c);  // the setting now (nullopt: unset)
  // Non-null: the value must be > 0 (CLI::PositiveNumber on the flag) and this is the config's
  // error when it is not.
  const char* not_positive;
};
extern const std::array<NumberOption, 7> kNumberOptions;

// "time_offset.search_window_s".
std::string number_key(const NumberOption& o);

}  // namespace camimu
