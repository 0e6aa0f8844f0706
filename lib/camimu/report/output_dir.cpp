#include "camimu/report/output_dir.hpp"

#include <fcntl.h>
#include <stdio.h>  // renameat2, RENAME_EXCHANGE (glibc >= 2.28)
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <random>

#include "camimu/core/errors.hpp"

namespace fs = std::filesystem;

namespace camimu {
namespace {
std::string unique_suffix() {
  std::random_device rd;
  return std::to_string(::getpid()) + "-" + std::to_string(rd());
}

void write_and_sync(const std::string& path, const std::string& content) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0) throw InputError(path, 0, "", std::string("cannot write: ") + std::strerror(errno));
  size_t off = 0;
  while (off < content.size()) {
    const ssize_t n = ::write(fd, content.data() + off, content.size() - off);
    if (n < 0) {
      if (errno == EINTR) continue;
      ::close(fd);
      throw InputError(path, 0, "", std::string("write failed: ") + std::strerror(errno));
    }
    off += static_cast<size_t>(n);
  }
  ::fsync(fd);
  ::close(fd);
}
}  // namespace

StagedOutputDir::StagedOutputDir(std::string final_dir) : final_dir_(std::move(final_dir)) {
  fs::path target = fs::absolute(final_dir_).lexically_normal();
  if (target.filename().empty()) target = target.parent_path();
  std::error_code ec;
  fs::create_directories(target.parent_path(), ec);
  if (ec) throw InputError(target.parent_path().string(), 0, "", "cannot create the output directory: " + ec.message());
  if (fs::exists(target) && !fs::is_directory(target))
    throw InputError(target.string(), 0, "", "output path exists and is not a directory");
  staging_dir_ =
      (target.parent_path() / ("." + target.filename().string() + ".camimu-tmp-" + unique_suffix())).string();
  fs::create_directory(staging_dir_, ec);
  if (ec) throw InputError(staging_dir_, 0, "", "cannot create a staging directory: " + ec.message());
  final_dir_ = target.string();
}

StagedOutputDir::~StagedOutputDir() {
  if (!committed_) {
    std::error_code ec;
    fs::remove_all(staging_dir_, ec);
  }
}

std::string StagedOutputDir::staging_path(const std::string& name) const {
  return (fs::path(staging_dir_) / name).string();
}

void StagedOutputDir::write(const std::string& name, const std::string& content) {
  write_and_sync(staging_path(name), content);
}

void StagedOutputDir::commit() {
  std::error_code ec;
  if (fs::exists(final_dir_)) {
    // Keep files in the old directory that this run does not produce (e.g. a user's notes):
    // copy them into the staging directory first (copy, so a kill here loses nothing), then swap.
    for (const auto& entry : fs::directory_iterator(final_dir_)) {
      const fs::path dst = fs::path(staging_dir_) / entry.path().filename();
      if (!fs::exists(dst)) fs::copy(entry.path(), dst, fs::copy_options::recursive, ec);
    }
    // Atomic swap where the kernel supports it: final_dir never stops existing.
    if (::renameat2(AT_FDCWD, staging_dir_.c_str(), AT_FDCWD, final_dir_.c_str(), RENAME_EXCHANGE) == 0) {
      fs::remove_all(staging_dir_, ec);  // now holds the previous results
      committed_ = true;
      return;
    }
    const std::string old = final_dir_ + ".camimu-old-" + unique_suffix();
    fs::rename(final_dir_, old, ec);
    if (ec) throw InputError(final_dir_, 0, "", "cannot replace the output directory: " + ec.message());
    fs::rename(staging_dir_, final_dir_, ec);
    if (ec) {
      fs::rename(old, final_dir_);
      throw InputError(final_dir_, 0, "", "cannot move results into place: " + ec.message());
    }
    fs::remove_all(old, ec);
  } else {
    fs::rename(staging_dir_, final_dir_, ec);
    if (ec) throw InputError(final_dir_, 0, "", "cannot move results into place: " + ec.message());
  }
  committed_ = true;
}

void write_file_atomic(const std::string& path, const std::string& content) {
  const std::string tmp = path + ".camimu-tmp-" + unique_suffix();
  write_and_sync(tmp, content);
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw InputError(path, 0, "", "cannot write: " + ec.message());
  }
}

}  // namespace camimu
