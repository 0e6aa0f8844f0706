// The real camimu binary: exit codes (docs/design.md §2), messages, and the atomic output directory.
#include <gtest/gtest.h>

#include <cctype>
#include <filesystem>
#include <fstream>
#include <functional>
#include <vector>
#include <cmath>
#include <cstdio>
#include <algorithm>
#include <sstream>
#include <string>

#include <yaml-cpp/yaml.h>

#include "support/paths.hpp"
#include "support/sim_helpers.hpp"

namespace camimu {
namespace {

namespace fs = std::filesystem;
using test::sh_quote;

struct CliRun {
  int code = -1;
  std::string out, err;
};

// Runs `camimu ARGS` (ARGS already shell-quoted where needed) from the project root.
CliRun camimu(const std::string& args) {
  static int counter = 0;
  const std::string dir = test::make_temp_dir("cli_io");
  const std::string out = dir + "/stdout" + std::to_string(counter) + ".txt";
  const std::string err = dir + "/stderr" + std::to_string(counter++) + ".txt";
  CliRun r;
  r.code = test::run_command(
      "cd " + sh_quote(test::source_dir()) + " && " + sh_quote(test::camimu_binary()) + " " + args, out, err);
  r.out = test::read_text(out);
  r.err = test::read_text(err);
  return r;
}

using test::contains;

TEST(Cli, Version) {
  const CliRun r = camimu("--version");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(contains(r.out + r.err, "camimu ")) << r.out;
  // A version number: at least one digit after "camimu ".
  const std::string all = r.out + r.err;
  const size_t p = all.find("camimu ");
  ASSERT_NE(p, std::string::npos);
  EXPECT_TRUE(std::isdigit(static_cast<unsigned char>(all[p + 7]))) << all;
}

TEST(Cli, CalibrateHelp) {
  const CliRun r = camimu("calibrate --help");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "time_offset_s")) << r.out;
  EXPECT_TRUE(contains(r.out, "Exit codes")) << r.out;
}

TEST(Cli, NoSubcommandIsUsageError) {
  const CliRun r = camimu("");
  EXPECT_EQ(r.code, 2) << r.out << r.err;
}

TEST(Cli, CalibrateWithoutInputsListsBothMissingSettings) {
  const std::string dir = test::make_temp_dir("cli_noinputs");
  const CliRun r = camimu("calibrate -o " + sh_quote(dir + "/out"));
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_TRUE(contains(r.err, "imu")) << r.err;
  EXPECT_TRUE(contains(r.err, "trajectory")) << r.err;
  EXPECT_TRUE(contains(r.err, "--imu")) << r.err;
  EXPECT_TRUE(contains(r.err, "--trajectory")) << r.err;
  EXPECT_FALSE(fs::exists(dir + "/out"));

  const CliRun r2 = camimu("calibrate");  // nothing at all: output dir reported too
  EXPECT_EQ(r2.code, 2) << r2.err;
  EXPECT_TRUE(contains(r2.err, "--imu")) << r2.err;
  EXPECT_TRUE(contains(r2.err, "--trajectory")) << r2.err;
}

TEST(Cli, CalibrateBundledSample) {
  const std::string out = test::make_temp_dir("cli_sample") + "/out";
  const CliRun r = camimu("calibrate --config data/calibrate.yaml -o " + sh_quote(out));
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::exists(out + "/calibration.yaml"));
  EXPECT_TRUE(fs::exists(out + "/camchain-imucam.yaml"));
  EXPECT_TRUE(contains(test::read_text(out + "/calibration.yaml"), "status: ok"));
}

// -v prints every stage's time (issue 9) on stderr, write included; the default level does not.
TEST(Cli, VerbosePrintsStageTimes) {
  const std::string dir = test::make_temp_dir("cli_stages");
  const CliRun v = camimu("calibrate -v --config data/calibrate.yaml -o " + sh_quote(dir + "/v"));
  ASSERT_EQ(v.code, 0) << v.err;
  for (const char* stage :
       {"stage times [s]:", " read ", " align ", " step1 ", " step2 ", " analyse ", " write ", "total "})
    EXPECT_TRUE(contains(v.err, stage)) << stage << " missing in:\n" << v.err;
  const CliRun quiet = camimu("calibrate --config data/calibrate.yaml -o " + sh_quote(dir + "/q"));
  ASSERT_EQ(quiet.code, 0) << quiet.err;
  EXPECT_FALSE(contains(quiet.err, "stage times")) << quiet.err;
}

