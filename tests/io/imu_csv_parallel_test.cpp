// Tests of the two-thread IMU CSV parse: on a large generated file and on small texts cut at every
// line around each kind of tricky line, the threaded parse (parallel_min_bytes 0, or the default
// on a file above kImuCsvParallelMinBytes) gives exactly the sequential result (samples, gaps,
// warnings) or exactly the sequential error (path, line, field, message).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "camimu/core/errors.hpp"
#include "camimu/core/log.hpp"
#include "camimu/io/imu_csv.hpp"
#include "support/paths.hpp"

namespace camimu {
namespace {

constexpr size_t kNever = std::numeric_limits<size_t>::max();

class ImuCsvParallelTest : public ::testing::Test {
 protected:
  void SetUp() override { log::set_level(log::Level::quiet); }
  void TearDown() override { log::set_level(log::Level::warn); }
};

// Every observable part of a parse, or of its error, as one string.
std::string outcome(const std::string& text, size_t parallel_min_bytes, const ImuFormat& format = {}) {
  std::ostringstream o;
  try {
    const ImuSeries s = parse_imu_csv_text(text, "t.csv", format, parallel_min_bytes);
    o << "ok " << s.path << " n=" << s.samples.size() << "\n";
    for (const ImuSample& x : s.samples) {
      o << x.t_ns;
      for (int k = 0; k < 3; ++k) {
        uint64_t g = 0, a = 0;
        std::memcpy(&g, &x.gyro_radps[k], sizeof g);
        std::memcpy(&a, &x.accel_mps2[k], sizeof a);
        o << ' ' << g << ' ' << a;
      }
      o << '\n';
    }
    for (const ImuGap& g : s.gaps) o << "gap " << g.start_ns << ' ' << g.end_ns << ' ' << g.line << '\n';
    for (const std::string& w : s.warnings) o << "warn " << w << '\n';
  } catch (const InputError& e) {
    o << "error " << e.path() << ':' << e.line() << " [" << e.field() << "] " << e.message() << " | " << e.what();
  }
  return o.str();
}

std::string data_line(int64_t t_ns, double wx = 0.1) {
  return std::to_string(t_ns) + "," + std::to_string(wx) + ",-0.2,0.05,0.3,-0.1,9.8\n";
}

// A large EuRoC file (> kImuCsvParallelMinBytes) with a header, comments, blank and CRLF lines,
// varied values and a few gaps (so there are gap warnings with line numbers).
std::string large_text(int n) {
  std::string s = "#timestamp [ns],w_x,w_y,w_z,a_x,a_y,a_z\n";
  s.reserve(static_cast<size_t>(n) * 60);
  int64_t t = 1403636579758560000;
  for (int i = 0; i < n; ++i) {
    t += (i % 50000 == 49999) ? 80000000 : 1000000;
    char buf[160];
    std::snprintf(buf, sizeof buf, "%lld,%.9f,%.9f,%.9f,%.7f,%.7f,%.7f%s", static_cast<long long>(t), 1e-3 * (i % 997),
                  -2e-3 * (i % 389), 0.05, 0.3 + 1e-4 * (i % 101), -0.1, 9.8 - 1e-5 * (i % 7919),
                  i % 3 == 0 ? "\r\n" : "\n");
    s += buf;
    if (i % 10007 == 0) s += "# comment\n";
    if (i % 13001 == 0) s += "\n";
  }
  return s;
}

TEST_F(ImuCsvParallelTest, LargeFileThreadedEqualsSequential) {
  const std::string text = large_text(200000);
  ASSERT_GT(text.size(), kImuCsvParallelMinBytes);
  const std::string dir = test::make_temp_dir("io_imu_par");
  const std::string path = dir + "/large.csv";
  std::ofstream(path, std::ios::binary) << text;

  const ImuSeries seq = read_imu_csv(path, ImuFormat{}, kNever);
  const ImuSeries par = read_imu_csv(path, ImuFormat{});  // default threshold: threaded
  ASSERT_EQ(seq.samples.size(), 200000u);
  ASSERT_EQ(par.samples.size(), seq.samples.size());
  for (size_t i = 0; i < seq.samples.size(); ++i) {
    ASSERT_EQ(par.samples[i].t_ns, seq.samples[i].t_ns) << i;
    ASSERT_EQ(par.samples[i].gyro_radps, seq.samples[i].gyro_radps) << i;
    ASSERT_EQ(par.samples[i].accel_mps2, seq.samples[i].accel_mps2) << i;
  }
  ASSERT_FALSE(seq.gaps.empty());
  ASSERT_EQ(par.gaps.size(), seq.gaps.size());
  for (size_t i = 0; i < seq.gaps.size(); ++i) EXPECT_EQ(par.gaps[i].line, seq.gaps[i].line);
  EXPECT_EQ(par.warnings, seq.warnings);
  EXPECT_EQ(outcome(text, 0), outcome(text, kNever));
}

TEST_F(ImuCsvParallelTest, LargeFileErrorInSecondHalfHasTheSequentialLine) {
  std::string text = large_text(200000);
  // A bad gyro field three quarters through: inside the second half.
  size_t pos = text.size() * 3 / 4;
  pos = text.find('\n', pos) + 1;
  const size_t line =
      static_cast<size_t>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(pos), '\n')) + 1;
  text.insert(pos, "1403636999999999999,abc,0,0,0,0,9.8\n");  // stamp in order, w_x bad
  const std::string dir = test::make_temp_dir("io_imu_par");
  const std::string path = dir + "/bad.csv";
  std::ofstream(path, std::ios::binary) << text;

