// The input options' table (pipeline/input_options.hpp): every flag and its config key are
// documented, the flags are distinct from calibrate's own, given_input_flags lists what was
// given in the table's order, and config_from reads each flag's words into the config.
#include <gtest/gtest.h>

#include <set>
#include <string>

#include "camimu/pipeline/calibrate_options.hpp"
#include "camimu/pipeline/input_options.hpp"
#include "support/paths.hpp"
#include "support/sim_helpers.hpp"

namespace camimu {
namespace {

TEST(InputOptions, EveryFlagAndKeyIsDocumented) {
  const std::string docs =
      test::read_text(test::source_dir() + "/README.md") + test::read_text(test::source_dir() + "/docs/config.md");
  const std::string config_doc = test::read_text(test::source_dir() + "/docs/config.md");
  for (const InputFlag& f : kInputFlags) {
    const std::string flag = f.flag;
    EXPECT_TRUE(docs.find("`" + flag + "`") != std::string::npos || docs.find("`" + flag + " ") != std::string::npos ||
                docs.find(" " + flag + " ") != std::string::npos)
        << flag << " is not in README.md or docs/config.md";
    if (*f.key) {
      EXPECT_NE(config_doc.find(std::string("`") + f.key + "`"), std::string::npos) << f.key;
    }
  }
}

TEST(InputOptions, FlagsAreDistinctFromEachOtherAndCalibrates) {
  std::set<std::string> flags;
  for (const InputFlag& f : kInputFlags) EXPECT_TRUE(flags.insert(f.flag).second) << f.flag << " twice";
  for (const NumberOption& o : kNumberOptions) EXPECT_EQ(flags.count(o.flag), 0u) << o.flag;
  for (const SwitchOption& o : kSwitchOptions) EXPECT_EQ(flags.count(o.flag), 0u) << o.flag;
  for (const ChoiceOption& o : kChoiceOptions) EXPECT_EQ(flags.count(o.flag), 0u) << o.flag;
}

TEST(InputOptions, GivenFlagsFollowTheTable) {
  InputArgs a;
  a.scale = "free";
  a.imu = "i.csv";
  FlagList l = given_input_flags(a);
  ASSERT_EQ(l.flags.size(), 2u);
  EXPECT_EQ(l.flags[0].first, "--imu");  // the table's order, not the order set
  EXPECT_EQ(l.flags[1].first, "--scale");
  EXPECT_EQ(l.text(), " --imu i.csv --scale free");
  for (const InputFlag& f : kInputFlags) a.*f.value = "x y";
  l = given_input_flags(a);
  ASSERT_EQ(l.flags.size(), kInputFlags.size());
  for (size_t i = 0; i < kInputFlags.size(); ++i) EXPECT_EQ(l.flags[i].first, kInputFlags[i].flag);
  EXPECT_NE(l.text().find("--scale 'x y'"), std::string::npos) << l.text();
}

// Every word a flag takes reaches the config without an error, and a few land where they belong.
TEST(InputOptions, ConfigFromReadsEveryWord) {
  for (const InputFlag& f : kInputFlags)
    for (const char* w : f.words) {
      if (!w) continue;
      InputArgs a;
      a.*f.value = w;
      EXPECT_NO_THROW(config_from(a)) << f.flag << " " << w;
    }
  InputArgs a;
  a.scale = "free";
  a.gyro_unit = "degps";
  a.trajectory_frame = "body";
  a.imu = "imu.csv";
  const CalibrateConfig c = config_from(a);
  EXPECT_TRUE(c.solver.free_scale);
  EXPECT_EQ(c.imu_format.gyro_unit, GyroUnit::degps);
  EXPECT_EQ(c.imu_path, "imu.csv");
  EXPECT_EQ(c.trajectory_format.frame, PoseFrame::body);
}

}  // namespace
}  // namespace camimu