// Input files named 2024 and 1e3 (the bundled sample copied): their paths are strings in
// calibration.yaml (quoted, so yaml.safe_load and yaml-cpp read "2024") and in calibration.json.
TEST(Cli, NumericLookingInputPathsStayStrings) {
  const std::string dir = test::make_temp_dir("cli_numeric_paths");
  fs::copy_file(test::data_dir() + "/imu0.csv", dir + "/2024");
  fs::copy_file(test::data_dir() + "/cam0_vio_openvins.tum", dir + "/1e3");
  const int code = test::run_command("cd " + sh_quote(dir) + " && " + sh_quote(test::camimu_binary()) +
                                         " calibrate --imu 2024 --trajectory 1e3 --gyro-noise-density 1.6968e-4"
                                         " --accel-noise-density 2.0e-3 --export json -o out",
                                     dir + "/stdout.txt", dir + "/stderr.txt");
  ASSERT_EQ(code, 0) << test::read_text(dir + "/stderr.txt");
  const YAML::Node inputs = YAML::LoadFile(dir + "/out/calibration.yaml")["inputs"];
  const auto expect_string = [](const YAML::Node& node, const std::string& value) {
    EXPECT_EQ(node.Tag(), "!") << value << " is not quoted";
    EXPECT_EQ(node.as<std::string>(), value);
  };
  expect_string(inputs["imu"]["path"], "2024");
  expect_string(inputs["trajectory"]["path"], "1e3");
  const std::string json = test::read_text(dir + "/out/calibration.json");
  EXPECT_TRUE(contains(json, "\"path\": \"2024\"")) << json;
  EXPECT_TRUE(contains(json, "\"path\": \"1e3\"")) << json;
  EXPECT_FALSE(contains(json, "\"path\": 2024")) << json;
  EXPECT_FALSE(contains(json, "\"path\": 1e3")) << json;
}

// Progress: the stage names of a run go to stderr on a terminal (script(1) gives the run one) and
// with -v; not when stderr is a file (tests, scripts), and not with -q.
TEST(Cli, ProgressOnATerminalOrWithVerbose) {
  if (std::system("command -v script >/dev/null 2>&1") != 0) GTEST_SKIP() << "script(1) absent";
  const std::string dir = test::make_temp_dir("cli_progress");
  auto on_terminal = [&](const std::string& flags, const std::string& name) {
    const std::string command = "cd " + sh_quote(test::source_dir()) + " && " + sh_quote(test::camimu_binary()) +
                                " calibrate " + flags + " --config data/calibrate.yaml --no-report -o " +
                                sh_quote(dir + "/" + name);
    CliRun r;
    r.code = test::run_command("script -qec " + sh_quote(command) + " /dev/null", dir + "/" + name + ".out",
                               dir + "/" + name + ".err");
    r.out = test::read_text(dir + "/" + name + ".out");  // the terminal's text: stdout and stderr
    return r;
  };
  const CliRun tty = on_terminal("", "tty");
  ASSERT_EQ(tty.code, 0) << tty.out;
  for (const char* stage : {"camimu: read: ", "camimu: align: ", "camimu: step 1: ", "camimu: step 2: ",
                            "camimu: analyse: ", "camimu: write: "})
    EXPECT_TRUE(contains(tty.out, stage)) << stage << " missing in:\n" << tty.out;
  EXPECT_FALSE(contains(tty.out, "stage times")) << tty.out;  // progress is not -v's info
  const CliRun quiet = on_terminal("-q", "quiet");
  ASSERT_EQ(quiet.code, 0) << quiet.out;
  EXPECT_FALSE(contains(quiet.out, "step 1: ")) << quiet.out;
  const CliRun file = camimu("calibrate --config data/calibrate.yaml --no-report -o " + sh_quote(dir + "/file"));
  ASSERT_EQ(file.code, 0) << file.err;
  EXPECT_FALSE(contains(file.err, "step 1: ")) << file.err;
  const CliRun verbose =
      camimu("calibrate -v --config data/calibrate.yaml --no-report -o " + sh_quote(dir + "/verbose"));
  ASSERT_EQ(verbose.code, 0) << verbose.err;
  EXPECT_TRUE(contains(verbose.err, "camimu: step 1: ")) << verbose.err;
}

// A still dataset cannot determine anything: exit 3.
TEST(Cli, StillDatasetIsUntrustworthy) {
  const std::string tmp = test::make_temp_dir("cli_still");
  const CliRun sim = camimu("simulate --preset still --output-dir " + sh_quote(tmp + "/sim"));
  ASSERT_EQ(sim.code, 0) << sim.err;
  ASSERT_TRUE(fs::exists(tmp + "/sim/calibrate.yaml"));
  const std::string out = tmp + "/out";
  const CliRun r = camimu("calibrate --config " + sh_quote(tmp + "/sim/calibrate.yaml") + " -o " + sh_quote(out));
  std::cout << "still: exit " << r.code << ", stderr:\n" << r.err << std::endl;
  EXPECT_EQ(r.code, 3) << r.err;
  // The pipeline throws CalibrationError before anything is written: no results at all.
  EXPECT_FALSE(fs::exists(out + "/calibration.yaml"));
  EXPECT_FALSE(fs::exists(out));
}

