// The option tables of calibrate (pipeline/calibrate_options.hpp): every row is documented (its
// flag in README.md's option tables, its key in docs/config.md), flags and keys are distinct, its
// config key reaches its setting and nothing else, the flag's value (which calibrate's command
// line applies with the row's `set`, after loading the config) replaces the config's, and a bad
// value is named by its key (and line).
#include <gtest/gtest.h>

#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "camimu/core/errors.hpp"
#include "camimu/pipeline/config.hpp"
#include "camimu/pipeline/calibrate_options.hpp"
#include "support/paths.hpp"
#include "support/sim_helpers.hpp"

namespace camimu {
namespace {

using test::write_config;

// A config setting only the row's key, to `value` (YAML text); the key on line 2, or on line 1 for
// a top-level key.
template <class Option>
std::string config_with(const Option& o, const std::string& value) {
  const std::string map = o.yaml_map;
  return write_config("calibrate_option", map.empty() ? std::string(o.key) + ": " + value + "\n"
                                                      : map + ":\n  " + o.key + ": " + value + "\n");
}

// Each row's flag and key, over the three tables.
std::vector<std::pair<std::string, std::string>> flags_and_keys() {
  std::vector<std::pair<std::string, std::string>> rows;
  for (const NumberOption& o : kNumberOptions) rows.emplace_back(o.flag, option_key(o));
  for (const SwitchOption& o : kSwitchOptions) rows.emplace_back(o.flag, option_key(o));
  for (const ChoiceOption& o : kChoiceOptions) rows.emplace_back(o.flag, option_key(o));
  return rows;
}

std::string text(const std::optional<double>& v) { return v ? std::to_string(*v) : "unset"; }

TEST(CalibrateOptions, EveryRowIsDocumented) {
  std::istringstream readme(test::read_text(test::source_dir() + "/README.md"));
  std::string tables, line;  // the table rows of README.md
  while (std::getline(readme, line))
    if (line.rfind("| ", 0) == 0) tables += line + "\n";
  const std::string config_doc = test::read_text(test::source_dir() + "/docs/config.md");
  ASSERT_FALSE(tables.empty());
  ASSERT_FALSE(config_doc.empty());
  for (const auto& [flag, key] : flags_and_keys()) {
    EXPECT_TRUE(tables.find("`" + flag + "`") != std::string::npos ||
                tables.find("`" + flag + " ") != std::string::npos)
        << flag << " is not in README.md's option tables";
    EXPECT_NE(config_doc.find("`" + key + "`"), std::string::npos) << key << " is not in docs/config.md";
  }
}

TEST(CalibrateOptions, FlagsAndKeysAreDistinct) {
  std::set<std::string> flags, keys;
  const auto rows = flags_and_keys();
  for (const auto& [flag, key] : rows) {
    EXPECT_EQ(flag.rfind("--", 0), 0u) << flag;
    EXPECT_TRUE(flags.insert(flag).second) << flag << " twice";
    EXPECT_TRUE(keys.insert(key).second) << key << " twice";
  }
  EXPECT_EQ(flags.size(), rows.size());
}

// A switch's key sets its setting both ways and nothing else; the flag then sets what it sets.
TEST(SwitchOptions, ConfigKeySetsItsSettingAndTheFlagOverridesIt) {
  const CalibrateConfig defaults;
  for (const SwitchOption& o : kSwitchOptions) {
    SCOPED_TRACE(option_key(o));
    for (const bool v : {true, false}) {
      CalibrateConfig c = load_calibrate_config(config_with(o, v ? "true" : "false"));
      EXPECT_EQ(o.value(c), v);
      for (const SwitchOption& other : kSwitchOptions)
        if (&other != &o) {
          EXPECT_EQ(other.value(c), other.value(defaults)) << option_key(other) << " changed";
        }
    }
    CalibrateConfig c = load_calibrate_config(config_with(o, o.flag_sets ? "false" : "true"));
    o.set(c, o.flag_sets);  // the flag, applied after the config
    EXPECT_EQ(o.value(c), o.flag_sets);
    try {
      load_calibrate_config(config_with(o, "perhaps"));
      ADD_FAILURE() << "'perhaps' was accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("field '" + option_key(o) + "'"), std::string::npos) << e.what();
    }
  }
}

// Every word of a choice is read as itself, the flag's word replaces the config's, and a word
// not on the list names the key, its line and the list.
TEST(ChoiceOptions, EveryWordIsReadAndABadOneNamesTheKeyAndTheList) {
  for (const ChoiceOption& o : kChoiceOptions) {
    SCOPED_TRACE(option_key(o));
    const std::vector<std::string> words = choice_words(o);
    ASSERT_GE(words.size(), 2u);
    for (const std::string& w : words) {
      CalibrateConfig c = load_calibrate_config(config_with(o, w));
      EXPECT_EQ(o.value(c), w);
      o.set(c, w == words.front() ? words.back() : words.front());  // the flag
      EXPECT_EQ(o.value(c), w == words.front() ? words.back() : words.front());
    }
    const std::string path = config_with(o, "bogus");
    const size_t line = std::string(o.yaml_map).empty() ? 1 : 2;
    try {
      load_calibrate_config(path);
      ADD_FAILURE() << "'bogus' was accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()), path + ":" + std::to_string(line) + ": field '" + option_key(o) +
                                           "': expected " + choice_list(o) + "; got 'bogus'");
    }
  }
  EXPECT_EQ(choice_list(kChoiceOptions[0]), "full or rotation-only");
}

TEST(NumberOptions, ConfigKeySetsItsSettingAndTheFlagOverridesIt) {
  const CalibrateConfig defaults;
  for (const NumberOption& o : kNumberOptions) {
    SCOPED_TRACE(option_key(o));
    CalibrateConfig c = load_calibrate_config(config_with(o, "0.25"));
    EXPECT_TRUE(o.value(c) == std::optional<double>(0.25)) << text(o.value(c));
    for (const NumberOption& other : kNumberOptions) {
      if (&other == &o) continue;
      EXPECT_TRUE(other.value(c) == other.value(defaults))
          << option_key(other) << " changed to " << text(other.value(c));
    }
    // Only the accelerometer's noise records that it was given (the default is then not replaced).
    const bool records = std::string(o.key) == "accel_noise_density_mps2_sqrthz";
    EXPECT_EQ(c.accel_noise_density_given, records);
    o.set(c, 0.5);  // the flag, applied after the config
    EXPECT_TRUE(o.value(c) == std::optional<double>(0.5)) << text(o.value(c));
    CalibrateConfig flag_only;
    o.set(flag_only, 0.5);
    EXPECT_EQ(flag_only.accel_noise_density_given, records);
  }
}

TEST(NumberOptions, BadValueNamesTheKey) {
  for (const NumberOption& o : kNumberOptions) {
    SCOPED_TRACE(option_key(o));
    const std::string path = config_with(o, "abc");
    try {
      load_calibrate_config(path);
      ADD_FAILURE() << "a string was accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(path + ":2: field '" + option_key(o) + "': has the wrong type"),
                std::string::npos)
          << e.what();
    }
    const std::string negative = config_with(o, "-1");
    if (!o.not_positive) {  // any number here; validate_calibrate_config checks the ranges it has
      EXPECT_TRUE(o.value(load_calibrate_config(negative)) == std::optional<double>(-1));
      continue;
    }
    try {
      load_calibrate_config(negative);
      ADD_FAILURE() << "-1 was accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()), negative + ": field '" + option_key(o) + "': " + o.not_positive);
    }
  }
  // The one row with a range, its message as the user reads it.
  const std::string zero = write_config("number_option", "time_offset: {search_window_s: 0}\n");
  try {
    load_calibrate_config(zero);
    ADD_FAILURE() << "a window of 0 was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              zero + ": field 'time_offset.search_window_s': must be > 0 (leave it out to search the whole overlap)");
  }
}

}  // namespace
}  // namespace camimu
