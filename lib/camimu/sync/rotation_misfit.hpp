// How badly the camera and gyro rotations disagree at a candidate time shift, before any
// extrinsic is known: the score that settles between distinct correlation peaks of the coarse
// alignment (sync/time_alignment.hpp), where the rate norms alone can be ambiguous.
//
// Windows of consecutive poses k -> m, each spanning at least window_s (and one pose step), give
//   phi_cam = Log(R_world_cam_k^T R_world_cam_m)               (camera frame)
//   phi_imu = Log(Gamma(t_k + d)^T Gamma(t_m + d))               (IMU frame)
// with Gamma the raw gyro integrated to an orientation (imu/gyro_orientation.hpp: midpoint rate
// per sample step, constant rate within it) and t + d the IMU instant of camera stamp t. At the true shift
// phi_imu = R_imu_cam phi_cam + bias * length + noise, for any window length (the bias term to
// first order). The best R (Kabsch / Wahba) and b, fitted in turn, leave
//   misfit = sqrt( sum |phi_imu - b l - R phi_cam|^2 / (1/2 sum (|phi_imu|^2 + |phi_cam|^2)) ),
// near 0 at the true shift and near 1 or above at a wrong one (unrelated rotations). Windows not
// inside the IMU span at d are skipped; NaN when fewer than 10 remain.
//
// The window: long enough that the camera's own rotation noise (sync/pose_noise.hpp, per axis,
// per pose) is small against the rotation it measures: doubled from min_window_s until the median
// |phi_cam| is at least 20 x sqrt(2) sigma (the noise of a difference of two poses, so the
// noise's share of the misfit is about 1/20 or less), at most 6 doublings and while at least 20
// windows remain.
#pragma once
#include <Eigen/Geometry>
#include <vector>

#include "camimu/core/types.hpp"
#include "camimu/imu/gyro_orientation.hpp"

namespace camimu {

// The window length for rotation_misfit (see above).
double misfit_window_s(const std::vector<StampedPose>& poses, double min_window_s, double rotation_noise_rad);

// total_shift_s: t_imu = t_cam + total_shift_s on the files' own stamps.
double rotation_misfit(const GyroOrientation& gyro, const std::vector<StampedPose>& poses, double total_shift_s,
                       double window_s);

}  // namespace camimu