// A spin at a constant rate (the constant-rate preset) leaves R_imu_cam about the spin axis
// undetermined: exit 3 with the axis advice and nothing written; with --allow-degenerate exit 0
// and calibration.yaml says so (status, null rotation sigma, the single-axis statistics).
TEST(Cli, ConstantRateSpinIsDegenerate) {
  const std::string tmp = test::make_temp_dir("cli_spin");
  const CliRun sim = camimu("simulate --preset constant-rate --output-dir " + sh_quote(tmp + "/sim"));
  ASSERT_EQ(sim.code, 0) << sim.err;
  const std::string cfg = sh_quote(tmp + "/sim/calibrate.yaml");
  const CliRun r = camimu("calibrate --config " + cfg + " -o " + sh_quote(tmp + "/out"));
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_TRUE(contains(r.err, "R_imu_cam about the rotation axis")) << r.err;
  EXPECT_FALSE(fs::exists(tmp + "/out"));
  const CliRun allowed = camimu("calibrate --allow-degenerate --config " + cfg + " -o " + sh_quote(tmp + "/allowed"));
  ASSERT_EQ(allowed.code, 0) << allowed.err;
  EXPECT_TRUE(contains(allowed.out, "status degenerate")) << allowed.out;
  EXPECT_TRUE(contains(allowed.out, "rotation sigma [deg]: not determined")) << allowed.out;
  const std::string yaml = test::read_text(tmp + "/allowed/calibration.yaml");
  EXPECT_TRUE(contains(yaml, "status: degenerate")) << yaml;
  EXPECT_TRUE(contains(yaml, "rotation_deg: ~")) << yaml;
  EXPECT_TRUE(contains(yaml, "cross_axis_accel_snr:")) << yaml;
  EXPECT_TRUE(contains(yaml, "rotation_axis_imu:")) << yaml;
}

TEST(Cli, UnknownExportFormatIsUsageError) {
  const std::string out = test::make_temp_dir("cli_export") + "/out";
  const CliRun r = camimu("calibrate --config data/calibrate.yaml --export no-such-format -o " + sh_quote(out));
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_TRUE(contains(r.err, "no-such-format")) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

// A malformed IMU file: exit 2 naming path:line; the previous results are left untouched.
TEST(Cli, MalformedImuKeepsPreviousResults) {
  const std::string tmp = test::make_temp_dir("cli_bad_imu");
  const std::string out = tmp + "/out";
  const CliRun good = camimu("calibrate --config data/calibrate.yaml -o " + sh_quote(out));
  ASSERT_EQ(good.code, 0) << good.err;
  const std::string before = test::read_text(out + "/calibration.yaml");
  ASSERT_FALSE(before.empty());

  // Copy of the sample IMU with line 5 (the 4th data row) cut to 6 fields.
  std::ifstream in(test::data_dir() + "/imu0.csv");
  std::ostringstream bad;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    if (n == 5) line = line.substr(0, line.rfind(','));
    bad << line << "\n";
  }
  const std::string bad_path = tmp + "/bad_imu.csv";
  test::write_text(bad_path, bad.str());

  const CliRun r =
      camimu("calibrate --config data/calibrate.yaml --imu " + sh_quote(bad_path) + " -o " + sh_quote(out));
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_TRUE(contains(r.err, bad_path + ":5")) << r.err;
  EXPECT_EQ(test::read_text(out + "/calibration.yaml"), before);

  // Into a fresh directory: it is not created.
  const std::string fresh = tmp + "/fresh";
  const CliRun r2 =
      camimu("calibrate --config data/calibrate.yaml --imu " + sh_quote(bad_path) + " -o " + sh_quote(fresh));
  EXPECT_EQ(r2.code, 2) << r2.err;
  EXPECT_FALSE(fs::exists(fresh));
  for (const auto& e : fs::directory_iterator(tmp))
    EXPECT_FALSE(contains(e.path().filename().string(), "camimu-tmp")) << e.path();
}

TEST(Cli, FailedGateExits4AndNamesIt) {
  const std::string out = test::make_temp_dir("cli_gate") + "/out";
  const CliRun r =
      camimu("calibrate --config data/calibrate.yaml --max-rotation-residual-deg 1e-9 -o " + sh_quote(out));
  EXPECT_EQ(r.code, 4) << r.err;
  EXPECT_TRUE(contains(r.err, "max_rotation_residual_deg")) << r.err;
}

}  // namespace
}  // namespace camimu

