// Text-parsing helpers for the input readers (see parse_util.hpp).
#include "camimu/io/parse_util.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <cerrno>

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include "camimu/core/errors.hpp"

namespace camimu::io_detail {
namespace {
inline bool is_digit(char c) { return c >= '0' && c <= '9'; }

int unit_exp10(TimeUnit unit) {
  switch (unit) {
    case TimeUnit::s: return 9;
    case TimeUnit::ms: return 6;
    case TimeUnit::us: return 3;
    case TimeUnit::ns: return 0;
  }
  return 0;
}

struct FdCloser {
  int fd;
  ~FdCloser() { ::close(fd); }
};
}  // namespace

FileBuffer::~FileBuffer() {
  if (map_) ::munmap(map_, size_);
}
FileBuffer::FileBuffer(FileBuffer&& o) noexcept : heap_(std::move(o.heap_)), map_(o.map_), size_(o.size_) {
  o.map_ = nullptr;
  o.size_ = 0;
}
FileBuffer& FileBuffer::operator=(FileBuffer&& o) noexcept {
  if (this != &o) {
    if (map_) ::munmap(map_, size_);
    heap_ = std::move(o.heap_);
    map_ = o.map_;
    size_ = o.size_;
    o.map_ = nullptr;
    o.size_ = 0;
  }
  return *this;
}

FileBuffer read_whole_file(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw InputError(path, 0, "", "cannot open file");
  const FdCloser closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0) throw InputError(path, 0, "", "cannot open file");
  if (S_ISDIR(st.st_mode)) throw InputError(path, 0, "", "cannot open file (it is a directory)");
  FileBuffer buf;
  if (S_ISREG(st.st_mode)) {
    buf.size_ = static_cast<size_t>(st.st_size);
    if (buf.size_ == 0) return buf;
    void* m = ::mmap(nullptr, buf.size_, PROT_READ, MAP_PRIVATE | MAP_POPULATE, fd, 0);
    if (m != MAP_FAILED) {
      ::madvise(m, buf.size_, MADV_SEQUENTIAL);
      buf.map_ = m;
      return buf;
    }
  }
  // Pipes and other streams (or a failed mmap): read, growing the buffer as needed.
  size_t capacity = buf.size_ > 0 ? buf.size_ + 1 : size_t{1} << 16;
  buf.size_ = 0;
  buf.heap_.reset(new char[capacity]);
  for (;;) {
    const ssize_t got = ::read(fd, buf.heap_.get() + buf.size_, capacity - buf.size_);
    if (got < 0) {
      if (errno == EINTR) continue;
      throw InputError(path, 0, "", "cannot read file");
    }
    if (got == 0) break;
    buf.size_ += static_cast<size_t>(got);
    if (buf.size_ == capacity) {
      capacity *= 2;
      std::unique_ptr<char[]> bigger(new char[capacity]);
      std::memcpy(bigger.get(), buf.heap_.get(), buf.size_);
      buf.heap_ = std::move(bigger);
    }
  }
  return buf;
}

std::string_view trim(std::string_view s) {
  size_t b = 0, e = s.size();
  while (b < e && is_blank(s[b])) ++b;
  while (e > b && is_blank(s[e - 1])) --e;
  return s.substr(b, e - b);
}

LineCursor::LineCursor(std::string_view text) : pos_(text.data()), end_(text.data() + text.size()) {
  if (text.size() >= 3 && std::memcmp(pos_, "\xEF\xBB\xBF", 3) == 0) pos_ += 3;
}

bool LineCursor::next(std::string_view& line) {
  if (pos_ >= end_) return false;
  const char* nl = static_cast<const char*>(std::memchr(pos_, '\n', static_cast<size_t>(end_ - pos_)));
  const char* line_end = nl ? nl : end_;
  line = trim(std::string_view(pos_, static_cast<size_t>(line_end - pos_)));
  unterminated_ = nl == nullptr;
  pos_ = nl ? nl + 1 : end_;
  ++line_number_;
  return true;
}

