// Bad-input corpus (tests/data/bad/cases.yaml, docs/hardening.md): every reader case runs the
// reader in process and checks the exact outcome; every calibrate case runs the camimu binary on
// companion files derived from the bundled sample and checks the exit code and stderr.
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "camimu/core/errors.hpp"
#include "camimu/core/log.hpp"
#include "camimu/io/imu_csv.hpp"
#include "camimu/io/trajectory_reader.hpp"
#include "support/paths.hpp"
#include "support/sim_helpers.hpp"

extern char** environ;

namespace camimu {
namespace {
namespace fs = std::filesystem;

std::string bad_dir() { return test::source_dir() + "/tests/data/bad"; }


void write_file(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

struct RunResult {
  bool signaled = false;
  int signal = 0;
  int exit_code = -1;
  std::string err;
};

// Runs argv (no shell) with stdout discarded and stderr captured.
RunResult run(const std::vector<std::string>& args, const std::string& err_path) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 2, err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = 0;
  RunResult r;
  const int rc = posix_spawn(&pid, argv[0], &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) {
    r.err = "posix_spawn failed";
    return r;
  }
  int status = 0;
  waitpid(pid, &status, 0);
  r.signaled = WIFSIGNALED(status);
  r.signal = r.signaled ? WTERMSIG(status) : 0;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.err = test::read_text(err_path);
  return r;
}

// ---- reader cases ----

ImuFormat imu_format_of(const YAML::Node& c) {
  ImuFormat f;
  const std::string name = c["format"] ? c["format"].as<std::string>() : "euroc";
  if (name == "generic") f.kind = ImuFormat::Kind::generic;
  if (c["delimiter"]) f.delimiter = c["delimiter"].as<std::string>().at(0);
  return f;
}

TrajectoryFormat trajectory_format_of(const YAML::Node& c) {
  TrajectoryFormat f;
  const std::string name = c["format"] ? c["format"].as<std::string>() : "tum";
  if (name == "euroc_csv") f.kind = TrajectoryFormat::Kind::euroc_csv;
  if (name == "generic") f.kind = TrajectoryFormat::Kind::generic;
  if (c["delimiter"]) f.delimiter = c["delimiter"].as<std::string>().at(0);
  return f;
}

std::string generated_text(const YAML::Node& g) {
  const std::string unit = g["repeat"].as<std::string>();
  const size_t bytes = g["bytes"].as<size_t>();
  std::string s;
  s.reserve(bytes + unit.size());
  while (s.size() < bytes) s += unit;
  s.resize(bytes);
  return s;
}

struct ReaderOutcome {
  bool ok = false;
  size_t count = 0;
  std::vector<std::string> warnings;
  std::string message, field;
  size_t line = 0;
};

ReaderOutcome run_reader(const YAML::Node& c) {
  const std::string kind = c["kind"].as<std::string>();
  const bool from_file = static_cast<bool>(c["file"]);
  const std::string path = from_file ? bad_dir() + "/" + c["file"].as<std::string>() : "generated.txt";
  const std::string text = from_file ? "" : generated_text(c["generate"]);
  ReaderOutcome o;
  try {
    if (kind == "imu") {
      const ImuSeries s =
          from_file ? read_imu_csv(path, imu_format_of(c)) : parse_imu_csv_text(text, path, imu_format_of(c));
      o.count = s.samples.size();
      o.warnings = s.warnings;
    } else {
      const Trajectory t = from_file ? read_trajectory(path, trajectory_format_of(c))
                                     : parse_trajectory_text(text, path, trajectory_format_of(c));
      o.count = t.poses.size();
      o.warnings = t.warnings;
    }
    o.ok = true;
  } catch (const InputError& e) {
    o.message = e.message();
    o.field = e.field();
    o.line = e.line();
  }
  return o;
}

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : " | ") + x;
  return s;
}

