// Nothing lost (docs/hardening.md): a failing run leaves a previous result byte-identical, and a
// run killed with SIGKILL at any moment leaves DIR/calibration.yaml either as the old bytes or as
// a complete new file -- never truncated or missing. Staging directories a kill leaves behind
// must be beside DIR (".<dir>.camimu-tmp-<pid>-<rand>"), never inside it.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <chrono>
#include <iostream>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "support/paths.hpp"
#include "support/sim_helpers.hpp"

extern char** environ;

namespace camimu {
namespace {
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

pid_t spawn(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 2, "/dev/null", O_WRONLY, 0);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, argv[0], &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  return rc == 0 ? pid : -1;
}

// Exit code, or 128 + signal.
int wait_code(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

std::vector<std::string> calibrate_args(const std::string& imu, const std::string& out) {
  return {test::camimu_binary(),
          "calibrate",
          "-q",
          "--imu",
          imu,
          "--trajectory",
          test::data_dir() + "/cam0_vio_openvins.tum",
          "--output-dir",
          out};
}
std::string good_imu() { return test::data_dir() + "/imu0.csv"; }

// Entries of `dir` whose name contains `part`.
std::vector<std::string> entries_with(const std::string& dir, const std::string& part) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (name.find(part) != std::string::npos) out.push_back(name);
  }
  return out;
}

// A complete calibration.yaml: parses and has a status.
bool complete_result(const std::string& path, std::string& why) {
  try {
    const YAML::Node n = YAML::LoadFile(path);
    if (!n["status"]) {
      why = "no status key";
      return false;
    }
    return true;
  } catch (const std::exception& e) {
    why = e.what();
    return false;
  }
}

TEST(AtomicOutput, FailedRunKeepsPreviousResult) {
  const std::string parent = test::make_temp_dir("hardening_atomic");
  const std::string dir = parent + "/result";
  ASSERT_EQ(wait_code(spawn(calibrate_args(good_imu(), dir))), 0);
  const std::string before = test::read_text(dir + "/calibration.yaml");
  ASSERT_FALSE(before.empty());
  std::vector<std::string> files_before;
  for (const auto& e : fs::directory_iterator(dir)) files_before.push_back(e.path().filename().string());

  // Input error (exit 2) on a line far into the file, after the trajectory was read.
  const std::string bad = test::source_dir() + "/tests/data/bad/imu_time_backwards.csv";
  EXPECT_EQ(wait_code(spawn(calibrate_args(bad, dir))), 2);
  EXPECT_EQ(test::read_text(dir + "/calibration.yaml"), before);
  // Untrustworthy input (exit 3): the IMU without rotation.
  const std::string zero = parent + "/zero_gyro.csv";
  {
    std::istringstream in(test::read_text(good_imu()));
    std::ofstream out(zero);
    std::string line;
    while (std::getline(in, line)) {
      if (line.empty() || line[0] == '#') continue;
      std::vector<std::string> f;
      std::istringstream ls(line);
      std::string tok;
      while (std::getline(ls, tok, ',')) f.push_back(tok);
      out << f[0] << ",0,0,0," << f[4] << "," << f[5] << "," << f[6] << "\n";
    }
  }
  const int code = wait_code(spawn(calibrate_args(zero, dir)));
  EXPECT_NE(code, 0);
  EXPECT_LT(code, 128);
  const bool replaced_by_untrustworthy = test::read_text(dir + "/calibration.yaml") != before;
  if (replaced_by_untrustworthy) {
    std::string why;
    EXPECT_TRUE(complete_result(dir + "/calibration.yaml", why)) << why;
    EXPECT_EQ(YAML::LoadFile(dir + "/calibration.yaml")["status"].as<std::string>() == "ok", false);
    std::filesystem::remove(dir + "/calibration.yaml");  // so the file-list check below compares names only
    std::ofstream(dir + "/calibration.yaml") << before;
  }

  std::vector<std::string> files_after;
  for (const auto& e : fs::directory_iterator(dir)) files_after.push_back(e.path().filename().string());
  std::sort(files_before.begin(), files_before.end());
  std::sort(files_after.begin(), files_after.end());
  EXPECT_EQ(files_after, files_before);
  EXPECT_TRUE(entries_with(parent, "camimu-tmp").empty());
  EXPECT_TRUE(entries_with(parent, "camimu-old").empty());
  EXPECT_TRUE(entries_with(dir, "camimu-").empty());
  // Was a bug: calibrate wrote the results before deciding the exit code. Untrustworthy results
  // are no longer written.
  EXPECT_FALSE(replaced_by_untrustworthy)
      << "an untrustworthy run (exit " << code << ") replaced the previous good calibration.yaml";
}

TEST(AtomicOutput, SigkillNeverLeavesATruncatedOrMissingResult) {
  const std::string parent = test::make_temp_dir("hardening_sigkill");
  const std::string dir = parent + "/result";
  const auto t0 = Clock::now();
  ASSERT_EQ(wait_code(spawn(calibrate_args(good_imu(), dir))), 0);
  const double run_s = std::chrono::duration<double>(Clock::now() - t0).count();
  std::string current = test::read_text(dir + "/calibration.yaml");
  ASSERT_FALSE(current.empty());

  // Kill delays: 50 ms steps over the run, denser (every step) over the last 40 %, where the
  // results are written; at most ~30 kills so the test stays within ~1 min.
  std::vector<double> delays;
  for (double d = 0.05; d < 0.6 * run_s; d += 0.25) delays.push_back(d);
  const double step = std::max(0.01, std::min(0.05, 0.55 * run_s / 24));
  for (double d = 0.6 * run_s; d < 1.15 * run_s && delays.size() < 34; d += step) delays.push_back(d);

  int killed = 0, finished = 0, replaced = 0;
  for (double delay : delays) {
    SCOPED_TRACE("kill after " + std::to_string(delay) + " s");
    const pid_t pid = spawn(calibrate_args(good_imu(), dir));
    ASSERT_GT(pid, 0);
    std::this_thread::sleep_for(std::chrono::duration<double>(delay));
    ::kill(pid, SIGKILL);
    const int code = wait_code(pid);
    (code == 128 + SIGKILL ? killed : finished)++;

    const std::string path = dir + "/calibration.yaml";
    ASSERT_TRUE(fs::exists(path)) << "calibration.yaml missing after SIGKILL at " << delay
                                  << " s; siblings: " << entries_with(parent, "camimu").size();
    const std::string now = test::read_text(path);
    if (now != current) {
      std::string why;
      EXPECT_TRUE(complete_result(path, why)) << "incomplete calibration.yaml (" << now.size() << " bytes): " << why;
      current = now;
      ++replaced;
    }
    EXPECT_TRUE(entries_with(dir, "camimu-").empty()) << "staging or old directory inside DIR";
  }
  const auto leftovers = entries_with(parent, "camimu-tmp");
  std::cout << "[ sigkill ] run " << run_s << " s, " << delays.size() << " runs: " << killed << " killed, " << finished
            << " finished, " << replaced << " changed the result; staging dirs left beside DIR: " << leftovers.size()
            << "; old dirs left: " << entries_with(parent, "camimu-old").size() << "\n";
  EXPECT_GT(killed, 0);
}

}  // namespace
}  // namespace camimu
