// Atomic output directory: files are written into a staging directory beside the target, and
// commit() swaps it into place. A run that fails (or is killed) before commit() leaves any
// previous results untouched; the destructor removes an uncommitted staging directory.
#pragma once
#include <string>

namespace camimu {

class StagedOutputDir {
 public:
  explicit StagedOutputDir(std::string final_dir);
  ~StagedOutputDir();
  StagedOutputDir(const StagedOutputDir&) = delete;
  StagedOutputDir& operator=(const StagedOutputDir&) = delete;

  // Writes `name` inside the staging directory (file written then fsync'ed).
  void write(const std::string& name, const std::string& content);
  std::string staging_path(const std::string& name) const;
  // Replaces final_dir by the staging directory (rename; the old one is removed afterwards).
  void commit();
  const std::string& final_dir() const { return final_dir_; }

 private:
  std::string final_dir_, staging_dir_;
  bool committed_ = false;
};

// Writes a single file atomically (temp file in the same directory + rename).
void write_file_atomic(const std::string& path, const std::string& content);

}  // namespace camimu
