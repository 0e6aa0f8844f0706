// calibrate's options that have both a command-line flag and a config key, declared once each:
// plain numbers (kNumberOptions), switches (kSwitchOptions: a flag that sets a yes/no setting, the
// key its true/false) and choices among words (kChoiceOptions).
#pragma once
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "camimu/pipeline/config.hpp"

namespace camimu {

// One row per option: its config key (yaml_map.key; yaml_map "" for a top-level key), its flag
// and help line, the setting it sets, and the name calibration.yaml's `options` echoes it under
// (nullptr: not echoed). Read by calibrate's command line (app/calibrate_command.cpp: the flags,
// their checks and the copy into the config), the config parser (config.cpp: each map's allowed
// keys, the reading and check of each key), the echo (pipeline/calibrate.cpp) and
// tests/pipeline/calibrate_options_test.cpp (README.md and docs/config.md name every row; the
// flag overrides the key).
struct NumberOption {
  const char* yaml_map;  // "time_offset"
  const char* key;       // "search_window_s"
  const char* flag;      // "--time-offset-window"
  const char* help;
  void (*set)(CalibrateConfig& c, double v);                 // the setting (and what records that it was given)
  std::optional<double> (*value)(const CalibrateConfig& c);  // the setting now (nullopt: unset)
  // Non-null: the value must be > 0 (CLI::PositiveNumber on the flag) and this is the config's
  // error when it is not.
  const char* not_positive;
  const char* echo;
};
extern const std::array<NumberOption, 7> kNumberOptions;

// A yes/no setting: the flag sets it to `flag_sets` (true for --fix-*, false for --no-report), the
// config key to its true/false.
struct SwitchOption {
  const char* yaml_map;  // "extrinsic", or "" for a top-level key
  const char* key;       // "fix_rotation"
  const char* flag;      // "--fix-rotation"
  const char* help;
  bool flag_sets;
  void (*set)(CalibrateConfig& c, bool v);
  bool (*value)(const CalibrateConfig& c);
};
extern const std::array<SwitchOption, 8> kSwitchOptions;

// One word of `choices` (the first ones; nullptr ends a shorter list). `set` takes a checked word.
struct ChoiceOption {
  const char* yaml_map;
  const char* key;
  const char* flag;
  const char* help;
  std::array<const char*, 4> choices;
  void (*set)(CalibrateConfig& c, const std::string& word);
  std::string (*value)(const CalibrateConfig& c);
  const char* echo;
};
extern const std::array<ChoiceOption, 4> kChoiceOptions;

// The words of a nullptr-padded list, in order (a choice's, an input flag's).
template <size_t N>
std::vector<std::string> word_list(const std::array<const char*, N>& words) {
  std::vector<std::string> out;
  for (const char* w : words)
    if (w) out.emplace_back(w);
  return out;
}

// The row's choices as a vector, and as the config's error names them: "a, b or c".
inline std::vector<std::string> choice_words(const ChoiceOption& o) { return word_list(o.choices); }
std::string choice_list(const ChoiceOption& o);

// "time_offset.search_window_s"; "allow_degenerate" for a top-level key.
std::string option_key(const char* yaml_map, const char* key);
template <class Option>
std::string option_key(const Option& o) {
  return option_key(o.yaml_map, o.key);
}

}  // namespace camimu