  auto error_of = [&](size_t threshold) {
    try {
      read_imu_csv(path, ImuFormat{}, threshold);
    } catch (const InputError& e) {
      return e;
    }
    ADD_FAILURE() << "expected an InputError";
    return InputError("none");
  };
  const InputError seq = error_of(kNever);
  const InputError par = error_of(kImuCsvParallelMinBytes);
  EXPECT_EQ(seq.line(), line);
  EXPECT_EQ(par.line(), seq.line());
  EXPECT_EQ(par.field(), seq.field());
  EXPECT_EQ(std::string(par.what()), std::string(seq.what()));
  EXPECT_EQ(seq.field(), "w_x");

  // An error in each half: the first half's (earlier) error wins.
  std::string two = text;
  const size_t early = two.find('\n', two.size() / 4) + 1;
  const size_t early_line =
      static_cast<size_t>(std::count(two.begin(), two.begin() + static_cast<std::ptrdiff_t>(early), '\n')) + 1;
  two.insert(early, "1,2,3\n");
  EXPECT_EQ(outcome(two, 0), outcome(two, kNever));
  EXPECT_NE(outcome(two, 0).find("t.csv:" + std::to_string(early_line) + " "), std::string::npos) << outcome(two, 0);
}

// Small texts: every tricky line at every position, so that the cut near the middle falls just
// before, on and just after it; the threaded parse must match the sequential one exactly.
TEST_F(ImuCsvParallelTest, EveryCutAroundTrickyLinesMatchesSequential) {
  const int64_t t0 = 1000000000, dt = 5000000;
  struct Tricky {
    const char* name;
    std::string (*line)(int64_t prev_t, int64_t next_t);
  };
  const std::vector<Tricky> tricky = {
      {"duplicate", [](int64_t p, int64_t) { return data_line(p); }},
      {"backwards", [](int64_t p, int64_t) { return data_line(p - 1); }},
      {"duplicate+bad value", [](int64_t p, int64_t) { return std::to_string(p) + ",x,0,0,0,0,9.8\n"; }},
      {"bad value", [](int64_t, int64_t n) { return std::to_string(n) + ",0,0,x,0,0,9.8\n"; }},
      {"bad time", [](int64_t, int64_t) { return std::string("12a,0,0,0,0,0,9.8\n"); }},
      {"field count", [](int64_t, int64_t) { return std::string("1,2,3\n"); }},
      {"header-like", [](int64_t, int64_t) { return std::string("timestamp,wx,wy,wz,ax,ay,az\n"); }},
      {"bom", [](int64_t, int64_t n) { return "\xEF\xBB\xBF" + data_line(n); }},
      {"binary", [](int64_t, int64_t) { return std::string("\x01\x02,0,0,0,0,0,9.8\n"); }},
      {"comment", [](int64_t, int64_t) { return std::string("# c\n"); }},
      {"blank", [](int64_t, int64_t) { return std::string("  \r\n"); }},
      {"crlf", [](int64_t, int64_t n) { return std::to_string(n) + ",0,0,0,0,0,9.8\r\n"; }},
      {"gap", [](int64_t, int64_t n) { return data_line(n + 100 * 5000000); }},
      {"no newline at end", [](int64_t, int64_t n) { return std::to_string(n) + ",0,0,0,0,0,9.8"; }},
  };
  const int n = 24;
  for (const Tricky& k : tricky) {
    for (int j = 0; j <= n; ++j) {
      std::string text;
      int64_t t = t0;
      for (int i = 0; i < n; ++i) {
        if (i == j) text += k.line(t - dt, t);
        text += data_line(t);
        t += dt;
        if (k.name == std::string("gap") && i == j) t += 100 * 5000000 + dt;
      }
      if (j == n) text += k.line(t - dt, t);
      const std::string seq = outcome(text, kNever);
      EXPECT_EQ(outcome(text, 0), seq) << k.name << " at line " << j + 1;
      // With a header first and with only comments before the cut (header in the second half).
      const std::string with_header = "t,wx,wy,wz,ax,ay,az\n" + text;
      EXPECT_EQ(outcome(with_header, 0), outcome(with_header, kNever)) << k.name << " at line " << j + 2;
      const std::string comments_first = std::string(40, '#') + "\n" + std::string(2000, '#') + "\n" + text;
      EXPECT_EQ(outcome(comments_first, 0), outcome(comments_first, kNever)) << k.name << " (comments first)";
      const std::string header_late = std::string(3000, '#') + "\n" + with_header;
      EXPECT_EQ(outcome(header_late, 0), outcome(header_late, kNever)) << k.name << " (header late)";
    }
  }
}

