// report.html's plot sections 1-7 (angular rates before/after alignment, correlation curve,
// per-axis rates, rotation residuals, step-2 residuals, specific force trajectory vs
// accelerometer, time offset over windows): captions and the placeholders report.js draws into,
// or a note where the plan has no plot.
#pragma once
#include <string>

#include "camimu/analysis/calibration_result.hpp"
#include "camimu/report/plot_plan.hpp"

namespace camimu::html {

std::string plot_sections(const PlotPlan& plan, const CalibrationResult& r);

}  // namespace camimu::html
