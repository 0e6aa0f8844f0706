// Allocation-free text-parsing helpers shared by the input readers: whole-file reading,
// line iteration (CRLF, BOM, comments, blanks), field splitting, std::from_chars numbers,
// exact decimal-to-nanosecond timestamps, and timestamp-series checks.
#pragma once
#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "camimu/io/formats.hpp"

namespace camimu::io_detail {

// The whole file in memory: memory-mapped for regular files, read into the heap otherwise
// (pipes). Throws InputError(path, 0, "", "cannot open file") when it cannot be opened.
class FileBuffer {
 public:
  FileBuffer() = default;
  ~FileBuffer();
  FileBuffer(FileBuffer&& other) noexcept;
  FileBuffer& operator=(FileBuffer&& other) noexcept;
  FileBuffer(const FileBuffer&) = delete;
  FileBuffer& operator=(const FileBuffer&) = delete;
  std::string_view view() const { return {map_ ? static_cast<const char*>(map_) : heap_.get(), size_}; }

 private:
  friend FileBuffer read_whole_file(const std::string& path);
  std::unique_ptr<char[]> heap_;
  void* map_ = nullptr;
  size_t size_ = 0;
};
FileBuffer read_whole_file(const std::string& path);

// Walks lines of a text buffer. Skips a leading UTF-8 BOM, strips '\r' and surrounding blanks.
class LineCursor {
 public:
  explicit LineCursor(std::string_view text);
  // Next line (trimmed, may be empty). Returns false at the end of the text.
  bool next(std::string_view& line);
  size_t line_number() const { return line_number_; }  // 1-based number of the last line
  // The last line returned ended the text without a newline (a file cut short ends so).
  bool unterminated() const { return unterminated_; }
  // Rough count of remaining lines (for reserving vectors).
  size_t count_lines() const;

 private:
  const char* pos_;
  const char* end_;
  size_t line_number_ = 0;
  bool unterminated_ = false;
};

inline bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }
std::string_view trim(std::string_view s);

// Splits a trimmed line into fields. delimiter ' ' means any run of spaces/tabs; any other char
// splits exactly on it and trims blanks around each field. A delimiter at the end of the line
// does not start an extra field. Stores at most out.size() fields; returns the true count.
constexpr size_t kMaxFields = 128;  // ROS exports of nav_msgs/Odometry have ~90 columns
using Fields = std::array<std::string_view, kMaxFields>;
size_t split_fields(std::string_view line, char delimiter, Fields& out);

// "comma-separated", "space-separated" (for ' ', any blanks), "tab-separated", ...
std::string delimiter_name(char delimiter);

// The delimiter of a data line when the format leaves it open: ',' when the line holds one, else
// ';', else '\t', else ' ' (blanks).
char detect_delimiter(std::string_view line);

// The message for a line with the wrong number of fields. When another delimiter would split the
// line into enough fields it says so and names the setting: "expected 7 comma-separated fields,
// got 1; the line has 4 space-separated fields: set imu.delimiter, or see `camimu inspect`".
std::string field_count_message(std::string_view line, char delimiter, size_t expected, bool at_least, size_t got,
                                const std::string& delimiter_key);

// What a line's place or first field tell about its wrong field count, appended to
// field_count_message ("" when nothing): fewer fields on a last line without a newline is a file
// cut short; one field more than `expected` whose first field is a row number (at most the
// line's number) is a leading index column, as pandas' to_csv writes by default.
std::string field_count_cause(const Fields& fields, size_t expected, size_t got, bool unterminated, size_t line_number,
                              const std::string& columns_key);

enum class NumberStatus { ok, not_a_number, not_finite };
// A finite double via std::from_chars (accepts a leading '+', scientific notation).
NumberStatus parse_double(std::string_view s, double& out);

enum class TimeStatus { ok, not_a_number, out_of_range };
// Exact conversion of decimal text (optionally with an exponent, e.g. "1403636580.863555670" or
// "1.40363657975856E+018") in `unit` to integer nanoseconds; digits are combined as integers,
// never through a double. Sub-nanosecond digits are rounded half away from zero and reported
// through `exact_ns` (false when any dropped digit was non-zero).
TimeStatus parse_time_ns(std::string_view s, TimeUnit unit, int64_t& out_ns, bool& exact_ns);

// True when the text holds control bytes that never occur in a CSV/TUM text file.
bool has_binary_bytes(std::string_view s);
// The text quoted for a message: at most 40 chars, non-printable bytes shown as '?'.
std::string quoted(std::string_view s);

