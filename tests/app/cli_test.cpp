// The real camimu binary: exit codes (docs/design.md §2), messages, and the atomic output directory.
#include <gtest/gtest.h>

#include <cctype>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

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

bool contains(const std::string& text, const std::string& what) { return text.find(what) != std::string::npos; }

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

}  // namespace
}  // namespace camimu
