// Observability policy: what the information-matrix verdicts of analysis/observability.hpp become
// in the report. Overrides from the motion (time-offset excitation, single-axis symmetry), the
// held-prior notes and warnings of a held solve, the fixed / not-estimated parameters, and the
// advice per unobservable parameter group. Strings and verdicts only: no covariance math here
// except the held-prior propagation it delegates to analysis/held_prior.hpp.
#pragma once
#include <string>
#include <vector>

#include "camimu/analysis/observability.hpp"
#include "camimu/analysis/single_axis.hpp"

namespace camimu {

// Two significant digits, for notes, advice and debug lines.
std::string short_number(double v);

// The component of the camera-frame axis on a rotation tangent dimension (0 for other names).
double rotation_axis_component(const std::string& name, const Eigen::Vector3d& axis_cam);

// The time offset also needs angular acceleration above the gyro noise: excitation snr
// (time_offset_excitation_snr) below 3 makes time_offset_s unobservable, below 10 weak.
void mark_time_offset_excitation(double snr, ParameterVerdicts& pv);

// Single-axis rotation without acceleration across the axis (analysis/single_axis.hpp): R_imu_cam,
// gravity and the lever arm about the axis are not determined, whatever the local information
// says. Runs the check, reports it in r.observability and marks those dimensions unobservable.
SingleAxisCheck apply_single_axis_check(const std::vector<ImuSample>& imu, const std::vector<StampedPose>& poses,
                                        const Step1State& state, const SolverOptions& solver,
                                        const ObservabilityThresholds& thresholds, CalibrationResult& r,
                                        ParameterVerdicts& pv);

// Held solve (config.solver.hold set): the sigmas become the held-prior propagation of
// analysis/held_prior.hpp; a parameter that moves by at least its resolution per prior sigma of
// a held direction gets a note (and `weak` when its propagated sigma exceeds 10 resolutions), and
// one warning per held direction says what depends on it and how to fix it.
void apply_held_prior(const Information& data, const HoldSpec& spec, const HeldPriorSigmas& sigmas,
                      ParameterVerdicts& pv, CalibrationResult& r);

// The parameters that were not estimated: "fixed" (held at the configured value) or
// "not_estimated" (rotation-only run), appended to o.parameters.
void add_fixed_parameters(const SolverOptions& solver, bool estimate_full, ObservabilityReport& o);

// One advice line per parameter group with an unobservable dimension (the single-axis symmetry's
// own for rotation and gravity). True when any dimension is unobservable (status degenerate).
bool advise_unobservable(const ParameterVerdicts& pv, const SingleAxisCheck& axis, ObservabilityReport& o);

}  // namespace camimu