size_t LineCursor::count_lines() const {
  // Byte counters in blocks of 255 x 16 let the compiler vectorise this (~10x std::count).
  size_t n = 1;
  const char* p = pos_;
  constexpr int kLanes = 16, kRounds = 255;
  while (end_ - p >= kLanes * kRounds) {
    unsigned char lane[kLanes] = {};
    for (int r = 0; r < kRounds; ++r)
      for (int j = 0; j < kLanes; ++j) lane[j] = static_cast<unsigned char>(lane[j] + (p[r * kLanes + j] == '\n'));
    for (int j = 0; j < kLanes; ++j) n += lane[j];
    p += kLanes * kRounds;
  }
  for (; p != end_; ++p) n += *p == '\n';
  return n;
}

size_t split_fields(std::string_view line, char delimiter, Fields& out) {
  size_t n = 0;
  const char* p = line.data();
  const char* const end = p + line.size();
  if (p == end) return 0;
  if (delimiter == ' ') {
    while (p != end) {
      const char* b = p;
      while (p != end && *p != ' ' && *p != '\t') ++p;
      if (n < kMaxFields) out[n] = std::string_view(b, static_cast<size_t>(p - b));
      ++n;
      while (p != end && (*p == ' ' || *p == '\t')) ++p;
    }
    return n;
  }
  for (;;) {
    const char* d = static_cast<const char*>(std::memchr(p, delimiter, static_cast<size_t>(end - p)));
    const char* field_end = d ? d : end;
    if (n < kMaxFields) out[n] = trim(std::string_view(p, static_cast<size_t>(field_end - p)));
    ++n;
    if (!d) break;
    p = d + 1;
    if (p == end) break;  // trailing delimiter: no extra empty field
  }
  return n;
}

std::string delimiter_name(char delimiter) {
  switch (delimiter) {
    case ',': return "comma-separated";
    case ' ': return "space-separated";
    case '\t': return "tab-separated";
    case ';': return "semicolon-separated";
    default: return std::string("'") + delimiter + "'-separated";
  }
}

char detect_delimiter(std::string_view line) {
  for (const char d : {',', ';', '\t'})
    if (line.find(d) != std::string_view::npos) return d;
  return ' ';
}

std::string field_count_message(std::string_view line, char delimiter, size_t expected, bool at_least, size_t got,
                                const std::string& delimiter_key) {
  std::string m = "expected " + std::string(at_least ? "at least " : "") + std::to_string(expected) + " " +
                  delimiter_name(delimiter) + " fields, got " + std::to_string(got);
  Fields f;
  for (const char d : {',', '\t', ';', ' '}) {
    if (d == delimiter || (d == '\t' && delimiter == ' ')) continue;  // ' ' already splits on tabs
    const size_t n = split_fields(line, d, f);
    if (n > 1 && n != got && (at_least ? n >= expected : n == expected || n > got))
      return m + "; the line has " + std::to_string(n) + " " + delimiter_name(d) + " fields: set " + delimiter_key +
             ", or see `camimu inspect`";
  }
  return m;
}

std::string field_count_cause(const Fields& f, size_t expected, size_t got, bool unterminated, size_t line_number,
                              const std::string& columns_key) {
  if (unterminated && got < expected) return "; the last line is cut: truncated file?";
  if (got == expected + 1 && !f[0].empty() && f[0].size() <= 19 &&
      std::all_of(f[0].begin(), f[0].end(), [](char c) { return c >= '0' && c <= '9'; }) &&
      std::stoull(std::string(f[0])) < line_number)
    return "; the first field (" + std::string(f[0]) +
           ") looks like a row number: a leading index column, as pandas' to_csv writes without index=False? "
           "Remove that column, or give the column map (" +
           columns_key + ") with every column one to the right";
  return "";
}

NumberStatus parse_double(std::string_view s, double& out) {
  const char* b = s.data();
  const char* e = b + s.size();
  if (b != e && *b == '+') {
    ++b;
    if (b != e && (*b == '+' || *b == '-')) return NumberStatus::not_a_number;
  }
  const auto r = std::from_chars(b, e, out, std::chars_format::general);
  if (r.ptr != e) return NumberStatus::not_a_number;
  if (r.ec == std::errc::result_out_of_range) return NumberStatus::not_finite;
  if (r.ec != std::errc()) return NumberStatus::not_a_number;
  if (!std::isfinite(out)) return NumberStatus::not_finite;
  return NumberStatus::ok;
}