void check_reader_case(const YAML::Node& c) {
  const std::string name = c["name"].as<std::string>();
  SCOPED_TRACE(name);
  // No wall-clock limit here (it failed under ASan on a busy machine): a reader that hangs on a
  // case is stopped by ctest's per-test TIMEOUT.
  const ReaderOutcome o = run_reader(c);
  const YAML::Node expect = c["expect"];
  if (expect["error"]) {
    const YAML::Node e = expect["error"];
    ASSERT_FALSE(o.ok) << name << ": accepted (" << o.count << " records), expected an error";
    EXPECT_NE(o.message.find(e["message"].as<std::string>()), std::string::npos)
        << name << ": message '" << o.message << "'";
    EXPECT_EQ(o.line, e["line"].as<size_t>()) << name << ": " << o.message;
    EXPECT_EQ(o.field, e["field"].as<std::string>()) << name << ": " << o.message;
  } else {
    const YAML::Node a = expect["accepted"];
    ASSERT_TRUE(o.ok) << name << ": rejected at line " << o.line << " field '" << o.field << "': " << o.message;
    EXPECT_EQ(o.count, a["count"].as<size_t>()) << name;
    if (a["warning"]) {
      EXPECT_NE(join(o.warnings).find(a["warning"].as<std::string>()), std::string::npos)
          << name << ": warnings: " << join(o.warnings);
    } else {
      EXPECT_TRUE(o.warnings.empty()) << name << ": unexpected warnings: " << join(o.warnings);
    }
  }
}

YAML::Node load_cases() { return YAML::LoadFile(bad_dir() + "/cases.yaml")["cases"]; }

TEST(BadInput, CorpusFilesAreSmall) {
  uintmax_t total = 0;
  for (const auto& e : fs::directory_iterator(bad_dir())) total += fs::file_size(e.path());
  EXPECT_LT(total, 200u * 1024u);
}

TEST(BadInput, ReaderCases) {
  const log::Level saved = log::level();
  log::set_level(log::Level::quiet);  // the reader logs its warnings; the test checks them itself
  size_t n = 0;
  for (const auto& c : load_cases()) {
    const std::string kind = c["kind"].as<std::string>();
    if (kind != "imu" && kind != "trajectory") continue;
    check_reader_case(c);
    ++n;
  }
  log::set_level(saved);
  EXPECT_GE(n, 20u);
}

// ---- calibrate cases: companion files derived from the bundled sample ----

using Rows = std::vector<std::vector<std::string>>;

// Data lines of a text file split at `delim` (' ' = blanks); comment and blank lines dropped.
Rows data_rows(const std::string& path, char delim) {
  Rows rows;
  std::istringstream in(test::read_text(path));
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> f;
    std::istringstream ls(line);
    std::string tok;
    if (delim == ' ') {
      while (ls >> tok) f.push_back(tok);
    } else {
      while (std::getline(ls, tok, delim)) f.push_back(tok);
    }
    rows.push_back(f);
  }
  return rows;
}

std::string join_rows(const Rows& rows, const std::string& delim, const std::string& header) {
  std::string s = header + "\n";
  for (const auto& r : rows) {
    for (size_t i = 0; i < r.size(); ++i) s += (i ? delim : "") + r[i];
    s += "\n";
  }
  return s;
}

int64_t tum_ns(const std::string& t) { return static_cast<int64_t>(std::llround(std::stod(t) * 1e9 / 1e3)) * 1000; }

class Companions {
 public:
  Companions() : dir_(test::make_temp_dir("hardening_companions")) {
    imu_ = data_rows(test::data_dir() + "/imu0.csv", ',');
    traj_ = data_rows(test::data_dir() + "/cam0_vio_openvins.tum", ' ');
  }

  std::string imu(const std::string& transform) {
    if (transform == "none") return test::data_dir() + "/imu0.csv";
    Rows rows = imu_;
    if (transform == "zero_gyro") {
      for (auto& r : rows) r[1] = r[2] = r[3] = "0";
    } else if (transform == "gyro_times_57_3") {
      for (auto& r : rows)
        for (int k = 1; k <= 3; ++k) r[k] = fmt(std::stod(r[k]) * 57.29577951308232);
    } else if (transform == "swap_gyro_accel") {
      for (auto& r : rows) r = {r[0], r[4], r[5], r[6], r[1], r[2], r[3]};
    } else if (transform == "other_recording") {
      // The values in reverse order: another motion. (The values of 20 s later, used before, are
      // the same motion 20 s apart, which the whole-overlap search now finds and calibrates.)
      const Rows orig = rows;
      for (size_t k = 0; k < rows.size(); ++k) {
        const auto& o = orig[orig.size() - 1 - k];
        rows[k] = {rows[k][0], o[1], o[2], o[3], o[4], o[5], o[6]};
      }
    } else if (transform == "first_25s") {
      const int64_t end = std::stoll(rows.front()[0]) + 25'000'000'000LL;
      Rows keep;
      for (auto& r : rows)
        if (std::stoll(r[0]) < end) keep.push_back(r);
      rows = keep;
    } else {
      ADD_FAILURE() << "unknown imu transform " << transform;
    }
    const std::string path = dir_ + "/imu_" + transform + ".csv";
    write_file(path, join_rows(rows, ",", "#timestamp [ns],wx,wy,wz,ax,ay,az"));
    return path;
  }

