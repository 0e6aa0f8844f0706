// The observability analysis's settings (docs/observability.md), owned by the analysis and
// filled by the pipeline's config (observability.* keys).
#pragma once
#include <optional>

namespace camimu {

// 1-sigma of the prior a held (unobservable) direction stands at, propagated into the sigmas of
// the parameters that depend on it (docs/observability.md). Unset: the defaults of
// analysis/held_prior.hpp (which depend on whether an initial value was configured).
struct HeldPriorSigmas {
  std::optional<double> translation_m, time_offset_s, accel_bias_mps2, rotation_deg, gyro_bias_radps;
};

struct ObservabilityThresholds {
  double weak = 1e-2;          // normalised score below this: weak
  double unobservable = 1e-4;  // below this: unobservable
  // Single-axis symmetry (analysis/single_axis.hpp): both excitations below this many times their
  // noise mark the rotation, gravity and lever arm about the axis unobservable.
  double single_axis_snr = 3.0;
  HeldPriorSigmas held_prior_sigma;
};

}  // namespace camimu