// True when a trimmed line's first character could start a number (digit, sign, '.').
bool looks_numeric_start(std::string_view line);

// Median of consecutive differences of get_t(item) (ns), from an evenly strided subsample
// of at most ~100k steps; 0 when fewer than two items.
template <class T, class GetT>
int64_t median_step_ns_of(const std::vector<T>& items, GetT get_t);

const char* time_unit_name(TimeUnit unit);

// ---- line-level validation shared by the readers; every failure throws InputError ----

// Throws InputError(path, line, field, message); when the raw line holds binary bytes the
// message says so instead (the file is probably not text).
[[noreturn]] void throw_line_error(const std::string& path, size_t line, const std::string& field,
                                   const std::string& message, std::string_view raw_line);

// The number in a value field, or InputError naming the field.
[[noreturn]] void throw_bad_number(const std::string& path, size_t line, const char* field, NumberStatus status,
                                   std::string_view text, std::string_view raw_line);
inline double parse_value_field(std::string_view text, const char* field, const std::string& path, size_t line,
                                std::string_view raw_line) {
  double v = 0;
  const NumberStatus st = parse_double(text, v);
  if (st != NumberStatus::ok) throw_bad_number(path, line, field, st, text, raw_line);
  return v;
}

// The time field converted to ns, or InputError (field "timestamp"): not a number, outside the
// int64 ns range (with a unit hint), or fractional nanoseconds when unit is ns.
int64_t parse_time_field(std::string_view text, TimeUnit unit, const std::string& path, size_t line,
                         std::string_view raw_line);

// A stamp in two fields, integer seconds and nanoseconds (builtin_interfaces/Time), to ns; the
// nanoseconds must lie in 0..999999999 (field "timestamp").
int64_t parse_sec_nanosec_fields(std::string_view sec, std::string_view nanosec, const std::string& path, size_t line,
                                 std::string_view raw_line);

// The first line that is neither blank nor a '#' comment, and its 1-based number (0: none).
std::string_view first_content_line(std::string_view text, size_t& line_number);

// Throws unless t_ns comes strictly after prev_t_ns (from prev_line); the message names both lines.
inline void check_increasing(int64_t t_ns, size_t line, int64_t prev_t_ns, size_t prev_line, const std::string& path);
[[noreturn]] void throw_not_increasing(int64_t t_ns, size_t line, int64_t prev_t_ns, size_t prev_line,
                                       const std::string& path);
inline void check_increasing(int64_t t_ns, size_t line, int64_t prev_t_ns, size_t prev_line, const std::string& path) {
  if (prev_line != 0 && t_ns <= prev_t_ns) throw_not_increasing(t_ns, line, prev_t_ns, prev_line, path);
}

// The readers' rule for lines that hold no data: blank lines, '#' comments anywhere, and one
// header line, the first other line when it does not start like a number. Returns true for such
// a line; for the header it clears `header_possible` and sets `header`. The first data line also
// clears `header_possible`. A header with binary bytes is an error (the file is not text).
inline bool skip_non_data_line(std::string_view line, size_t line_number, bool& header_possible,
                               std::string_view& header, const std::string& path) {
  if (line.empty() || line[0] == '#') return true;
  if (!header_possible) return false;
  header_possible = false;
  if (looks_numeric_start(line)) return false;
  if (has_binary_bytes(line)) throw_line_error(path, line_number, "", "", line);
  header = line;
  return true;
}

// A warning when timestamps declared in ns look like seconds (median step < 1000 ns and
// values < 1e11); empty otherwise.
std::string time_unit_warning(TimeUnit declared, int64_t median_step_ns, int64_t last_t_ns);

}  // namespace camimu::io_detail

// ---- template implementation ----
#include <algorithm>

namespace camimu::io_detail {
template <class T, class GetT>
int64_t median_step_ns_of(const std::vector<T>& items, GetT get_t) {
  if (items.size() < 2) return 0;
  const size_t steps = items.size() - 1;
  const size_t stride = std::max<size_t>(1, steps / 100000);
  std::vector<int64_t> d;
  d.reserve(steps / stride + 1);
  for (size_t i = 0; i < steps; i += stride) d.push_back(get_t(items[i + 1]) - get_t(items[i]));
  std::nth_element(d.begin(), d.begin() + d.size() / 2, d.end());
  return d[d.size() / 2];
}
}  // namespace camimu::io_detail