namespace camimu {
namespace {

// `camimu inspect` on the bundled sample: the files read as documented rank first (exit 0), and
// the output carries the ranked table and the layout it guessed without a format.
TEST(Cli, InspectBundledSampleRanksTheDocumentedReadingFirst) {
  const CliRun r = camimu("inspect --imu data/imu0.csv --trajectory data/cam0_vio_openvins.tum");
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_TRUE(contains(r.out, "trajectory layout (guessed): t[s] x y z qx qy qz qw")) << r.out;
  EXPECT_TRUE(contains(r.out, "readings, best first")) << r.out;
  EXPECT_TRUE(contains(r.out, "[as given]")) << r.out;
  EXPECT_TRUE(contains(r.out, "the files read as given fit best")) << r.out;
}

// A w-first copy of the sample's poses: inspect names the columns to set and exits 3, and
// calibrate refuses it (exit 3) with the same reading in its message.
TEST(Cli, InspectAndCalibrateNameTheReadingOfAWFirstFile) {
  const std::string dir = test::make_temp_dir("cli_inspect");
  std::string text, line;
  std::ifstream in(test::source_dir() + "/data/cam0_vio_openvins.tum");
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream s(line);
    std::string t, x, y, z, qx, qy, qz, qw;
    s >> t >> x >> y >> z >> qx >> qy >> qz >> qw;
    text += t + " " + x + " " + y + " " + z + " " + qw + " " + qx + " " + qy + " " + qz + "\n";
  }
  const std::string path = dir + "/w_first.tum";
  std::ofstream(path) << text;
  const CliRun r = camimu("inspect --imu data/imu0.csv --trajectory " + sh_quote(path) + " --trajectory-format tum");
  EXPECT_EQ(r.code, 3) << r.out << r.err;
  EXPECT_TRUE(contains(r.out, "the files fit best read as: quaternion w-first, R_world_cam, position = camera centre"))
      << r.out;
  EXPECT_TRUE(contains(r.out, "quaternion_wxyz: [4, 5, 6, 7]")) << r.out;
  const CliRun c =
      camimu("calibrate --imu data/imu0.csv --trajectory " + sh_quote(path) + " -o " + sh_quote(dir + "/out"));
  EXPECT_EQ(c.code, 3) << c.err;
  EXPECT_TRUE(contains(c.err, "your files look like")) << c.err;
  EXPECT_TRUE(contains(c.err, "w-first")) << c.err;
}

// ---- issue 29: every layout key has a flag, and inspect's command line works as printed ----

// The command `inspect` prints after "to calibrate so:", without its "--output-dir out", so the
// caller can give its own.
std::string printed_command(const std::string& out) {
  const size_t head = out.find("to calibrate so:\n  camimu ");
  if (head == std::string::npos) return "";
  const size_t begin = head + std::string("to calibrate so:\n  camimu ").size();
  std::string cmd = out.substr(begin, out.find('\n', begin) - begin);
  const std::string tail = " --output-dir out";
  if (cmd.size() < tail.size() || cmd.compare(cmd.size() - tail.size(), tail.size(), tail) != 0) return "";
  return cmd.substr(0, cmd.size() - tail.size());
}

// Runs inspect with `args`, expects `inspect_code`, then runs the printed command: exit 0.
CliRun follow_inspect(const std::string& args, int inspect_code, const std::string& tag) {
  const CliRun i = camimu("inspect " + args);
  EXPECT_EQ(i.code, inspect_code) << i.out << i.err;
  const std::string cmd = printed_command(i.out);
  EXPECT_FALSE(cmd.empty()) << i.out;
  const CliRun c = camimu(cmd + " -o " + sh_quote(test::make_temp_dir(tag) + "/out"));
  EXPECT_EQ(c.code, 0) << "inspect printed: camimu " << cmd << "\n" << i.out << "\ncalibrate said:\n" << c.err;
  return i;
}

// The numbers of `key: [a, b, c, ...]` in a calibration.yaml.
std::vector<double> yaml_list(const std::string& text, const std::string& key) {
  std::vector<double> v;
  const size_t p = text.find(key + ": [");
  if (p == std::string::npos) return v;
  std::istringstream in(text.substr(p + key.size() + 3, text.find(']', p) - p - key.size() - 3));
  std::string item;
  while (std::getline(in, item, ',')) v.push_back(std::stod(item));
  return v;
}

TEST(Cli, InspectCommandLineWorksOnTheBundledSample) {
  const CliRun i = follow_inspect("--imu data/imu0.csv --trajectory data/cam0_vio_openvins.tum", 0, "cli_follow");
  // The guessed layouts are in the command line, as flags.
  EXPECT_TRUE(contains(i.out, "--imu-format generic --imu-delimiter , --imu-time-unit ns")) << i.out;
  EXPECT_TRUE(contains(i.out, "--trajectory-columns 0,1,2,3,4,5,6,7")) << i.out;
}

// The bundled sample rewritten in a generic layout with every unit changed: semicolons, time in
// ms, the accelerometer first and in g, the gyro in deg/s; poses comma-separated, the stamp last
// in us, the quaternion w first. Read with flags alone it must give the sample's result: the
// values are written with 17 significant digits, so the conversions round-trip to ~1e-15 and the
// solve sees the same numbers up to rounding (tolerance 1e-7, far below any sigma, 1e-4 rad).
TEST(Cli, EveryLayoutKeyHasAFlag) {
  const std::string dir = test::make_temp_dir("cli_layout_flags");
  {
    std::ifstream in(test::source_dir() + "/data/imu0.csv");
    std::ofstream out(dir + "/imu.txt");
    std::string line;
    char buf[512];
    while (std::getline(in, line)) {
      if (line.empty() || line[0] == '#') continue;
      std::vector<std::string> f;
      std::istringstream ls(line);
      std::string tok;
      while (std::getline(ls, tok, ',')) f.push_back(tok);
      const long long t = std::stoll(f[0]);
      const double deg = 180 / M_PI, g0 = 9.80665;
      std::snprintf(buf, sizeof buf, "%lld.%06lld;%.17g;%.17g;%.17g;%.17g;%.17g;%.17g\n", t / 1000000, t % 1000000,
                    std::stod(f[4]) / g0, std::stod(f[5]) / g0, std::stod(f[6]) / g0, std::stod(f[1]) * deg,
                    std::stod(f[2]) * deg, std::stod(f[3]) * deg);
      out << buf;
    }
  }
  {
    std::ifstream in(test::source_dir() + "/data/cam0_vio_openvins.tum");
    std::ofstream out(dir + "/poses.csv");
    std::string line;
    while (std::getline(in, line)) {
      if (line.empty() || line[0] == '#') continue;
      std::istringstream s(line);
      std::string t, x, y, z, qx, qy, qz, qw;
      s >> t >> x >> y >> z >> qx >> qy >> qz >> qw;
      const size_t dot = t.find('.');
      const std::string us = t.substr(0, dot) + (t.substr(dot + 1) + "000000").substr(0, 6) + "." +
                             (t.substr(dot + 1) + "000000000").substr(6, 3);
      out << x << "," << y << "," << z << "," << qw << "," << qx << "," << qy << "," << qz << "," << us << "\n";
    }
  }
  const std::string flags = "--imu " + sh_quote(dir + "/imu.txt") +
                            " --imu-delimiter ';' --imu-columns 0,4,5,6,1,2,3 --imu-time-unit ms --gyro-unit degps "
                            "--accel-unit g --trajectory " +
                            sh_quote(dir + "/poses.csv") +
                            " --trajectory-delimiter , --trajectory-columns 7,0,1,2,4,5,6,3 --trajectory-time-unit us";
  const CliRun r = camimu("calibrate " + flags + " -o " + sh_quote(dir + "/flags"));
  ASSERT_EQ(r.code, 0) << r.err;
  const CliRun ref = camimu("calibrate --config data/calibrate.yaml -o " + sh_quote(dir + "/ref"));
  ASSERT_EQ(ref.code, 0) << ref.err;
  const std::string a = test::read_text(dir + "/flags/calibration.yaml");
  const std::string b = test::read_text(dir + "/ref/calibration.yaml");
  for (const char* key : {"q_imu_cam_xyzw", "p_imu_cam_m"}) {
    const std::vector<double> va = yaml_list(a, key), vb = yaml_list(b, key);
    ASSERT_EQ(va.size(), vb.size()) << key;
    ASSERT_FALSE(va.empty()) << key << " not in\n" << a;
    for (size_t k = 0; k < va.size(); ++k) EXPECT_NEAR(va[k], vb[k], 1e-7) << key << "[" << k << "]";
  }
  // inspect reads the files as the flags say, ranks that reading first, and its command works.
  follow_inspect(flags, 0, "cli_layout_follow");
}

TEST(Cli, LayoutFlagErrorsNameTheFlag) {
  const CliRun few = camimu(
      "calibrate --imu data/imu0.csv --imu-columns 0,1,2 --trajectory "
      "data/cam0_vio_openvins.tum -o /tmp/camimu_unused");
  EXPECT_EQ(few.code, 2) << few.err;
  EXPECT_TRUE(contains(few.err, "--imu-columns: expected 7 column indices")) << few.err;
  const CliRun named = camimu(
      "calibrate --imu data/imu0.csv --imu-format euroc --imu-columns 0,1,2,3,4,5,6 "
      "--trajectory data/cam0_vio_openvins.tum -o /tmp/camimu_unused");
  EXPECT_EQ(named.code, 2) << named.err;
  EXPECT_TRUE(contains(named.err, "only format generic reads")) << named.err;
  const CliRun delim = camimu(
      "calibrate --imu data/imu0.csv --imu-delimiter ab --trajectory "
      "data/cam0_vio_openvins.tum -o /tmp/camimu_unused");
  EXPECT_EQ(delim.code, 2) << delim.err;
  EXPECT_TRUE(contains(delim.err, "expected one character")) << delim.err;
  EXPECT_FALSE(fs::exists("/tmp/camimu_unused"));
}

// The sample's IMU rewritten by `change` (t, gyro xyz, accel xyz as read) in the EuRoC layout.
std::string imu_variant(const std::string& dir, const std::string& name,
                        const std::function<void(std::vector<double>&)>& change) {
  std::ifstream in(test::source_dir() + "/data/imu0.csv");
  const std::string path = dir + "/" + name;
  std::ofstream out(path);
  std::string line;
  char buf[512];
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> f;
    std::istringstream ls(line);
    std::string tok;
    while (std::getline(ls, tok, ',')) f.push_back(tok);
    std::vector<double> v;
    for (size_t k = 1; k < 7; ++k) v.push_back(std::stod(f[k]));
    change(v);
    std::snprintf(buf, sizeof buf, "%s,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", f[0].c_str(), v[0], v[1], v[2], v[3],
                  v[4], v[5]);
    out << buf;
  }
  return path;
}

