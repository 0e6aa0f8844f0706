// load_sim_config: presets as a base, overrides, unknown keys with lines, missing keys together.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "camimu/core/errors.hpp"
#include "camimu/sim/sim_config.hpp"
#include "support/paths.hpp"

namespace camimu::sim {
namespace {

std::string write_temp(const std::string& name, const std::string& text) {
  const std::string path = camimu::test::make_temp_dir("sim_cfg") + "/" + name;
  std::ofstream(path) << text;
  return path;
}

TEST(SimConfigYaml, OverridesOnTopOfPreset) {
  const std::string path = write_temp("a.yaml",
                                      "preset: planar\nduration_s: 12.5\nseed: 7\n"
                                      "imu: {rate_hz: 400, gaps: [{start_s: 2, duration_s: 0.5}]}\n"
                                      "camera:\n  time_offset_s: -0.02\n  q_imu_cam_xyzw: [0, 0, 0, 1]\n"
                                      "trajectory_world: {scale: 3}\n");
  const SimConfig c = load_sim_config(path);
  EXPECT_EQ(c.motion.preset, "planar");
  EXPECT_EQ(c.duration_s, 12.5);
  EXPECT_EQ(c.seed, 7u);
  EXPECT_EQ(c.imu.rate_hz, 400.0);
  ASSERT_EQ(c.imu.gaps.size(), 1u);
  EXPECT_EQ(c.camera.time_offset_s, -0.02);
  EXPECT_TRUE(c.camera.R_imu_cam.isIdentity());
  EXPECT_EQ(c.trajectory_world.scale, 3.0);
  EXPECT_EQ(c.motion.rotation_terms_rad.size(), preset("planar").motion.rotation_terms_rad.size());
}

TEST(SimConfigYaml, PresetOverrideReplacesFilePreset) {
  const std::string path = write_temp("b.yaml", "preset: planar\nduration_s: 10\n");
  EXPECT_EQ(load_sim_config(path, "still").motion.preset, "still");
  const std::string no_preset = write_temp("c.yaml", "duration_s: 10\n");
  EXPECT_EQ(load_sim_config(no_preset, "full").motion.preset, "full");
}

TEST(SimConfigYaml, UnknownKeyNamesFileLineAndKey) {
  const std::string path =
      write_temp("d.yaml", "preset: full\nduration_s: 10\ncamera:\n  rate_hz: 20\n  frame_rate: 30\n");
  try {
    load_sim_config(path);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.path(), path);
    EXPECT_EQ(e.line(), 5u);
    EXPECT_EQ(e.field(), "camera.frame_rate");
    EXPECT_EQ(e.message(), "unknown key");
  }
}

// Was a bug: a non-scalar key (`? [a, b]`) made yaml-cpp throw a bad conversion, and simulate
// exited 1 (internal error). It is an input error at the key's line, as in calibrate's config.
TEST(SimConfigYaml, NonScalarKeyIsAnInputError) {
  const std::string path = write_temp("nsk.yaml", "preset: full\nduration_s: 10\nimu:\n  ? [a, b]\n  : 1\n");
  try {
    load_sim_config(path);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.path(), path);
    EXPECT_EQ(e.line(), 4u);
    EXPECT_EQ(e.message(), "keys must be plain names");
  }
}

TEST(SimConfigYaml, MissingRequiredKeysReportedTogether) {
  const std::string path = write_temp("e.yaml", "seed: 3\n");
  try {
    load_sim_config(path);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(e.field().find("duration_s"), std::string::npos);
    EXPECT_NE(e.field().find("preset"), std::string::npos);
  }
}

TEST(SimConfigYaml, BadValuesAreInputErrors) {
  EXPECT_THROW(load_sim_config(write_temp("f.yaml", "preset: nope\nduration_s: 10\n")), InputError);
  EXPECT_THROW(load_sim_config(write_temp("g.yaml", "preset: full\nduration_s: ten\n")), InputError);
  EXPECT_THROW(load_sim_config(write_temp("h.yaml", "preset: full\nduration_s: 10\nimu: {gyro_bias_radps: [1, 2]}\n")),
               InputError);
  EXPECT_THROW(load_sim_config(write_temp("i.yaml", "preset: full\nduration_s: -1\n")), InputError);
  EXPECT_THROW(load_sim_config(write_temp("j.yaml", "preset: full\nduration_s: 10\ncamera: {drop_fraction: 1.5}\n")),
               InputError);
  EXPECT_THROW(load_sim_config("/nonexistent/sim.yaml"), InputError);
}

TEST(SimConfigYaml, SingleAxisReaimsTerms) {
  const std::string path = write_temp("k.yaml", "preset: single-axis\nduration_s: 10\nmotion: {axis: [0, 1, 0]}\n");
  const SimConfig c = load_sim_config(path);
  for (const auto& t : c.motion.rotation_terms_rad) {
    EXPECT_NEAR(t.amplitude.x(), 0.0, 1e-15);
    EXPECT_NEAR(t.amplitude.z(), 0.0, 1e-15);
    EXPECT_GT(t.amplitude.y(), 0.1);
  }
}

// Every shipped example config loads and reproduces its preset's motion.
TEST(SimConfigYaml, ShippedConfigsLoad) {
  const std::vector<std::pair<std::string, std::string>> files = {{"sim_full.yaml", "full"},
                                                                  {"sim_planar.yaml", "planar"},
                                                                  {"sim_yaw_only.yaml", "yaw-only"},
                                                                  {"sim_single_axis.yaml", "single-axis"},
                                                                  {"sim_constant_rate.yaml", "constant-rate"},
                                                                  {"sim_still.yaml", "still"}};
  for (const auto& [file, name] : files) {
    const SimConfig c = load_sim_config(camimu::test::source_dir() + "/configs/" + file);
    EXPECT_EQ(c.motion.preset, name) << file;
    const SimConfig p = preset(name);
    ASSERT_EQ(c.motion.rotation_terms_rad.size(), p.motion.rotation_terms_rad.size()) << file;
    for (size_t i = 0; i < p.motion.rotation_terms_rad.size(); ++i) {
      EXPECT_LT((c.motion.rotation_terms_rad[i].amplitude - p.motion.rotation_terms_rad[i].amplitude).norm(), 1e-9)
          << file;
      EXPECT_NEAR(c.motion.rotation_terms_rad[i].frequency_hz, p.motion.rotation_terms_rad[i].frequency_hz, 1e-9)
          << file;
    }
    EXPECT_LT((c.camera.R_imu_cam - p.camera.R_imu_cam).norm(), 1e-12) << file;
  }
}

}  // namespace
}  // namespace camimu::sim
