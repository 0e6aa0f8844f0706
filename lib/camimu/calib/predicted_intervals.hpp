// Interval data with the camera measurements replaced by what the IMU predicts at the solution,
// for the observability analysis. Measured camera rotations and finite-difference rates carry
// noise, and noise alone creates (spurious) information: a yaw-only recording then seems to fix
// the lever arm along the yaw axis, a constant-rate one the time offset. With the predicted data
//   R_cam_i_cam_j  = R_imu_cam^T A R_imu_cam,  A = dR Exp(J db)     (so the rotation residual is 0),
//   w_k = R_imu_cam^T omega_imu(t_k)                     (bias-corrected gyro at the window ends),
//   R_world_cam_j = R_world_cam_i R_cam_i_cam_j                     (step 2),
// the Jacobians keep exactly the structure the motion gives them, and null directions of the
// motion are null directions of the information matrix.
#pragma once
#include <vector>

#include "camimu/calib/rotation_residual.hpp"
#include "camimu/calib/step1.hpp"
#include "camimu/calib/translation_residual.hpp"

namespace camimu {

std::vector<RotationInterval> predicted_rotation_intervals(const IntervalSet& set, const Step1State& x);

// `translation` must be parallel to set.preintegrated (as made by make_translation_intervals).
std::vector<TranslationInterval> predicted_translation_intervals(const IntervalSet& set,
                                                                 const std::vector<TranslationInterval>& translation,
                                                                 const Step1State& x);

}  // namespace camimu
