// Regressions for bugs found while hardening (fuzzing, docs/hardening.md), each fixed: plain
// assertions, so a regression fails the suite.
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "camimu/core/errors.hpp"
#include "camimu/core/log.hpp"
#include "camimu/io/imu_csv.hpp"
#include "camimu/io/trajectory_reader.hpp"
#include "support/paths.hpp"

extern char** environ;

namespace camimu {
namespace {

// Stamps from -9e18 to +9e18 ns are each in range, but their difference (1.8e19 ns) is not:
// median_step_ns_of (io/parse_util.hpp) subtracts them in int64, which is signed overflow (UB;
// found by imu_csv_fuzz / trajectory_fuzz under UBSan: "parse_util.hpp:137: signed integer
// overflow: 9000000000000000000 - -9000000000000000000"). check_gaps and align_time subtract the
// same way. Expected: an InputError naming the line whose stamp is too far from the previous one.
TEST(Regression, ImuStampSpanBeyondInt64IsRejected) {
  log::set_level(log::Level::quiet);
  const std::string text = "-9000000000000000000,0,0,0,0,0,9.8\n9000000000000000000,0,0,0,0,0,9.8\n";
  try {
    const ImuSeries s = parse_imu_csv_text(text, "span.csv", ImuFormat{});
    FAIL() << "IMU stamps -9e18 and 9e18 ns were accepted (" << s.samples.size()
           << " samples); the step between them overflows int64 (UB in median_step_ns_of)";
  } catch (const InputError& e) {
    // Fixed by rejecting |t| > 2^62 ns: the first line already fails.
    EXPECT_EQ(e.line(), 1u) << e.what();
    EXPECT_EQ(e.field(), "timestamp") << e.what();
  }
}

TEST(Regression, TrajectoryStampSpanBeyondInt64IsRejected) {
  log::set_level(log::Level::quiet);
  const std::string text = "-9000000000 0 0 0 0 0 0 1\n9000000000 0 0 0 0 0 0 1\n";
  try {
    const Trajectory t = parse_trajectory_text(text, "span.tum", TrajectoryFormat{});
    FAIL() << "TUM stamps -9e9 and 9e9 s were accepted (" << t.poses.size()
           << " poses); the step between them overflows int64 (UB in median_step_ns_of)";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 1u) << e.what();
    EXPECT_EQ(e.field(), "timestamp") << e.what();
  }
}

// A config whose map key is not a scalar ("? [a, b]\n: 1") makes check_keys (pipeline/config.cpp)
// call it->first.as<std::string>() outside its YAML::Exception wrapper: the CLI reports
// "internal error: yaml-cpp: error at line 1, column 3: bad conversion" and exits 1 instead of 2.
TEST(Regression, ConfigWithNonScalarKeyIsAnInputError) {
  const std::string dir = test::make_temp_dir("hardening_regression");
  const std::string cfg = dir + "/seq_key.yaml";
  std::ofstream(cfg) << "? [a, b]\n: 1\n";
  const std::string err_path = dir + "/stderr.txt";
  std::vector<std::string> args = {test::camimu_binary(), "calibrate", "--config",     cfg,         "--imu", "x.csv",
                                   "--trajectory",        "y.tum",     "--output-dir", dir + "/out"};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 2, err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = -1;
  ASSERT_EQ(posix_spawn(&pid, argv[0], &fa, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&fa);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << WTERMSIG(status);
  std::stringstream err;
  err << std::ifstream(err_path).rdbuf();
  EXPECT_EQ(WEXITSTATUS(status), 2) << err.str();
  EXPECT_NE(err.str().find("seq_key.yaml:1"), std::string::npos) << err.str();
}

// Found by trajectory_fuzz: after a duplicate stamp the reader makes the new quaternion's sign
// continuous with the pose it replaces, not with the pose before that, so the stored sequence can
// flip sign (trajectory_reader.hpp promises sign continuity). Input: q0 = identity, q1 = 170 deg
// about z, then q2 = -170 deg about z at q1's stamp.
TEST(Regression, DuplicateStampKeepsQuaternionSignContinuous) {
  log::set_level(log::Level::quiet);
  const std::string text = "0.0 0 0 0 0 0 0 1\n0.1 0 0 0 0 0 0.9961947 0.0871557\n0.1 0 0 0 0 0 -0.9961947 0.0871557\n";
  const Trajectory t = parse_trajectory_text(text, "dup.tum", TrajectoryFormat{});
  ASSERT_EQ(t.poses.size(), 2u);
  const double dot = t.poses[0].q_world_cam.coeffs().dot(t.poses[1].q_world_cam.coeffs());
  EXPECT_GE(dot, 0.0) << "the quaternion's sign flips after a duplicate stamp: parse_trajectory_text compared with "
                         "the replaced pose, not poses[n-2]";
}

}  // namespace
}  // namespace camimu
