// Writes every output of one calibration run into its output directory, atomically:
// calibration.yaml, camchain-imucam.yaml, residuals.csv and the requested exports.
#pragma once
#include <string>
#include <vector>

#include "camimu/analysis/calibration_result.hpp"

namespace camimu {

struct OutputRequest {
  std::string output_dir;
  std::vector<std::string> exports;  // extra formats (see export_formats())
  bool residuals_csv = true;
  bool report = true;
  bool timings = true;  // false: no wall-clock times in the files, so reruns are byte-identical
};

// Export formats that --export accepts.
const std::vector<std::string>& export_formats();
// Throws UsageError naming the unknown format and listing the known ones.
void check_export_formats(const std::vector<std::string>& formats);

// Returns the names of the files written (relative to output_dir).
std::vector<std::string> write_results(const CalibrationResult& r, const OutputRequest& request);

}  // namespace camimu
