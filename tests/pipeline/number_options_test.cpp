// kNumberOptions, the plain-number options of calibrate: every row is documented (its flag in
// README.md's option tables, its key in docs/config.md), its config key reaches its setting and
// nothing else, the flag's value (which calibrate's command line applies with the row's `set`,
// after loading the config) replaces the config's, and a bad value is named by its key.
#include <gtest/gtest.h>

#include <optional>
#include <set>
#include <sstream>
#include <string>

#include "camimu/core/errors.hpp"
#include "camimu/pipeline/config.hpp"
#include "camimu/pipeline/number_options.hpp"
#include "support/paths.hpp"
#include "support/sim_helpers.hpp"

namespace camimu {
namespace {

std::string write_config(const std::string& tag, const std::string& text) {
  const std::string path = test::make_temp_dir(tag) + "/calibrate.yaml";
  test::write_text(path, text);
  return path;
}

// A config setting only the row's key, to `value` (YAML text).
std::string config_with(const NumberOption& o, const std::string& value) {
  return write_config("number_option", std::string(o.yaml_map) + ":\n  " + o.key + ": " + value + "\n");
}

std::string text(const std::optional<double>& v) { return v ? std::to_string(*v) : "unset"; }

TEST(NumberOptions, EveryRowIsDocumented) {
  std::istringstream readme(test::read_text(test::source_dir() + "/README.md"));
  std::string tables, line;  // the table rows of README.md
  while (std::getline(readme, line))
    if (line.rfind("| ", 0) == 0) tables += line + "\n";
  const std::string config_doc = test::read_text(test::source_dir() + "/docs/config.md");
  ASSERT_FALSE(tables.empty());
  ASSERT_FALSE(config_doc.empty());
  for (const NumberOption& o : kNumberOptions) {
    const std::string flag = std::string("`") + o.flag;
    EXPECT_TRUE(tables.find(flag + "`") != std::string::npos || tables.find(flag + " ") != std::string::npos)
        << o.flag << " is not in README.md's option tables";
    EXPECT_NE(config_doc.find("`" + number_key(o) + "`"), std::string::npos)
        << number_key(o) << " is not in docs/config.md";
  }
}

TEST(NumberOptions, FlagsAndKeysAreDistinct) {
  std::set<std::string> flags, keys;
  for (const NumberOption& o : kNumberOptions) {
    EXPECT_EQ(std::string(o.flag).rfind("--", 0), 0u) << o.flag;
    EXPECT_TRUE(flags.insert(o.flag).second) << o.flag << " twice";
    EXPECT_TRUE(keys.insert(number_key(o)).second) << number_key(o) << " twice";
  }
  EXPECT_EQ(flags.size(), kNumberOptions.size());
}

TEST(NumberOptions, ConfigKeySetsItsSettingAndTheFlagOverridesIt) {
  const CalibrateConfig defaults;
  for (const NumberOption& o : kNumberOptions) {
    SCOPED_TRACE(number_key(o));
    CalibrateConfig c = load_calibrate_config(config_with(o, "0.25"));
    EXPECT_TRUE(o.value(c) == std::optional<double>(0.25)) << text(o.value(c));
    for (const NumberOption& other : kNumberOptions) {
      if (&other == &o) continue;
      EXPECT_TRUE(other.value(c) == other.value(defaults)) << number_key(other) << " changed to " << text(other.value(c));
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
    SCOPED_TRACE(number_key(o));
    const std::string path = config_with(o, "abc");
    try {
      load_calibrate_config(path);
      ADD_FAILURE() << "a string was accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(path + ":2: field '" + number_key(o) + "': has the wrong type"),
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
      EXPECT_EQ(std::string(e.what()), negative + ": field '" + number_key(o) + "': " + o.not_positive);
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
