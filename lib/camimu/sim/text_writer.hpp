// A fast buffered text file writer for large outputs: std::to_chars into a byte buffer, flushed
// with fwrite to `path.tmp`, renamed over `path` on commit(). Internal to sim/.
#pragma once
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

namespace camimu::sim::detail {

class TextWriter {
 public:
  explicit TextWriter(std::string path);  // opens path + ".tmp"; InputError on failure
  ~TextWriter();                          // without commit(): closes and removes the temp file
  TextWriter(const TextWriter&) = delete;
  TextWriter& operator=(const TextWriter&) = delete;

  TextWriter& str(const char* s);
  TextWriter& str(const std::string& s) { return str(s.c_str()); }
  TextWriter& ch(char c);
  TextWriter& num(double v);  // shortest round-trip decimal (std::to_chars)
  // As num(), but a mantissa without '.' gets ".0" before its exponent ("8e-04" -> "8.0e-04"),
  // so YAML 1.1 readers (PyYAML) also read it as a float.
  TextWriter& yaml_num(double v);
  TextWriter& integer(int64_t v);
  TextWriter& seconds_from_ns(int64_t t_ns);  // exact "sec.nnnnnnnnn", no double on the way
  void commit();                              // flush, close, rename path.tmp -> path

 private:
  void reserve(size_t n) {
    if (buffer_.size() - used_ < n) flush();
  }
  void flush();

  std::string path_, tmp_path_;
  std::FILE* file_ = nullptr;
  std::vector<char> buffer_;
  size_t used_ = 0;
};

}  // namespace camimu::sim::detail
