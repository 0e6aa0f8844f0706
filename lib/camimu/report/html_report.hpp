// report.html: one self-contained page (uPlot inlined, data as embedded JSON, no network) that
// shows a calibration run: header tables (result, sigmas, residual statistics, inputs, solver,
// warnings) and plots (angular-rate norms before/after alignment, time-offset correlation curve,
// per-axis gyro vs camera rate, rotation residuals over time and their histogram, step-2
// position/velocity residuals, observability/excitation). See docs/report.md.
#pragma once
#include <cstddef>
#include <string>
#include <vector>

#include "camimu/analysis/calibration_result.hpp"

namespace camimu {

struct HtmlReportOptions {
  // Series longer than 2 * max_buckets points are decimated to min/max per time bucket
  // (2 points per bucket), so the page stays small for long sequences.
  size_t max_buckets = 2000;
  size_t max_outlier_markers = 5000;  // outliers beyond this count are not marked individually
};

std::string report_html(const CalibrationResult& r, const HtmlReportOptions& options = {});

// Min/max decimation used by the report, exposed for tests. `x` must be non-decreasing; every
// series has x.size() values (NaN = missing). When x.size() <= 2 * buckets the input is returned
// unchanged; otherwise the x range is cut into `buckets` equal buckets, and each non-empty bucket
// becomes two points (its first and last x) that carry each series' minimum and maximum in the
// order they occur.
struct Decimated {
  std::vector<double> x;
  std::vector<std::vector<double>> series;
};
Decimated decimate_min_max(const std::vector<double>& x, const std::vector<std::vector<double>>& series,
                           size_t buckets);

}  // namespace camimu