// Gyro and accelerometer columns swapped: the advice is the swap alone (not the accelerometer in
// g as well, which the swapped columns' |a| suggested before), and following it works.
TEST(Cli, SwappedImuColumnsAdviceIsTheSwapAlone) {
  const std::string dir = test::make_temp_dir("cli_swapped");
  const std::string imu = imu_variant(
      dir, "swapped.csv", [](std::vector<double>& v) { std::swap_ranges(v.begin(), v.begin() + 3, v.begin() + 3); });
  const CliRun i =
      follow_inspect("--imu " + sh_quote(imu) + " --trajectory data/cam0_vio_openvins.tum", 3, "cli_swapped_follow");
  EXPECT_TRUE(contains(i.out, "columns swapped")) << i.out;
  EXPECT_TRUE(contains(i.out, "--imu-columns 0,4,5,6,1,2,3")) << i.out;
  EXPECT_FALSE(contains(i.out, "accel_unit")) << i.out;
  EXPECT_FALSE(contains(i.out, "--accel-unit")) << i.out;
  const CliRun c = camimu("calibrate --imu " + sh_quote(imu) + " --trajectory data/cam0_vio_openvins.tum -o " +
                          sh_quote(dir + "/out"));
  EXPECT_EQ(c.code, 3) << c.err;
  EXPECT_TRUE(contains(c.err, "columns swapped")) << c.err;
  EXPECT_FALSE(contains(c.err, "accel_unit")) << c.err;
  const CliRun fixed =
      camimu("calibrate --imu " + sh_quote(imu) +
             " --imu-columns 0,4,5,6,1,2,3 --trajectory data/cam0_vio_openvins.tum -o " + sh_quote(dir + "/fixed"));
  EXPECT_EQ(fixed.code, 0) << fixed.err;
}