  std::string trajectory(const std::string& transform) {
    if (transform == "none") return test::data_dir() + "/cam0_vio_openvins.tum";
    Rows rows = traj_;
    if (transform == "freeze_quaternion") {
      for (auto& r : rows)
        for (int k = 4; k < 8; ++k) r[k] = traj_.front()[k];
    } else if (transform == "first_pose_only") {
      rows.resize(1);
    } else if (transform == "quaternion_wxyz") {  // qw qx qy qz written where qx qy qz qw belong
      for (auto& r : rows) r = {r[0], r[1], r[2], r[3], r[7], r[4], r[5], r[6]};
    } else if (transform == "inverse_poses") {  // T_cam_world written where T_world_cam belongs
      for (auto& r : rows) {
        const Eigen::Quaterniond q(std::stod(r[7]), std::stod(r[4]), std::stod(r[5]), std::stod(r[6]));
        const Eigen::Vector3d p(std::stod(r[1]), std::stod(r[2]), std::stod(r[3]));
        const Eigen::Quaterniond qi = q.conjugate();
        const Eigen::Vector3d pi = -(qi * p);
        r = {r[0], fmt(pi.x()), fmt(pi.y()), fmt(pi.z()), fmt(qi.x()), fmt(qi.y()), fmt(qi.z()), fmt(qi.w())};
      }
    } else if (transform == "after_24_5s") {  // poses from 0.5 s before the end of imu first_25s
      const int64_t imu_t0 = std::stoll(imu_.front()[0]);
      int64_t imu_end = imu_t0;
      for (const auto& r : imu_)
        if (std::stoll(r[0]) < imu_t0 + 25'000'000'000LL) imu_end = std::stoll(r[0]);
      Rows keep;
      for (auto& r : rows)
        if (tum_ns(r[0]) >= imu_end - 500'000'000LL) keep.push_back(r);
      rows = keep;
    } else {
      ADD_FAILURE() << "unknown trajectory transform " << transform;
    }
    const std::string path = dir_ + "/traj_" + transform + ".tum";
    write_file(path, join_rows(rows, " ", "# timestamp[s] tx ty tz qx qy qz qw"));
    return path;
  }

  const std::string& dir() const { return dir_; }

 private:
  static std::string fmt(double v) {
    char b[64];
    std::snprintf(b, sizeof b, "%.17g", v);
    return b;
  }
  std::string dir_;
  Rows imu_, traj_;
};

// Runs every calibrate case. A known bug is written as a case that expects the right behaviour,
// so it fails until fixed; `bug:` entries (the old skip mechanism) are rejected.
void run_calibrate_cases() {
  Companions comp;
  size_t n = 0;
  for (const auto& c : load_cases()) {
    if (c["kind"].as<std::string>() != "calibrate") continue;
    EXPECT_FALSE(c["bug"]) << c["name"].as<std::string>() << ": `bug:` cases are not skipped any more; expect the fix";
    ++n;
    const std::string name = c["name"].as<std::string>();
    SCOPED_TRACE(name);
    std::vector<std::string> args = {test::camimu_binary(),
                                     "calibrate",
                                     "--imu",
                                     comp.imu(c["imu"].as<std::string>()),
                                     "--trajectory",
                                     comp.trajectory(c["trajectory"].as<std::string>()),
                                     "--output-dir",
                                     comp.dir() + "/out_" + name,
                                     "--no-report",
                                     "--no-residuals-csv"};
    if (c["config"]) {
      const std::string cfg = comp.dir() + "/" + name + ".yaml";
      write_file(cfg, c["config"].as<std::string>() + "\n");
      args.push_back("--config");
      args.push_back(cfg);
    }
    const RunResult r = run(args, comp.dir() + "/" + name + ".stderr");
    ASSERT_FALSE(r.signaled) << name << ": killed by signal " << r.signal << "\n" << r.err;
    ASSERT_LT(r.exit_code, 128) << name << "\n" << r.err;
    EXPECT_EQ(r.exit_code, c["expect"]["exit"].as<int>()) << name << " stderr:\n" << r.err;
    for (const auto& s : c["expect"]["stderr"])
      EXPECT_NE(r.err.find(s.as<std::string>()), std::string::npos)
          << name << ": stderr lacks '" << s.as<std::string>() << "':\n"
          << r.err;
  }
  EXPECT_GE(n, 5u);
}

TEST(BadInput, CalibrateCases) { run_calibrate_cases(); }

}  // namespace
}  // namespace camimu
