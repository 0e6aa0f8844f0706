// The short human summary printed on stdout after a run.
#pragma once
#include <cstdio>
#include <string>
#include <vector>

#include "camimu/analysis/calibration_result.hpp"

namespace camimu::app {
void print_summary(std::FILE* out, const CalibrationResult& r, const std::string& output_dir,
                   const std::vector<std::string>& files);
}
