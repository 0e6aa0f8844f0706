// Self-consistency: the final rotation and offset against the gyro-only step-1 estimates. The
// step-1 estimate uses a subset of the data, so (Hausman) Var(step1 - final) = Var(step1) -
// Var(final) <= Var(step1): the step-1 uncertainty bounds the difference's. With H1 the step-1
// (predicted) information marginalised onto the rotation (resp. the offset), f its variance factor,
//   chi2_rot = d^T H1_rot d / f  (d = Log(R1^T R_final), 3 dof),  z_off^2 = d_off^2 H1_off / f,
// and above the 3-sigma equivalents (chi2_3 > 14.16, |z| > 3) is a conflict. Directions the gyro
// cannot see (the yaw of yaw-only motion) carry no step-1 information and so never conflict.
#pragma once

#include "camimu/analysis/observability.hpp"
#include "camimu/calib/step1.hpp"
#include "camimu/analysis/analysis_report.hpp"

namespace camimu {

constexpr double kGyroOnlyMaxRotationChi2 = 14.16;  // chi^2 with 3 dof at the 3-sigma probability
constexpr double kGyroOnlyMaxOffsetZ = 3.0;

// Fills `out` (the gyro-only values, their sigmas and the two statistics) and returns whether
// the final state agrees with step 1 (true when step 1 has no information to judge with).
bool check_against_gyro_only(const Step1Result& s1, const Step1State& final_state,
                             const ObservabilityThresholds& thresholds, GyroOnly& out);

}  // namespace camimu
