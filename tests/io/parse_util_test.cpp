// Tests of the low-level parsing helpers: exact decimal->ns timestamps, doubles, field splitting,
// line iteration.
#include <gtest/gtest.h>

#include <string>

#include "camimu/io/parse_util.hpp"

namespace camimu::io_detail {
namespace {

int64_t ns(const std::string& text, TimeUnit unit) {
  int64_t out = -1;
  bool exact = false;
  EXPECT_EQ(parse_time_ns(text, unit, out, exact), TimeStatus::ok) << text;
  return out;
}

TEST(ParseTimeNs, IntegerNanoseconds) {
  EXPECT_EQ(ns("1403636579758560000", TimeUnit::ns), 1403636579758560000);
  EXPECT_EQ(ns("0", TimeUnit::ns), 0);
  EXPECT_EQ(ns("+12", TimeUnit::ns), 12);
  EXPECT_EQ(ns("-12", TimeUnit::ns), -12);
  EXPECT_EQ(ns("9223372036854775807", TimeUnit::ns), INT64_MAX);
}

TEST(ParseTimeNs, DecimalSecondsAreExact) {
  EXPECT_EQ(ns("1403636580.863555670", TimeUnit::s), 1403636580863555670);
  EXPECT_EQ(ns("1403636580.863555622", TimeUnit::s), 1403636580863555622);
  EXPECT_EQ(ns("1403636580.8635556", TimeUnit::s), 1403636580863555600);
  EXPECT_EQ(ns("1403636580", TimeUnit::s), 1403636580000000000);
  EXPECT_EQ(ns("0.005", TimeUnit::s), 5000000);
  EXPECT_EQ(ns(".5", TimeUnit::s), 500000000);
  EXPECT_EQ(ns("12.", TimeUnit::s), 12000000000);
  EXPECT_EQ(ns("-1.5", TimeUnit::s), -1500000000);
}

TEST(ParseTimeNs, OtherUnits) {
  EXPECT_EQ(ns("1.5", TimeUnit::ms), 1500000);
  EXPECT_EQ(ns("1403636580863555", TimeUnit::us), 1403636580863555000);
  EXPECT_EQ(ns("1403636580863.555670", TimeUnit::ms), 1403636580863555670);
}

TEST(ParseTimeNs, ScientificNotationIsExact) {
  EXPECT_EQ(ns("1.40363657975856E+018", TimeUnit::ns), 1403636579758560000);
  EXPECT_EQ(ns("1.40363657975856e18", TimeUnit::ns), 1403636579758560000);
  EXPECT_EQ(ns("1.403636580863555670E9", TimeUnit::s), 1403636580863555670);
  EXPECT_EQ(ns("14036365808635556700e-10", TimeUnit::s), 1403636580863555670);
  EXPECT_EQ(ns("5E-3", TimeUnit::s), 5000000);
}

TEST(ParseTimeNs, SubNanosecondDigitsRoundAndReportInexact) {
  int64_t out = 0;
  bool exact = true;
  ASSERT_EQ(parse_time_ns("1.0000000005", TimeUnit::s, out, exact), TimeStatus::ok);
  EXPECT_EQ(out, 1000000001);
  EXPECT_FALSE(exact);
  ASSERT_EQ(parse_time_ns("1.0000000004", TimeUnit::s, out, exact), TimeStatus::ok);
  EXPECT_EQ(out, 1000000000);
  EXPECT_FALSE(exact);
  ASSERT_EQ(parse_time_ns("1.000000000000", TimeUnit::s, out, exact), TimeStatus::ok);
  EXPECT_EQ(out, 1000000000);
  EXPECT_TRUE(exact);
  ASSERT_EQ(parse_time_ns("0.4", TimeUnit::ns, out, exact), TimeStatus::ok);
  EXPECT_EQ(out, 0);
  EXPECT_FALSE(exact);
}

TEST(ParseTimeNs, RejectsBadText) {
  int64_t out = 0;
  bool exact = true;
  for (const char* bad : {"", "abc", "1,5", "1.2.3", "1e", "e5", "--1", "+-1", "1 2", "nan", "inf", "0x10", "."})
    EXPECT_EQ(parse_time_ns(bad, TimeUnit::ns, out, exact), TimeStatus::not_a_number) << bad;
}

TEST(ParseTimeNs, Overflow) {
  int64_t out = 0;
  bool exact = true;
  EXPECT_EQ(parse_time_ns("9223372036854775808", TimeUnit::ns, out, exact), TimeStatus::out_of_range);
  EXPECT_EQ(parse_time_ns("1403636580863555670", TimeUnit::s, out, exact), TimeStatus::out_of_range);
  EXPECT_EQ(parse_time_ns("1e30", TimeUnit::ns, out, exact), TimeStatus::out_of_range);
  EXPECT_EQ(parse_time_ns("123456789012345678901234", TimeUnit::ns, out, exact), TimeStatus::out_of_range);
}

TEST(ParseDouble, AcceptsAndRejects) {
  double v = 0;
  EXPECT_EQ(parse_double("-0.0991347015", v), NumberStatus::ok);
  EXPECT_DOUBLE_EQ(v, -0.0991347015);
  EXPECT_EQ(parse_double("+1.5e-3", v), NumberStatus::ok);
  EXPECT_DOUBLE_EQ(v, 1.5e-3);
  EXPECT_EQ(parse_double("4.70867E-05", v), NumberStatus::ok);
  EXPECT_DOUBLE_EQ(v, 4.70867e-05);
  EXPECT_EQ(parse_double("nan", v), NumberStatus::not_finite);
  EXPECT_EQ(parse_double("-inf", v), NumberStatus::not_finite);
  EXPECT_EQ(parse_double("1e999", v), NumberStatus::not_finite);
  EXPECT_EQ(parse_double("", v), NumberStatus::not_a_number);
  EXPECT_EQ(parse_double("1.5x", v), NumberStatus::not_a_number);
  EXPECT_EQ(parse_double("+-1", v), NumberStatus::not_a_number);
  EXPECT_EQ(parse_double("abc", v), NumberStatus::not_a_number);
}

TEST(SplitFields, CommaTrimsAndDropsTrailingDelimiter) {
  Fields f;
  ASSERT_EQ(split_fields("1, 2 ,3,", ',', f), 3u);
  EXPECT_EQ(f[0], "1");
  EXPECT_EQ(f[1], "2");
  EXPECT_EQ(f[2], "3");
  ASSERT_EQ(split_fields("1,,3", ',', f), 3u);
  EXPECT_EQ(f[1], "");
}

TEST(SplitFields, SpaceMeansAnyWhitespaceRun) {
  Fields f;
  ASSERT_EQ(split_fields("1 \t 2  3", ' ', f), 3u);
  EXPECT_EQ(f[2], "3");
}

TEST(SplitFields, CountsBeyondCapacity) {
  std::string line;
  for (size_t i = 0; i < kMaxFields + 6; ++i) line += "1,";
  Fields f;
  EXPECT_EQ(split_fields(line, ',', f), kMaxFields + 6);
}

TEST(LineCursor, BomCrlfAndCount) {
  const std::string text =
      "\xEF\xBB\xBF"
      "a\r\n  b  \r\n\r\nc";
  LineCursor c(text);
  EXPECT_EQ(c.count_lines(), 4u);
  std::string_view line;
  ASSERT_TRUE(c.next(line));
  EXPECT_EQ(line, "a");
  ASSERT_TRUE(c.next(line));
  EXPECT_EQ(line, "b");
  ASSERT_TRUE(c.next(line));
  EXPECT_EQ(line, "");
  ASSERT_TRUE(c.next(line));
  EXPECT_EQ(line, "c");
  EXPECT_EQ(c.line_number(), 4u);
  EXPECT_FALSE(c.next(line));
}

TEST(LineCursor, CountLinesLargeBuffer) {
  std::string text;
  for (int i = 0; i < 10000; ++i) text += "0123456789,abc\n";
  EXPECT_EQ(LineCursor(text).count_lines(), 10001u);
}

}  // namespace
}  // namespace camimu::io_detail