// The accelerometer in g read as m/s^2: the final error names the unit, not the motion, and the
// setting it names works.
TEST(Cli, AccelerometerInGErrorNamesTheUnit) {
  const std::string dir = test::make_temp_dir("cli_accel_g");
  const std::string imu = imu_variant(dir, "g.csv", [](std::vector<double>& v) {
    for (size_t k = 3; k < 6; ++k) v[k] /= 9.80665;
  });
  const CliRun c = camimu("calibrate --imu " + sh_quote(imu) + " --trajectory data/cam0_vio_openvins.tum -o " +
                          sh_quote(dir + "/out"));
  EXPECT_EQ(c.code, 3) << c.err;
  EXPECT_FALSE(contains(c.err, "gravity mirrored")) << c.err;
  EXPECT_FALSE(contains(c.err, "Record motion")) << c.err;
  EXPECT_TRUE(contains(c.err, "--accel-unit g")) << c.err;
  const CliRun fixed = camimu("calibrate --imu " + sh_quote(imu) +
                              " --accel-unit g --trajectory data/cam0_vio_openvins.tum -o " + sh_quote(dir + "/fixed"));
  EXPECT_EQ(fixed.code, 0) << fixed.err;
  follow_inspect("--imu " + sh_quote(imu) + " --trajectory data/cam0_vio_openvins.tum", 3, "cli_accel_g_follow");
}

// A phone's raw files with nothing said about them, and with its example config: inspect's
// command line calibrates (exit 0) either way.
TEST(Cli, InspectCommandLineWorksOnAPhone) {
  if (test::shared_euroc_dir().empty()) GTEST_SKIP() << "../shared data absent";
  const fs::path d = fs::path(test::shared_euroc_dir()).parent_path() / "phone" / "D1";
  const CliRun raw = follow_inspect("--gyro " + sh_quote((d / "gyroscope.txt").string()) + " --accel " +
                                        sh_quote((d / "accelerometer.txt").string()) + " --trajectory " +
                                        sh_quote((d / "poses.txt").string()),
                                    3, "cli_phone_follow");
  EXPECT_TRUE(contains(raw.out, "--pose-rotation R_cam_world")) << raw.out;
  EXPECT_TRUE(contains(raw.out, "--trajectory-columns 0,1,2,3,5,6,7,4")) << raw.out;
  EXPECT_TRUE(contains(raw.out, "--scale free")) << raw.out;  // SfM: no metric scale
  const CliRun cfg = follow_inspect("--config configs/examples/phone_D1.yaml", 0, "cli_phone_cfg_follow");
  EXPECT_TRUE(contains(cfg.out, "the files read as given fit best")) << cfg.out;
}

