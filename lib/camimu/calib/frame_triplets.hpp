// Three-frame elimination rows (docs/math.md §4a) over windows of chained camera intervals: the
// linear step-2 initialisation and the step-2 interval choice both build on them.
//
// A window composes chained intervals (pose_j[k] == pose_i[k + 1]):
//   dp_13 = dp_12 + dv_12 dt_23 + dR_12 dp_23,  dv_13 = dv_12 + dR_12 dv_23,  dR_13 = dR_12 dR_23,
// the IMU rotations taken from the camera (R_i^T R_j with R = R_world_cam R_imu_cam^T), as step 1
// makes them agree. Two consecutive chained windows A = (1 -> 2), B = (2 -> 3) eliminate the
// velocities (b_a = 0):
//   lambda s + Phi p_imu_cam + beta g = gamma,
//   lambda = (P3 - P2) t12 - (P2 - P1) t23,   Phi = -((R3 - R2) t12 - (R2 - R1) t23),
//   beta = -1/2 t12 t23 (t12 + t23) I,        gamma = R2 dp_B t12 - R1 dp_A t23 + R1 dv_A t12 t23.
#pragma once
#include <vector>

#include <Eigen/Geometry>

#include "camimu/calib/translation_residual.hpp"

namespace camimu {

struct FrameTriplet {
  Eigen::Vector3d lambda, gamma;
  Eigen::Matrix3d Phi, beta;
  double t12 = 0, t23 = 0;
};

// Each interval's IMU rotations from the camera at its ends, R_i and R_j, and R_i^T R_j: formed
// once for several window lengths (the interval choice tries about ten).
struct CameraImuRotations {
  std::vector<Eigen::Matrix3d> R_i, R_j, R_ij;
};
CameraImuRotations camera_imu_rotations(const std::vector<TranslationInterval>& intervals,
                                        const Eigen::Quaterniond& q_imu_cam);

// Windows close once they last window_s (by time) or, when intervals_per_window > 0, once they
// hold that many intervals; triplets come from consecutive chained windows.
std::vector<FrameTriplet> frame_triplets(const std::vector<TranslationInterval>& intervals,
                                         const std::vector<size_t>& pose_i, const std::vector<size_t>& pose_j,
                                         const CameraImuRotations& rotations, double window_s,
                                         size_t intervals_per_window = 0);
std::vector<FrameTriplet> frame_triplets(const std::vector<TranslationInterval>& intervals,
                                         const std::vector<size_t>& pose_i, const std::vector<size_t>& pose_j,
                                         const Eigen::Quaterniond& q_imu_cam, double window_s,
                                         size_t intervals_per_window = 0);

}  // namespace camimu
