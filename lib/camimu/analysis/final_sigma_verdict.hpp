// The observability verdict on the final sigmas.
//
// analysis/observability.hpp judges each parameter dimension on the information matrix: weak
// beyond 10 resolutions of 1-sigma, unobservable beyond 100 (parameter_resolution: 1e-3 rad,
// 1 ms, 2 mm, 0.1 % of scale, ...). The printed sigmas are then widened for what the information
// matrix does not see (analysis/sigma_widening.hpp: the residuals' correlation time, the
// errors-in-variables bias, step 2's length check). A verdict made before that can call a
// parameter "weak, 1-sigma 2.3 %" whose printed sigma is 46 %, and the run `ok`.
//
// So the same rule is applied again to the final sigma of every estimated dimension (the one in
// calibration.yaml `sigma`): a dimension whose final 1-sigma exceeds 100 resolutions is
// unobservable (for the scale: 10 % of its own value, where metric lengths are off by tens of
// percent at 2-3 sigma), beyond 10 resolutions weak; a verdict is only ever made worse, never
// better. The note gives the final sigma, the information's and what widened it; an unobservable
// one gets an advice line and makes the run `degenerate` (exit 3 unless --allow-degenerate; the
// pipeline's later checks can still make it `failed`).
#pragma once
#include "camimu/analysis/calibration_result.hpp"

namespace camimu {

// `information` is r.sigma as the information matrix gave it (before the widening); r.sigma is
// the final one. Returns true when a dimension became unobservable.
bool judge_final_sigmas(const CalibrationResult::Sigma& information, CalibrationResult& r);

}  // namespace camimu
