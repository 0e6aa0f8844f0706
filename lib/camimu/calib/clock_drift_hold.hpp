// Holding the clock drift at 0 after step 1 estimated it (time_offset.drift: auto, when the drift
// is not determined or not worth estimating; pipeline/calibrate.cpp decides).
//
// Step 1's cost near its solution x^ is F(x) ~ F^ + 1/2 (x - x^)^T H (x - x^) with H its
// information (calib/information.hpp). With the drift kappa held at 0 (Delta_kappa = -kappa^) the
// other parameters o minimise F at
//   Delta_o = H_oo^-1 H_o,kappa kappa^
// (the conditional mean), and their information is H_oo. Exact for the Gauss-Newton model; the
// drift is held only when it is within a few sigma of 0, where that model is the solve's own.
// The rotation moves as R_imu_cam <- R_imu_cam Exp(Delta_phi) (the right perturbation of the
// information's tangent).
#pragma once
#include "camimu/calib/step1.hpp"

namespace camimu {

// Applies the shift to s1.state, sets its clock_drift to 0 and removes "clock_drift_ppm" from its
// information, predicted information and correlation times. No-op when the drift was not estimated.
void hold_clock_drift_at_zero(Step1Result& s1);

// The marginal 1-sigma of one parameter (an information name: "clock_drift_ppm", "time_offset_s")
// from step 1's information and its correlation time; 0 when it was not estimated or lies along a
// singular direction.
double step1_sigma(const Step1Result& s1, const std::string& name);

}  // namespace camimu