// Positions in millimetres with the scale fixed: inspect names the unit (before, it said "as
// given fits best"), and its command line (with --scale free) calibrates.
TEST(Cli, InspectNamesPositionsInMillimetres) {
  const std::string dir = test::make_temp_dir("cli_mm");
  std::ifstream in(test::source_dir() + "/data/cam0_vio_openvins.tum");
  std::ofstream out(dir + "/mm.tum");
  std::string line;
  char buf[256];
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream s(line);
    std::string t;
    double x, y, z;
    std::string qx, qy, qz, qw;
    s >> t >> x >> y >> z >> qx >> qy >> qz >> qw;
    std::snprintf(buf, sizeof buf, "%s %.6f %.6f %.6f ", t.c_str(), 1e3 * x, 1e3 * y, 1e3 * z);
    out << buf << qx << " " << qy << " " << qz << " " << qw << "\n";
  }
  out.close();
  const CliRun i = follow_inspect("--imu data/imu0.csv --trajectory " + sh_quote(dir + "/mm.tum"), 3, "cli_mm_follow");
  EXPECT_TRUE(contains(i.out, "millimetres?")) << i.out;
  EXPECT_TRUE(contains(i.out, "--scale free")) << i.out;
  // calibrate's refusal (degenerate: no lever arm, gravity or bias fits) names the unit too.
  const CliRun c = camimu("calibrate --imu data/imu0.csv --trajectory " + sh_quote(dir + "/mm.tum") + " -o " +
                          sh_quote(dir + "/out"));
  EXPECT_EQ(c.code, 3) << c.err;
  EXPECT_TRUE(contains(c.err, "the positions fit the accelerometer with scale 0.00")) << c.err;
  EXPECT_TRUE(contains(c.err, "(millimetres?); give scale: free (--scale free)")) << c.err;
  // With the scale free the run is metric (exit 0), and a warning names the unit the scale points
  // at (before: exactly 0.00100 and no hint).
  const CliRun f = camimu("calibrate --imu data/imu0.csv --scale free --no-report --trajectory " +
                          sh_quote(dir + "/mm.tum") + " -o " + sh_quote(dir + "/free"));
  EXPECT_EQ(f.code, 0) << f.err;
  EXPECT_TRUE(contains(f.err, "the free scale is 0.00")) << f.err;
  EXPECT_TRUE(contains(f.err, "positions not in metres (millimetres?)")) << f.err;
}

// A recording's /tf: a frame pair whose transform never changes is marked static (it is no
// trajectory), and the hint names no option that does not exist.
TEST(Cli, InspectRecordingMarksStaticTfPairs) {
  const CliRun r = camimu("inspect tests/data/ros/recordings/small.bag");
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_TRUE(contains(r.out, "world -> base: 3 transforms, static")) << r.out;
  EXPECT_TRUE(contains(r.out, "world -> cam0: 3 transforms  (--tf-frames world,cam0)")) << r.out;
  EXPECT_FALSE(contains(r.out, "IMU-to-body")) << r.out;
}

// Poses of the IMU's body (mocap of it, an INS; trajectory.frame body, --trajectory-frame): the
// summary, report and exports name the result T_imu_body; calibration.yaml and the exports keep
// their keys and say what "cam" means there. A wrong value is an input error naming the key.
TEST(Cli, TrajectoryFrameNamesTheResult) {
  const std::string dir = test::make_temp_dir("cli_frame");
  const CliRun r = camimu("calibrate --config data/calibrate.yaml --trajectory-frame body --export openvins -o " +
                          sh_quote(dir + "/out"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "T_imu_body (p_imu = T_imu_body * p_body):")) << r.out;
  EXPECT_TRUE(contains(r.out, "q_imu_body_xyzw:")) << r.out;
  EXPECT_TRUE(contains(r.out, "p_imu_body [mm]:")) << r.out;
  EXPECT_FALSE(contains(r.out, "T_imu_cam")) << r.out;
  const std::string yaml = test::read_text(dir + "/out/calibration.yaml");
  EXPECT_TRUE(contains(yaml, "\nT_imu_cam:")) << yaml;  // the key stays
  EXPECT_TRUE(contains(yaml, "T_imu_cam is T_imu_body")) << yaml;
  EXPECT_TRUE(contains(yaml, "frame: body")) << yaml;
  for (const char* f : {"camchain-imucam.yaml", "kalibr_imucam_chain.yaml"})
    EXPECT_TRUE(contains(test::read_text(dir + "/out/" + f), "T_imu_cam is T_imu_body")) << f;
  const std::string html = test::read_text(dir + "/out/report.html");
  EXPECT_TRUE(contains(html, "<th>T_imu_body</th>")) << "report.html";
  EXPECT_TRUE(contains(html, "<th>p_imu_body_m</th>")) << "report.html";
  // The default (a camera) keeps every name as before.
  const CliRun cam = camimu("calibrate --config data/calibrate.yaml --no-report -o " + sh_quote(dir + "/cam"));
  ASSERT_EQ(cam.code, 0) << cam.err;
  EXPECT_TRUE(contains(cam.out, "T_imu_cam (p_imu = T_imu_cam * p_cam):")) << cam.out;
  EXPECT_FALSE(contains(test::read_text(dir + "/cam/calibration.yaml"), "trajectory.frame")) << "calibration.yaml";
  const CliRun bad = camimu("calibrate --config data/calibrate.yaml --trajectory-frame imu -o " + sh_quote(dir + "/b"));
  EXPECT_EQ(bad.code, 2) << bad.err;
  EXPECT_TRUE(contains(bad.err, "--trajectory-frame")) << bad.err;
  std::ofstream(dir + "/frame.yaml") << "trajectory:\n  path: " << test::source_dir()
                                     << "/data/cam0_vio_openvins.tum\n  frame: wand\nimu:\n  path: "
                                     << test::source_dir() << "/data/imu0.csv\n";
  const CliRun key = camimu("calibrate --config " + sh_quote(dir + "/frame.yaml") + " -o " + sh_quote(dir + "/k"));
  EXPECT_EQ(key.code, 2) << key.err;
  EXPECT_TRUE(contains(key.err, "trajectory.frame")) << key.err;
  EXPECT_TRUE(contains(key.err, "frame.yaml:3")) << key.err;
}

