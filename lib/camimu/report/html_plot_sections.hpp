// report.html's plot sections 1-5 (angular rates before/after alignment, correlation curve,
// per-axis rates, rotation residuals, step-2 residuals): captions and the placeholders report.js
// draws into, or a note where the plan has no plot.
#pragma once
#include <string>

#include "camimu/report/plot_plan.hpp"

namespace camimu::html {

std::string plot_sections(const PlotPlan& plan);

}  // namespace camimu::html
