// The plots report.html draws (plot_plan.hpp).
#include "camimu/report/plot_plan.hpp"

namespace camimu {

PlotPlan plot_plan(const CalibrationResult& r) {
  PlotPlan p;
  p.rates = !r.rates.t_s.empty();
  p.corr = !r.alignment.curve_offsets_s.empty() &&
           r.alignment.curve_offsets_s.size() == r.alignment.curve_correlation.size();
  p.rot = !r.interval_residuals.empty();
  for (const auto& q : r.interval_residuals) p.step2 = p.step2 || q.has_translation;
  p.excitation = r.observability.analysed;
  p.windows = !r.alignment.windows.empty();
  p.specific_force = !r.specific_force.t_s.empty();
  return p;
}

}  // namespace camimu
