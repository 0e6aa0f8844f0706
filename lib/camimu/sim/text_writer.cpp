#include "camimu/sim/text_writer.hpp"

#include <cerrno>
#include <charconv>
#include <cstring>
#include <filesystem>

#include "camimu/core/errors.hpp"

namespace camimu::sim::detail {

TextWriter::TextWriter(std::string path) : path_(std::move(path)), tmp_path_(path_ + ".tmp"), buffer_(1 << 22) {
  file_ = std::fopen(tmp_path_.c_str(), "wb");
  if (!file_) throw InputError(tmp_path_, 0, "", std::string("cannot open for writing: ") + std::strerror(errno));
}

TextWriter::~TextWriter() {
  if (file_) {
    std::fclose(file_);
    std::error_code ec;
    std::filesystem::remove(tmp_path_, ec);
  }
}

void TextWriter::flush() {
  if (used_ > 0 && std::fwrite(buffer_.data(), 1, used_, file_) != used_)
    throw InputError(tmp_path_, 0, "", std::string("write failed: ") + std::strerror(errno));
  used_ = 0;
}

TextWriter& TextWriter::str(const char* s) {
  const size_t n = std::strlen(s);
  if (n > buffer_.size()) {
    flush();
    if (std::fwrite(s, 1, n, file_) != n) throw InputError(tmp_path_, 0, "", "write failed");
    return *this;
  }
  reserve(n);
  std::memcpy(buffer_.data() + used_, s, n);
  used_ += n;
  return *this;
}

TextWriter& TextWriter::ch(char c) {
  reserve(1);
  buffer_[used_++] = c;
  return *this;
}

TextWriter& TextWriter::num(double v) {
  reserve(32);
  auto res = std::to_chars(buffer_.data() + used_, buffer_.data() + used_ + 32, v);
  used_ = static_cast<size_t>(res.ptr - buffer_.data());
  return *this;
}

TextWriter& TextWriter::yaml_num(double v) {
  char tmp[40];
  auto res = std::to_chars(tmp, tmp + 32, v);
  const std::string text(tmp, res.ptr);
  const auto e = text.find('e');
  if (e != std::string::npos && text.find('.') == std::string::npos)
    return str(text.substr(0, e) + ".0" + text.substr(e));
  return str(text);
}

TextWriter& TextWriter::integer(int64_t v) {
  reserve(24);
  auto res = std::to_chars(buffer_.data() + used_, buffer_.data() + used_ + 24, v);
  used_ = static_cast<size_t>(res.ptr - buffer_.data());
  return *this;
}

// t_ns = sec * 1e9 + nsec with 0 <= nsec < 1e9 for |t|; the sign is written separately.
TextWriter& TextWriter::seconds_from_ns(int64_t t_ns) {
  reserve(32);
  uint64_t mag = t_ns < 0 ? static_cast<uint64_t>(-(t_ns + 1)) + 1 : static_cast<uint64_t>(t_ns);
  if (t_ns < 0) buffer_[used_++] = '-';
  auto res = std::to_chars(buffer_.data() + used_, buffer_.data() + used_ + 24, mag / 1000000000ULL);
  used_ = static_cast<size_t>(res.ptr - buffer_.data());
  buffer_[used_++] = '.';
  uint64_t frac = mag % 1000000000ULL;
  for (int i = 8; i >= 0; --i) {
    buffer_[used_ + static_cast<size_t>(i)] = static_cast<char>('0' + frac % 10);
    frac /= 10;
  }
  used_ += 9;
  return *this;
}

void TextWriter::commit() {
  flush();
  const bool ok = std::fclose(file_) == 0;
  file_ = nullptr;
  if (!ok) throw InputError(tmp_path_, 0, "", "close failed");
  std::error_code ec;
  std::filesystem::rename(tmp_path_, path_, ec);
  if (ec) throw InputError(path_, 0, "", "cannot rename " + tmp_path_ + ": " + ec.message());
}

}  // namespace camimu::sim::detail
