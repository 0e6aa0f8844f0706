// Tests of read_imu_csv: valid EuRoC and generic files with unit conversion, every class of bad
// input with its exact file:line and field, unit-plausibility warnings, gaps, and the real
// EuRoC sample files.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>

#include "camimu/core/errors.hpp"
#include "camimu/core/log.hpp"
#include "camimu/io/imu_csv.hpp"
#include "support/paths.hpp"
#include "support/sim_helpers.hpp"

namespace camimu {
namespace {

constexpr double kPi = 3.14159265358979323846;
const char* kEurocHeader =
    "#timestamp [ns],w_RS_S_x [rad s^-1],w_RS_S_y [rad s^-1],w_RS_S_z [rad s^-1],a_RS_S_x [m s^-2],"
    "a_RS_S_y [m s^-2],a_RS_S_z [m s^-2]\n";

class ImuCsvTest : public ::testing::Test {
 protected:
  void SetUp() override { log::set_level(log::Level::quiet); }
  void TearDown() override { log::set_level(log::Level::warn); }
  std::string write(const std::string& name, const std::string& content) {
    if (dir_.empty()) dir_ = test::make_temp_dir("io_imu");
    const std::string path = dir_ + "/" + name;
    std::ofstream(path, std::ios::binary) << content;
    return path;
  }
  // Reads and expects an InputError; returns it for field checks.
  InputError read_error(const std::string& path, const ImuFormat& format = {}) {
    try {
      read_imu_csv(path, format);
    } catch (const InputError& e) {
      return e;
    }
    ADD_FAILURE() << "expected InputError for " << path;
    return InputError("none");
  }
  std::string dir_;
};

using test::contains;

// A valid EuRoC body of n lines at 200 Hz with gyro ~0.1 rad/s and accel ~9.8 m/s^2.
std::string euroc_lines(int n, int64_t t0_ns = 1403636579758560000, int64_t step_ns = 5000000) {
  std::string s;
  for (int i = 0; i < n; ++i) s += std::to_string(t0_ns + i * step_ns) + ",0.1,-0.2,0.05,0.3,-0.1,9.8\n";
  return s;
}

TEST_F(ImuCsvTest, ReadsEurocWithHeader) {
  const std::string path = write("euroc.csv", std::string(kEurocHeader) +
                                                  "1403636579758560000,-0.0991347015,0.1473057889,0.0272271363,"
                                                  "8.1476917083,-0.3759215833,-2.40262925\n"
                                                  "1403636579763560000,-0.0991347015,0.1403244719,0.0293215314,"
                                                  "8.0332807917,-0.4086104167,-2.40262925\n");
  const ImuSeries s = read_imu_csv(path, ImuFormat{});
  EXPECT_EQ(s.path, path);
  ASSERT_EQ(s.samples.size(), 2u);
  EXPECT_EQ(s.samples[0].t_ns, 1403636579758560000);
  EXPECT_EQ(s.samples[1].t_ns, 1403636579763560000);
  EXPECT_DOUBLE_EQ(s.samples[0].gyro_radps.x(), -0.0991347015);
  EXPECT_DOUBLE_EQ(s.samples[0].gyro_radps.y(), 0.1473057889);
  EXPECT_DOUBLE_EQ(s.samples[0].gyro_radps.z(), 0.0272271363);
  EXPECT_DOUBLE_EQ(s.samples[1].accel_mps2.x(), 8.0332807917);
  EXPECT_DOUBLE_EQ(s.samples[1].accel_mps2.y(), -0.4086104167);
  EXPECT_DOUBLE_EQ(s.samples[1].accel_mps2.z(), -2.40262925);
  EXPECT_TRUE(s.gaps.empty());
  EXPECT_TRUE(s.warnings.empty());
}

TEST_F(ImuCsvTest, AcceptsBomCrlfCommentsBlanksWhitespaceTrailingDelimiterAndScientific) {
  const std::string path = write("messy.csv",
                                 "\xEF\xBB\xBF"
                                 "timestamp,wx,wy,wz,ax,ay,az\r\n"
                                 "# a comment\r\n"
                                 "\r\n"
                                 "  1000000000, 1e-1 ,-2E-1,0.05,0.3,-0.1,9.8,\r\n"
                                 "\t# indented comment\r\n"
                                 "1.005E+9,+0.1,-0.2,0.05,0.3,-0.1,9.8  \r\n"
                                 "   \r\n"
                                 "1010000000,0.1,-0.2,0.05,0.3,-0.1,9.8");  // no final newline
  const ImuSeries s = read_imu_csv(path, ImuFormat{});
  ASSERT_EQ(s.samples.size(), 3u);
  EXPECT_EQ(s.samples[0].t_ns, 1000000000);
  EXPECT_EQ(s.samples[1].t_ns, 1005000000);
  EXPECT_EQ(s.samples[2].t_ns, 1010000000);
  EXPECT_DOUBLE_EQ(s.samples[0].gyro_radps.x(), 0.1);
  EXPECT_DOUBLE_EQ(s.samples[0].gyro_radps.y(), -0.2);
  EXPECT_DOUBLE_EQ(s.samples[1].gyro_radps.x(), 0.1);
}

TEST_F(ImuCsvTest, HeaderIsOptional) {
  const ImuSeries s = read_imu_csv(write("nohdr.csv", euroc_lines(5)), ImuFormat{});
  EXPECT_EQ(s.samples.size(), 5u);
}

TEST_F(ImuCsvTest, ExcelScientificTimestampsAreExact) {
  const std::string path = write("excel.csv", std::string(kEurocHeader) +
                                                  "1.40363657975856E+018,-0.0991347015,0.1473057889,0.0272271363,"
                                                  "8.1476917083,-0.3759215833,-2.40262925\n"
                                                  "1.40363657976356E+018,-0.0991347015,0.1403244719,0.0293215314,"
                                                  "8.0332807917,-0.4086104167,-2.40262925\n");
  const ImuSeries s = read_imu_csv(path, ImuFormat{});
  ASSERT_EQ(s.samples.size(), 2u);
  EXPECT_EQ(s.samples[0].t_ns, 1403636579758560000);
  EXPECT_EQ(s.samples[1].t_ns, 1403636579763560000);
}

TEST_F(ImuCsvTest, GenericConvertsDegreesGAndMilliseconds) {
  // columns: ax ay az t gx gy gz, ';' separated, time in ms, gyro deg/s, accel g
  const std::string path = write("generic.csv",
                                 "ax;ay;az;time_ms;gx;gy;gz\n"
                                 "0;0;1;1000.5;90;-180;45\n"
                                 "0.5;0;1;1001.5;0;0;0\n");
  ImuFormat f;
  f.kind = ImuFormat::Kind::generic;
  f.delimiter = ';';
  f.col_t = 3;
  f.col_gyro[0] = 4, f.col_gyro[1] = 5, f.col_gyro[2] = 6;
  f.col_accel[0] = 0, f.col_accel[1] = 1, f.col_accel[2] = 2;
  f.time_unit = TimeUnit::ms;
  f.gyro_unit = GyroUnit::degps;
  f.accel_unit = AccelUnit::g;
  const ImuSeries s = read_imu_csv(path, f);
  ASSERT_EQ(s.samples.size(), 2u);
  EXPECT_EQ(s.samples[0].t_ns, 1000500000);
  EXPECT_EQ(s.samples[1].t_ns, 1001500000);
  EXPECT_NEAR(s.samples[0].gyro_radps.x(), kPi / 2, 1e-15);
  EXPECT_NEAR(s.samples[0].gyro_radps.y(), -kPi, 1e-15);
  EXPECT_NEAR(s.samples[0].gyro_radps.z(), kPi / 4, 1e-15);
  EXPECT_DOUBLE_EQ(s.samples[0].accel_mps2.z(), 9.80665);
  EXPECT_DOUBLE_EQ(s.samples[1].accel_mps2.x(), 0.5 * 9.80665);
  EXPECT_TRUE(s.warnings.empty());
}

TEST_F(ImuCsvTest, GenericWhitespaceSecondsAndMicroseconds) {
  ImuFormat f;
  f.kind = ImuFormat::Kind::generic;
  f.delimiter = ' ';
  f.time_unit = TimeUnit::s;
  ImuSeries s = read_imu_csv(write("ws_s.txt",
                                   "1403636580.863555670 \t0.1 0.2 0.3  0 0 9.81 extra\n"
                                   "1403636580.868555670 0.1 0.2 0.3 0 0 9.81\n"),
                             f);
  ASSERT_EQ(s.samples.size(), 2u);
  EXPECT_EQ(s.samples[0].t_ns, 1403636580863555670);
  EXPECT_EQ(s.samples[1].t_ns, 1403636580868555670);
  EXPECT_DOUBLE_EQ(s.samples[0].gyro_radps.z(), 0.3);
  EXPECT_DOUBLE_EQ(s.samples[0].accel_mps2.z(), 9.81);

  f.time_unit = TimeUnit::us;
  s = read_imu_csv(write("ws_us.txt", "1000 0 0 0 0 0 9.8\n6000.25 0 0 0 0 0 9.8\n"), f);
  ASSERT_EQ(s.samples.size(), 2u);
  EXPECT_EQ(s.samples[0].t_ns, 1000000);
  EXPECT_EQ(s.samples[1].t_ns, 6000250);
}

// ---- bad input: exact file:line and field ----

TEST_F(ImuCsvTest, CannotOpen) {
  const std::string path = "/nonexistent/dir/imu.csv";
  const InputError e = read_error(path);
  EXPECT_EQ(e.path(), path);
  EXPECT_EQ(e.line(), 0u);
  EXPECT_EQ(e.field(), "");
  EXPECT_EQ(e.message(), "cannot open file");
  EXPECT_EQ(std::string(e.what()), path + ": cannot open file");
}

TEST_F(ImuCsvTest, DirectoryIsNotAFile) {
  const std::string path = test::make_temp_dir("io_imu_dir");
  const InputError e = read_error(path);
  EXPECT_EQ(e.line(), 0u);
  EXPECT_TRUE(contains(e.message(), "cannot open file"));
}

TEST_F(ImuCsvTest, WrongFieldCount) {
  const std::string path =
      write("count.csv", std::string(kEurocHeader) + euroc_lines(2) + "1403636579773560000,0.1,0.2,0.3,0.4,0.5\n");
  const InputError e = read_error(path);
  EXPECT_EQ(e.path(), path);
  EXPECT_EQ(e.line(), 4u);
  EXPECT_EQ(e.field(), "");
  EXPECT_EQ(e.message(), "expected 7 comma-separated fields, got 6");
  EXPECT_EQ(std::string(e.what()), path + ":4: expected 7 comma-separated fields, got 6");
}

TEST_F(ImuCsvTest, TooManyFieldsInEuroc) {
  const std::string path = write("count8.csv", euroc_lines(1) + "1403636579763560000,1,2,3,4,5,6,7\n");
  const InputError e = read_error(path);
  EXPECT_EQ(e.line(), 2u);
  EXPECT_EQ(e.message(), "expected 7 comma-separated fields, got 8");
}

TEST_F(ImuCsvTest, GenericTooFewColumnsForMap) {
  ImuFormat f;
  f.kind = ImuFormat::Kind::generic;
  f.col_accel[2] = 9;
  const InputError e = read_error(write("gen_count.csv", "1,2,3,4,5,6,7,8,9,10\n2,2,3,4,5,6,7,8,9\n"), f);
  EXPECT_EQ(e.line(), 2u);
  EXPECT_EQ(e.field(), "");
  EXPECT_EQ(e.message(), "expected at least 10 comma-separated fields, got 9");
}

TEST_F(ImuCsvTest, NotANumberNamesTheField) {
  const std::string path = write("nan_text.csv", euroc_lines(3) + "1403636579773560000,0.1,abc,0.3,0.4,0.5,9.8\n");
  const InputError e = read_error(path);
  EXPECT_EQ(e.line(), 4u);
  EXPECT_EQ(e.field(), "w_y");
  EXPECT_EQ(e.message(), "not a number: 'abc'");
  EXPECT_EQ(std::string(e.what()), path + ":4: field 'w_y': not a number: 'abc'");
}

TEST_F(ImuCsvTest, EmptyFieldNamesTheField) {
  const InputError e = read_error(write("empty_field.csv", "1403636579773560000,0.1,0.2,0.3,,0.5,9.8\n"));
  EXPECT_EQ(e.line(), 1u);
  EXPECT_EQ(e.field(), "a_x");
  EXPECT_EQ(e.message(), "empty field");
}

TEST_F(ImuCsvTest, NanAndInfAreRejected) {
  InputError e = read_error(
      write("nan.csv", std::string(kEurocHeader) + euroc_lines(1) + "1403636579763560000,0.1,0.2,0.3,0.4,0.5,nan\n"));
  EXPECT_EQ(e.line(), 3u);
  EXPECT_EQ(e.field(), "a_z");
  EXPECT_EQ(e.message(), "not a finite number: 'nan'");
  e = read_error(write("inf.csv", "1403636579763560000,-inf,0.2,0.3,0.4,0.5,9.8\n"));
  EXPECT_EQ(e.line(), 1u);
  EXPECT_EQ(e.field(), "w_x");
  EXPECT_EQ(e.message(), "not a finite number: '-inf'");
}

TEST_F(ImuCsvTest, BadTimestamp) {
  const InputError e = read_error(write("badt.csv", euroc_lines(2) + "14036365797x3560000,0.1,0.2,0.3,0.4,0.5,9.8\n"));
  EXPECT_EQ(e.line(), 3u);
  EXPECT_EQ(e.field(), "timestamp");
  EXPECT_EQ(e.message(), "not a number: '14036365797x3560000'");
}

TEST_F(ImuCsvTest, EmptyFileAndHeaderOnly) {
  for (const std::string& content : {std::string(), std::string(kEurocHeader), std::string("\xEF\xBB\xBF\n\n# c\n"),
                                     std::string("timestamp,wx,wy,wz,ax,ay,az\r\n")}) {
    const std::string path = write("empty.csv", content);
    const InputError e = read_error(path);
    EXPECT_EQ(e.path(), path);
    EXPECT_EQ(e.line(), 0u);
    EXPECT_EQ(e.field(), "");
    EXPECT_TRUE(contains(e.message(), "no data lines")) << e.message();
  }
}

TEST_F(ImuCsvTest, DuplicateTimestampNamesBothLines) {
  const std::string path = write("dup.csv", std::string(kEurocHeader) +
                                                "1000000000,0,0,0,0,0,9.8\n"
                                                "# comment\n"
                                                "1000000000,0,0,0,0,0,9.8\n");
  const InputError e = read_error(path);
  EXPECT_EQ(e.line(), 4u);
  EXPECT_EQ(e.field(), "timestamp");
  EXPECT_EQ(e.message(), "duplicate timestamp: 1000000000 ns on line 4 is not after 1000000000 ns on line 2");
}

TEST_F(ImuCsvTest, DecreasingTimestampNamesBothLines) {
  const InputError e = read_error(write("back.csv",
                                        "1000000000,0,0,0,0,0,9.8\n"
                                        "1005000000,0,0,0,0,0,9.8\n"
                                        "1003000000,0,0,0,0,0,9.8\n"));
  EXPECT_EQ(e.line(), 3u);
  EXPECT_EQ(e.field(), "timestamp");
  EXPECT_EQ(e.message(), "timestamp goes backwards: 1003000000 ns on line 3 is not after 1005000000 ns on line 2");
}

TEST_F(ImuCsvTest, BinaryGarbage) {
  std::string garbage =
      "\x7f"
      "ELF\x02\x01\x01";
  garbage += std::string("\0\0\0\0\x03\x00\x3e\x00", 8);
  garbage += "\n\x01\x02\x03\n";
  InputError e = read_error(write("garbage.bin", garbage));
  EXPECT_EQ(e.line(), 1u);
  EXPECT_EQ(e.field(), "");
  EXPECT_TRUE(contains(e.message(), "binary data")) << e.message();

  // Binary bytes after valid lines.
  std::string mixed = euroc_lines(2) + "1403636579773560000,0.1,";
  mixed += std::string("\0\x01\xff", 3);
  mixed += ",0.3,0.4,0.5,9.8\n";
  e = read_error(write("mixed.bin", mixed));
  EXPECT_EQ(e.line(), 3u);
  EXPECT_EQ(e.field(), "");
  EXPECT_TRUE(contains(e.message(), "binary data")) << e.message();
}

TEST_F(ImuCsvTest, FractionalNanosecondsMeanSeconds) {
  const InputError e =
      read_error(write("secs_as_ns.csv", std::string(kEurocHeader) + "1403636579.758560,0,0,0,0,0,9.8\n"
                                                                     "1403636579.763560,0,0,0,0,0,9.8\n"));
  EXPECT_EQ(e.line(), 2u);
  EXPECT_EQ(e.field(), "timestamp");
  EXPECT_TRUE(contains(e.message(), "look like seconds; set time_unit: s")) << e.message();
}

TEST_F(ImuCsvTest, TimestampOutOfRange) {
  ImuFormat f;
  f.time_unit = TimeUnit::s;
  const InputError e = read_error(write("ns_as_s.csv", "1403636579758560000,0,0,0,0,0,9.8\n"), f);
  EXPECT_EQ(e.line(), 1u);
  EXPECT_EQ(e.field(), "timestamp");
  EXPECT_TRUE(contains(e.message(), "look like nanoseconds")) << e.message();
}

TEST_F(ImuCsvTest, BadColumnMapIsAnError) {
  ImuFormat f;
  f.kind = ImuFormat::Kind::generic;
  f.col_gyro[1] = -1;
  const InputError e = read_error(write("map.csv", euroc_lines(2)), f);
  EXPECT_EQ(e.line(), 0u);
  EXPECT_EQ(e.field(), "w_y");
}

// ---- warnings ----

TEST_F(ImuCsvTest, GyroInDegreesWarns) {
  const std::string path = write("deg.csv",
                                 "1000000000,0,0,0,0,0,9.8\n"
                                 "1005000000,0,90,0,0,0,9.8\n"
                                 "1010000000,0,0,0,0,0,9.8\n");
  const ImuSeries s = read_imu_csv(path, ImuFormat{});
  ASSERT_EQ(s.warnings.size(), 1u);
  EXPECT_TRUE(contains(s.warnings[0], "looks like deg/s; set gyro_unit: degps")) << s.warnings[0];
  EXPECT_TRUE(contains(s.warnings[0], "line 2")) << s.warnings[0];
}

TEST_F(ImuCsvTest, AccelInGWarns) {
  const std::string path = write("g.csv",
                                 "1000000000,0,0,0,0,0,1.0\n"
                                 "1005000000,0,0,0,0.01,0,0.99\n"
                                 "1010000000,0,0,0,0,0,1.01\n");
  const ImuSeries s = read_imu_csv(path, ImuFormat{});
  ASSERT_EQ(s.warnings.size(), 1u);
  EXPECT_TRUE(contains(s.warnings[0], "looks like g; set accel_unit: g")) << s.warnings[0];

  ImuFormat f;
  f.accel_unit = AccelUnit::g;
  EXPECT_TRUE(read_imu_csv(path, f).warnings.empty());
  const ImuSeries s2 = read_imu_csv(write("mps2.csv", euroc_lines(3)), f);
  ASSERT_EQ(s2.warnings.size(), 1u);
  EXPECT_TRUE(contains(s2.warnings[0], "looks like m/s^2")) << s2.warnings[0];
}

TEST_F(ImuCsvTest, NanosecondStampsThatLookLikeSecondsWarn) {
  // Integer stamps 100 ns apart with small values: an IMU at 10 MHz is not plausible.
  const ImuSeries s = read_imu_csv(write("tiny_steps.csv", euroc_lines(5, 1000, 100)), ImuFormat{});
  ASSERT_EQ(s.warnings.size(), 1u);
  EXPECT_TRUE(contains(s.warnings[0], "look like seconds")) << s.warnings[0];
}

TEST_F(ImuCsvTest, GapsAreRecordedWithLines) {
  // 200 Hz, two holes; comments and a blank line shift line numbers.
  std::string content = std::string(kEurocHeader);
  int64_t t = 1000000000;
  const int64_t step = 5000000;
  for (int i = 0; i < 20; ++i, t += step) content += std::to_string(t) + ",0,0,0,0,0,9.8\n";  // lines 2..21
  content += "# comment\n\n";                                                                 // lines 22, 23
  t += 10 * step;                                                                             // 55 ms hole
  for (int i = 0; i < 20; ++i, t += step) content += std::to_string(t) + ",0,0,0,0,0,9.8\n";  // lines 24..43
  t += 4 * step;                                                                              // 25 ms: not a gap
  for (int i = 0; i < 20; ++i, t += step) content += std::to_string(t) + ",0,0,0,0,0,9.8\n";  // lines 44..63
  t += 100 * step;                                                                            // 0.505 s hole
  content += std::to_string(t) + ",0,0,0,0,0,9.8\n";                                          // line 64
  const ImuSeries s = read_imu_csv(write("gaps.csv", content), ImuFormat{});
  ASSERT_EQ(s.samples.size(), 61u);
  ASSERT_EQ(s.gaps.size(), 2u);
  EXPECT_EQ(s.gaps[0].start_ns, 1000000000 + 19 * step);
  EXPECT_EQ(s.gaps[0].end_ns, 1000000000 + 30 * step);
  EXPECT_EQ(s.gaps[0].line, 24u);
  EXPECT_EQ(s.gaps[1].end_ns - s.gaps[1].start_ns, 101 * step);
  EXPECT_EQ(s.gaps[1].line, 64u);
  ASSERT_EQ(s.warnings.size(), 1u);
  EXPECT_TRUE(contains(s.warnings[0], "2 gap(s)")) << s.warnings[0];
  EXPECT_TRUE(contains(s.warnings[0], "line 64")) << s.warnings[0];
}

TEST_F(ImuCsvTest, InMemoryParserMatchesFileReader) {
  const std::string text = euroc_lines(4);
  const ImuSeries a = parse_imu_csv_text(text, "mem.csv", ImuFormat{});
  const ImuSeries b = read_imu_csv(write("mem.csv", text), ImuFormat{});
  ASSERT_EQ(a.samples.size(), b.samples.size());
  EXPECT_EQ(a.samples[3].t_ns, b.samples[3].t_ns);
  EXPECT_EQ(a.path, "mem.csv");
}

// ---- real EuRoC sample data ----

TEST_F(ImuCsvTest, RealEurocMH01) {
  const std::string root = test::shared_euroc_dir();
  if (root.empty()) GTEST_SKIP() << "shared EuRoC data not found";
  const ImuSeries s = read_imu_csv(root + "/MH_01_easy/mav0/imu0/data.csv", ImuFormat{});
  ASSERT_EQ(s.samples.size(), 36820u);
  EXPECT_EQ(s.samples.front().t_ns, 1403636579758560000);
  EXPECT_EQ(s.samples.back().t_ns, 1403636763853560000);
  EXPECT_DOUBLE_EQ(s.samples.back().accel_mps2.z(), -2.770378625);
  EXPECT_TRUE(s.warnings.empty()) << s.warnings.front();
  const ImuSeries v1 = read_imu_csv(root + "/V1_01_easy/mav0/imu0/data.csv", ImuFormat{});
  EXPECT_EQ(v1.samples.size(), 29120u);
}

TEST_F(ImuCsvTest, RealExcelRoundedFileMatchesExactCopyThenFailsOnJunk) {
  const std::string root = test::shared_euroc_dir();
  if (root.empty()) GTEST_SKIP() << "shared EuRoC data not found";
  const std::string excel = root + "/MH_01_easy/mav0/imu0/data_original_excel_rounded.csv";
  // The junk trailer (",,,,,,") starts right after the 36820 data lines.
  const InputError e = read_error(excel);
  EXPECT_EQ(e.line(), 36822u);
  EXPECT_EQ(e.field(), "");
  EXPECT_EQ(e.message(), "expected 7 comma-separated fields, got 6");

  // Without the trailer, the scientific-notation stamps convert to exactly the derived file's.
  std::ifstream in(excel, std::ios::binary);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  size_t pos = 0;
  for (int i = 0; i < 36821; ++i) pos = text.find('\n', pos) + 1;
  const ImuSeries a = parse_imu_csv_text(std::string_view(text).substr(0, pos), excel, ImuFormat{});
  const ImuSeries b = read_imu_csv(root + "/MH_01_easy/mav0/imu0/data.csv", ImuFormat{});
  ASSERT_EQ(a.samples.size(), b.samples.size());
  for (size_t i = 0; i < a.samples.size(); ++i) {
    ASSERT_EQ(a.samples[i].t_ns, b.samples[i].t_ns) << i;
    ASSERT_EQ(a.samples[i].gyro_radps, b.samples[i].gyro_radps) << i;
  }
}

}  // namespace
}  // namespace camimu
