#include "support/paths.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <random>
#include <vector>

namespace fs = std::filesystem;

namespace camimu::test {
std::string source_dir() { return CAMIMU_SOURCE_DIR; }
std::string data_dir() { return source_dir() + "/data"; }
std::string camimu_binary() { return CAMIMU_BINARY; }

std::string shared_euroc_dir() {
  if (const char* env = std::getenv("CAMIMU_SHARED_DATA")) {
    if (fs::is_directory(env)) return env;
  }
  fs::path p = fs::path(source_dir()).parent_path() / "shared" / "data" / "euroc";
  if (fs::is_directory(p)) return p.string();
  return "";
}

std::string generated_ros_recordings_dir() {
  if (const char* env = std::getenv("CAMIMU_ROS_RECORDINGS")) return env;
  for (fs::path dir = fs::path(camimu_binary()).parent_path(); !dir.empty() && dir != dir.root_path();
       dir = dir.parent_path())
    if (fs::exists(dir / "ros_recordings" / "sample.bag")) return (dir / "ros_recordings").string();
  return "";
}

namespace {
// The temp dirs this test process made, removed when it exits: kept when a test failed (to look
// at) or when CAMIMU_KEEP_TEST_DIRS is set. (Before, every ctest run left ~6 000 in /tmp.)
struct TempDirs {
  std::mutex mutex;
  std::vector<fs::path> dirs;
  ~TempDirs() {
    if (std::getenv("CAMIMU_KEEP_TEST_DIRS") || ::testing::UnitTest::GetInstance()->Failed()) return;
    std::error_code ec;
    for (const fs::path& d : dirs) fs::remove_all(d, ec);
  }
};
TempDirs& temp_dirs() {
  static TempDirs t;
  return t;
}
}  // namespace

std::string recording_fixture(const std::string& name) { return source_dir() + "/tests/data/ros/recordings/" + name; }

std::string make_temp_dir(const std::string& tag) {
  std::random_device rd;
  fs::path p = fs::temp_directory_path() / ("camimu_test_" + tag + "_" + std::to_string(rd()));
  fs::create_directories(p);
  TempDirs& t = temp_dirs();
  const std::lock_guard<std::mutex> lock(t.mutex);
  t.dirs.push_back(p);
  return p.string();
}
}  // namespace camimu::test
