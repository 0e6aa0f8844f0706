// The data report.html embeds as JSON (<script type="application/json" id="camimu-data">) and
// report.js plots: the planned series, min/max-decimated (decimate_min_max), strings escaped so
// the text can sit inside a <script> element, non-finite numbers as null. Keys: docs/report.md.
#pragma once
#include <string>

#include "camimu/analysis/calibration_result.hpp"
#include "camimu/report/html_report.hpp"
#include "camimu/report/plot_plan.hpp"

namespace camimu {

std::string report_data_json(const CalibrationResult& r, const HtmlReportOptions& o, const PlotPlan& plan);

}  // namespace camimu
