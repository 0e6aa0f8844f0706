// report.html's section 6: per-parameter observability verdicts, weakest directions, advice,
// per-axis excitation and the single-axis check, with the excitation plot's placeholder.
#pragma once
#include <string>

#include "camimu/analysis/calibration_result.hpp"

namespace camimu::html {

std::string observability_section(const CalibrationResult& r);

}  // namespace camimu::html