// A reader's warning reaches stderr once (issue 29: calibrate printed each twice, once as the
// reader logged it and once from the result's warnings). The bundled sample with 0.3 s of IMU
// lines left out (a gap of 60 periods: "gap(s) longer than") and every 50th quaternion scaled by
// 1.01 (normalised, with one warning); calibrate and inspect each print both exactly once.
TEST(Cli, ReaderWarningsAppearOnce) {
  const std::string dir = test::make_temp_dir("cli_reader_warnings");
  {
    std::ifstream in(test::source_dir() + "/data/imu0.csv");
    std::ofstream out(dir + "/imu.csv");
    std::string line;
    for (int n = 0; std::getline(in, line); ++n)
      if (n < 5000 || n >= 5060) out << line << "\n";
  }
  {
    std::ifstream in(test::source_dir() + "/data/cam0_vio_openvins.tum");
    std::ofstream out(dir + "/poses.tum");
    std::string line;
    char buf[256];
    for (int n = 0; std::getline(in, line); ++n) {
      if (line.empty() || line[0] == '#' || n % 50 != 0) {
        out << line << "\n";
        continue;
      }
      std::istringstream s(line);
      std::string t;
      double v[7];
      s >> t >> v[0] >> v[1] >> v[2] >> v[3] >> v[4] >> v[5] >> v[6];
      std::snprintf(buf, sizeof buf, " %.9f %.9f %.9f %.9f %.9f %.9f %.9f\n", v[0], v[1], v[2], 1.01 * v[3],
                    1.01 * v[4], 1.01 * v[5], 1.01 * v[6]);
      out << t << buf;
    }
  }
  auto count = [](const std::string& text, const std::string& what) {
    size_t n = 0;
    for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
    return n;
  };
  const std::string inputs = "--imu " + sh_quote(dir + "/imu.csv") + " --trajectory " + sh_quote(dir + "/poses.tum");
  const CliRun c = camimu("calibrate " + inputs + " --no-report -o " + sh_quote(dir + "/out"));
  EXPECT_EQ(count(c.err, "gap(s) longer than"), 1u) << c.err;
  EXPECT_EQ(count(c.err, "quaternion(s) had a norm off"), 1u) << c.err;
  const CliRun i = camimu("inspect " + inputs + " --no-position-fit");
  EXPECT_EQ(count(i.err, "gap(s) longer than"), 1u) << i.err;
  EXPECT_EQ(count(i.err, "quaternion(s) had a norm off"), 1u) << i.err;
}

// inspect reads the IMU's columns from a header that names them (issue 29): the bundled sample
// written accelerometer first under ",ax,ay,az,gx,gy,gz" (pandas' unnamed index holding the
// stamps) reads as given, and the printed command carries the column map.
TEST(Cli, InspectUsesTheHeadersColumnNames) {
  const std::string dir = test::make_temp_dir("cli_header_names");
  {
    std::ifstream in(test::source_dir() + "/data/imu0.csv");
    std::ofstream out(dir + "/imu.csv");
    out << ",ax,ay,az,gx,gy,gz\n";
    std::string line;
    while (std::getline(in, line)) {
      if (line.empty() || line[0] == '#') continue;
      std::vector<std::string> f;
      std::istringstream ls(line);
      std::string tok;
      while (std::getline(ls, tok, ',')) f.push_back(tok);
      out << f[0] << "," << f[4] << "," << f[5] << "," << f[6] << "," << f[1] << "," << f[2] << "," << f[3] << "\n";
    }
  }
  const CliRun r = camimu("inspect --imu " + sh_quote(dir + "/imu.csv") +
                          " --trajectory data/cam0_vio_openvins.tum --no-position-fit");
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_TRUE(contains(r.out, "columns from the header")) << r.out;
  EXPECT_TRUE(contains(r.out, "--imu-columns 0,4,5,6,1,2,3")) << r.out;
  EXPECT_TRUE(contains(r.out, "the files read as given fit best")) << r.out;
}

}  // namespace
}  // namespace camimu
