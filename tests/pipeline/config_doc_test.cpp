// docs/config.md lists every key the config parser accepts: the test asks the parser itself, by
// putting an unknown key into each map and reading the "allowed here: ..." list of its error, and
// looks each key up in the document.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "camimu/core/errors.hpp"
#include "camimu/pipeline/config.hpp"
#include "support/paths.hpp"
#include "support/sim_helpers.hpp"

namespace camimu {
namespace {

// The keys the parser allows in the map at `path` ("" = top level; "imu.gyro.columns").
std::vector<std::string> allowed_keys(const std::string& path) {
  std::string yaml, indent;
  std::istringstream parts(path);
  std::string part;
  while (!path.empty() && std::getline(parts, part, '.')) {
    yaml += indent + part + ":\n";
    indent += "  ";
  }
  yaml += indent + "zz_not_a_key: 1\n";
  const std::string file = test::make_temp_dir("config_doc") + "/c.yaml";
  test::write_text(file, yaml);
  try {
    load_calibrate_config(file);
  } catch (const InputError& e) {
    const std::string m = e.message();
    const size_t a = m.find("allowed here: ");
    if (a == std::string::npos) {
      ADD_FAILURE() << path << ": " << m;
      return {};
    }
    std::vector<std::string> keys;
    std::istringstream list(m.substr(a + 14, m.rfind(')') - a - 14));
    std::string k;
    while (std::getline(list, k, ',')) keys.push_back(k.substr(k.find_first_not_of(' ')));
    return keys;
  }
  ADD_FAILURE() << path << ": the unknown key was accepted";
  return {};
}

TEST(ConfigDoc, EveryParserKeyIsDocumented) {
  std::stringstream doc;
  doc << std::ifstream(test::source_dir() + "/docs/config.md").rdbuf();
  const std::string text = doc.str();
  ASSERT_FALSE(text.empty());
  // Every map the parser reads (the nested ones found from their parents would need a value of
  // the right type first, so they are listed; a new map key fails below as undocumented).
  const std::vector<std::string> maps = {"",
                                         "imu",
                                         "imu.columns",
                                         "imu.gyro",
                                         "imu.gyro.columns",
                                         "imu.accel",
                                         "imu.accel.columns",
                                         "trajectory",
                                         "trajectory.columns",
                                         "time_offset",
                                         "extrinsic",
                                         "gyro_bias",
                                         "accel_bias",
                                         "gravity",
                                         "solver",
                                         "observability",
                                         "observability.held_prior_sigma",
                                         "gates",
                                         "expect",
                                         "outputs"};
  size_t n = 0;
  for (const std::string& m : maps) {
    for (const std::string& k : allowed_keys(m)) {
      const std::string full = m.empty() ? k : m + "." + k;
      ++n;
      EXPECT_TRUE(text.find("`" + full + "`") != std::string::npos || text.find("`" + full + ".") != std::string::npos)
          << full << " is not in docs/config.md";
    }
  }
  EXPECT_GT(n, 80u);  // the parser's keys were found (measured: 90)
}

}  // namespace
}  // namespace camimu