TEST_F(ImuCsvParallelTest, GenericLayoutAndWarningsMatchSequential) {
  ImuFormat f;
  f.kind = ImuFormat::Kind::generic;
  f.delimiter = ' ';
  f.time_unit = TimeUnit::s;
  f.gyro_unit = GyroUnit::degps;
  std::string text =
      "\xEF\xBB\xBF"
      "time wx wy wz ax ay az extra\n";
  for (int i = 0; i < 400; ++i) text += std::to_string(10 + i * 0.005) + " 1 2 3 0.1 0.2 1.0 x\n";
  EXPECT_EQ(outcome(text, 0, f), outcome(text, kNever, f));
  EXPECT_NE(outcome(text, 0, f).find("warn"), std::string::npos);  // accel looks like g
  // A header that would also parse as data (generic map, time not in column 0) right after a cut
  // that only comments precede: it must be skipped as the header, as in the sequential parse.
  ImuFormat g;
  g.kind = ImuFormat::Kind::generic;
  g.col_t = 1;
  for (int k = 0; k < 3; ++k) g.col_gyro[k] = 2 + k, g.col_accel[k] = 5 + k;
  std::string late = std::string(3000, '#') + "\nx,1,0,0,0,0,0,9.8\n";
  for (int i = 0; i < 20; ++i) late += "0," + std::to_string(1000 + i * 1000) + ",0,0,0,0,0,9.8\n";
  const std::string late_seq = outcome(late, kNever, g);
  EXPECT_NE(late_seq.find("n=20"), std::string::npos) << late_seq;
  EXPECT_EQ(outcome(late, 0, g), late_seq);
  // Only comments and blanks: the same "no data lines" error either way.
  const std::string none = "# a\n\n# b\n" + std::string(100, '#') + "\n";
  EXPECT_EQ(outcome(none, 0), outcome(none, kNever));
  EXPECT_NE(outcome(none, 0).find("no data lines"), std::string::npos);
}

}  // namespace
}  // namespace camimu
