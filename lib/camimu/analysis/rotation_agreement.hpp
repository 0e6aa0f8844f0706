// Do the gyro and the camera describe the same rotation? The acceptance test of a calibration,
// judged against the trajectory's own noise instead of constants from one pose rate.
//
// Over a window of w consecutive camera intervals (poses i -> i + w), at the solution:
//   camera rotation  phi_c = |Log(C_w)|,        C_w = R_world_cam_i^T R_world_cam_{i+w}
//   residual         e     = |Log(dR_w^T R C_w R^T)|,  dR_w = prod_k dR_k Exp(J_k (b_g - b_lin))
// (R = R_imu_cam). Noise alone gives e ~ sqrt(3 (2 sigma_c^2 + sigma_g^2 T_w)) (sigma_c the pose
// rotation noise per axis estimated from the trajectory, sigma_g the gyro density, T_w the
// window's duration) whatever the window, while the camera rotation grows with the window. The
// window is the shortest of w = 1, 2, 3, 4, 6, 9, 13, ... whose median camera rotation is at
// least 20 noise floors (noise then accounts for at most 5 % of the rotation), stopping before
// the median rotation passes 90 deg or fewer than 10 windows remain. There, a calibration of the
// same motion leaves a residual of a few percent of the rotation (noise <= 5 %, plus the
// extrinsic, bias and offset errors: 0.2 deg of R_imu_cam is 0.35 %), while inputs that do not
// describe the same motion leave tens of percent: a w-first quaternion read as x-first, poses
// inverted, an IMU from another recording, gyro and accelerometer swapped, deg/s read as rad/s
// (the gyro rotation 57x the camera's). The test:
//   excess = (median e - noise floor) / median phi_c <= 0.15   (the limit measured on EuRoC,
//   TUM-VI, the phone, VIO and simulated data: correct inputs 0.3-6 %, the wrong readings above
//   30 %; see docs/acceptance.md).
// The norm ratio median(|phi_imu|) / median(phi_c) is reported as well: ~1 when the units agree,
// ~57 or ~1/57 for deg/s read as rad/s or the reverse.
#pragma once
#include <vector>

#include "camimu/calib/step1.hpp"
#include "camimu/analysis/analysis_report.hpp"
#include "camimu/core/types.hpp"

namespace camimu {

constexpr double kMaxRotationExcessRatio = 0.15;

// RotationAgreement (core/result.hpp) with `limit` = kMaxRotationExcessRatio; no diagnosis.

RotationAgreement rotation_agreement(const IntervalSet& intervals, const std::vector<StampedPose>& poses,
                                     const Step1State& state, double pose_rotation_noise_rad,
                                     double gyro_noise_density_radps_sqrthz);

}  // namespace camimu