TimeStatus parse_time_ns(std::string_view s, TimeUnit unit, int64_t& out_ns, bool& exact_ns) {
  // Fast path: plain unsigned integers of up to 19 digits (always fit in uint64).
  if (!s.empty() && s.size() <= 19) {
    uint64_t v = 0;
    size_t i = 0;
    for (; i < s.size(); ++i) {
      const auto d = static_cast<unsigned>(s[i]) - '0';
      if (d > 9) break;
      v = v * 10 + d;
    }
    if (i == s.size()) {
      for (int k = unit_exp10(unit); k > 0; --k)
        if (__builtin_mul_overflow(v, uint64_t{10}, &v)) return TimeStatus::out_of_range;
      if (v > static_cast<uint64_t>(INT64_MAX)) return TimeStatus::out_of_range;
      out_ns = static_cast<int64_t>(v);
      exact_ns = true;
      return TimeStatus::ok;
    }
  }
  const char* p = s.data();
  const char* const end = p + s.size();
  bool negative = false;
  if (p != end && (*p == '+' || *p == '-')) negative = *p++ == '-';
  const char* const int_begin = p;
  while (p != end && is_digit(*p)) ++p;
  const long n_int = static_cast<long>(p - int_begin);
  const char* frac_begin = p;
  long n_frac = 0;
  if (p != end && *p == '.') {
    frac_begin = ++p;
    while (p != end && is_digit(*p)) ++p;
    n_frac = static_cast<long>(p - frac_begin);
  }
  if (n_int + n_frac == 0) return TimeStatus::not_a_number;
  long exp10 = 0;
  if (p != end && (*p == 'e' || *p == 'E')) {
    ++p;
    bool exp_negative = false;
    if (p != end && (*p == '+' || *p == '-')) exp_negative = *p++ == '-';
    if (p == end || !is_digit(*p)) return TimeStatus::not_a_number;
    for (; p != end && is_digit(*p); ++p)
      if (exp10 < 1000000) exp10 = exp10 * 10 + (*p - '0');
    if (exp_negative) exp10 = -exp10;
  }
  if (p != end) return TimeStatus::not_a_number;

  // value_ns = D * 10^shift, D the integer made of all int and fraction digits.
  const long n_digits = n_int + n_frac;
  const long shift = exp10 - n_frac + unit_exp10(unit);
  const long n_keep = shift < 0 ? n_digits + shift : n_digits;  // digits left of the ns point
  auto digit = [&](long i) -> unsigned {
    return static_cast<unsigned>(i < n_int ? int_begin[i] : frac_begin[i - n_int]) - '0';
  };

  uint64_t v = 0;
  for (long i = 0; i < n_keep; ++i) {
    if (__builtin_mul_overflow(v, uint64_t{10}, &v) || __builtin_add_overflow(v, uint64_t{digit(i)}, &v))
      return TimeStatus::out_of_range;
  }
  bool exact = true;
  if (shift < 0) {
    for (long i = std::max(n_keep, 0L); i < n_digits && exact; ++i) exact = digit(i) == 0;
    if (n_keep >= 0 && n_keep < n_digits && digit(n_keep) >= 5 && __builtin_add_overflow(v, uint64_t{1}, &v))
      return TimeStatus::out_of_range;
  } else if (v != 0) {
    for (long i = 0; i < shift; ++i)
      if (__builtin_mul_overflow(v, uint64_t{10}, &v)) return TimeStatus::out_of_range;
  }
  if (v > static_cast<uint64_t>(INT64_MAX)) return TimeStatus::out_of_range;
  out_ns = negative ? -static_cast<int64_t>(v) : static_cast<int64_t>(v);
  exact_ns = exact;
  return TimeStatus::ok;
}

bool has_binary_bytes(std::string_view s) {
  for (char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if ((u < 0x20 && c != '\t' && c != '\r' && c != '\n' && c != '\v' && c != '\f') || u == 0x7f) return true;
  }
  return false;
}

std::string quoted(std::string_view s) {
  constexpr size_t kMax = 40;
  std::string out = "'";
  for (size_t i = 0; i < s.size() && i < kMax; ++i) {
    const auto u = static_cast<unsigned char>(s[i]);
    out += (u < 0x20 || u == 0x7f) ? '?' : s[i];
  }
  if (s.size() > kMax) out += "...";
  out += "'";
  return out;
}

bool looks_numeric_start(std::string_view line) {
  if (line.empty()) return false;
  const char c = line[0];
  return is_digit(c) || c == '+' || c == '-' || c == '.';
}

