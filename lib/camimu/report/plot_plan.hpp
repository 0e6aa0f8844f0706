// Which plots report.html draws for a result: the page's sections show a plot or a "no data"
// note by it, the data JSON carries only those series, and the check marker expects count() plots.
#pragma once
#include "camimu/analysis/calibration_result.hpp"

namespace camimu {

struct PlotPlan {
  bool rates = false, corr = false, rot = false, step2 = false, excitation = false;
  bool windows = false;         // the time offset over windows along the recording
  bool specific_force = false;  // trajectory vs accelerometer specific force, per IMU axis
  int count() const {
    return (rates ? 5 : 0) + (corr ? 1 : 0) + (rot ? 2 : 0) + (step2 ? 2 : 0) + (excitation ? 1 : 0) +
           (windows ? 1 : 0) + (specific_force ? 3 : 0);
  }
};

PlotPlan plot_plan(const CalibrationResult& r);

}  // namespace camimu
