// How badly the camera and gyro rotations disagree at a candidate time shift, before any
// extrinsic is known: the score that settles between distinct correlation peaks of the coarse
// alignment (sync/time_alignment.hpp), where the rate norms alone can be ambiguous.
//
// Windows of consecutive poses k -> m, each spanning at least window_s (and one pose step), give
//   phi_cam = Log(R_world_cam_k^T R_world_cam_m)            (camera frame)
//   phi_imu = C(t_m + d) - C(t_k + d)                         (IMU frame)
// with C the trapezoid integral of the raw gyro and t + d the IMU instant of camera stamp t. For
// windows short against the motion the gyro's vector integral equals the rotation vector to second
// order, and phi_imu = R_imu_cam phi_cam + noise + bias * window. The best R (Kabsch / Wahba: SVD
// of H = sum phi_cam phi_imu^T) leaves
//   misfit = sqrt( sum |phi_imu - R phi_cam|^2 / (1/2 sum (|phi_imu|^2 + |phi_cam|^2)) ),
// near 0 at the true shift and near 1 or above at a wrong one (unrelated rotations). Windows not
// inside the IMU span at d are skipped; NaN when fewer than 10 remain.
#pragma once
#include <Eigen/Core>
#include <vector>

#include "camimu/core/types.hpp"

namespace camimu {

// C(t) at every IMU sample (trapezoid): t_s since the epoch of the stamps, so any shift applies.
struct GyroIntegral {
  std::vector<double> t_s;  // seconds since the first IMU sample
  double t0_s = 0.0;        // the first IMU stamp, seconds
  std::vector<Eigen::Vector3d> c;
};

GyroIntegral integrate_gyro_vector(const std::vector<ImuSample>& imu);

// total_shift_s: t_imu = t_cam + total_shift_s on the files' own stamps.
double rotation_misfit(const GyroIntegral& gyro, const std::vector<StampedPose>& poses, double total_shift_s,
                       double window_s);

}  // namespace camimu