const char* time_unit_name(TimeUnit unit) {
  switch (unit) {
    case TimeUnit::s: return "s";
    case TimeUnit::ms: return "ms";
    case TimeUnit::us: return "us";
    case TimeUnit::ns: return "ns";
  }
  return "?";
}

void throw_line_error(const std::string& path, size_t line, const std::string& field, const std::string& message,
                      std::string_view raw_line) {
  if (has_binary_bytes(raw_line)) throw InputError(path, line, "", "binary data: this does not look like a text file");
  throw InputError(path, line, field, message);
}

void throw_bad_number(const std::string& path, size_t line, const char* field, NumberStatus status,
                      std::string_view text, std::string_view raw_line) {
  const std::string what = status == NumberStatus::not_finite ? "not a finite number: " : "not a number: ";
  throw_line_error(path, line, field, text.empty() ? std::string("empty field") : what + quoted(text), raw_line);
}

int64_t parse_time_field(std::string_view text, TimeUnit unit, const std::string& path, size_t line,
                         std::string_view raw_line) {
  int64_t t_ns = 0;
  bool exact = true;
  switch (parse_time_ns(text, unit, t_ns, exact)) {
    case TimeStatus::ok: break;
    case TimeStatus::not_a_number:
      throw_line_error(path, line, "timestamp",
                       text.empty() ? std::string("empty field") : "not a number: " + quoted(text), raw_line);
    case TimeStatus::out_of_range: {
      std::string msg = quoted(text) + " " + time_unit_name(unit) + " is outside the int64 nanosecond range";
      if (unit != TimeUnit::ns) msg += "; values this large look like nanoseconds (or us/ms): check time_unit";
      throw InputError(path, line, "timestamp", msg);
    }
  }
  // |t| <= 2^62 ns (146 years either side of the clock's zero) keeps every difference of two
  // stamps inside int64.
  constexpr int64_t kMaxAbsStampNs = int64_t{1} << 62;
  if (t_ns > kMaxAbsStampNs || t_ns < -kMaxAbsStampNs)
    throw InputError(path, line, "timestamp",
                     quoted(text) + " is outside the supported range of +-2^62 ns (146 years)");
  if (!exact && unit == TimeUnit::ns)
    throw InputError(path, line, "timestamp",
                     quoted(text) + " has fractional nanoseconds: the timestamps look like seconds; set time_unit: s");
  return t_ns;
}

int64_t parse_sec_nanosec_fields(std::string_view sec, std::string_view nanosec, const std::string& path, size_t line,
                                 std::string_view raw_line) {
  const int64_t s_ns = parse_time_field(sec, TimeUnit::s, path, line, raw_line);
  const int64_t n = parse_time_field(nanosec, TimeUnit::ns, path, line, raw_line);
  if (n < 0 || n > 999999999)
    throw InputError(path, line, "timestamp", "nanosec " + quoted(nanosec) + " is outside 0..999999999");
  if (s_ns > (int64_t{1} << 62)) throw InputError(path, line, "timestamp", quoted(sec) + " s is out of range");
  return s_ns + n;  // builtin_interfaces/Time: t = sec + nanosec, nanosec >= 0 even when sec < 0
}

std::string_view first_content_line(std::string_view text, size_t& line_number) {
  LineCursor cursor(text);
  std::string_view line;
  while (cursor.next(line)) {
    if (line.empty() || line[0] == '#') continue;
    line_number = cursor.line_number();
    return line;
  }
  line_number = 0;
  return {};
}

void throw_not_increasing(int64_t t_ns, size_t line, int64_t prev_t_ns, size_t prev_line, const std::string& path) {
  const std::string what = t_ns == prev_t_ns ? "duplicate timestamp: " : "timestamp goes backwards: ";
  throw InputError(path, line, "timestamp",
                   what + std::to_string(t_ns) + " ns on line " + std::to_string(line) + " is not after " +
                       std::to_string(prev_t_ns) + " ns on line " + std::to_string(prev_line));
}

std::string time_unit_warning(TimeUnit declared, int64_t median_step_ns, int64_t last_t_ns) {
  if (declared == TimeUnit::ns && median_step_ns > 0 && median_step_ns < 1000 && last_t_ns < 100000000000LL) {
    return "median time step is " + std::to_string(median_step_ns) +
           " ns with time_unit ns: the timestamps look like seconds; set time_unit: s";
  }
  return "";
}

}  // namespace camimu::io_detail
