// When gyro and camera disagree (analysis/rotation_agreement.hpp), which misreading of the inputs
// would make them agree? Each alternative reading is calibrated cheaply (closed-form rotation and
// linear gyro bias on the rotation intervals at the found offset) and judged by the same test.
// Readings tried: the quaternion's w read as x-first (and the reverse), the poses inverted
// (T_cam_world read as T_world_cam), gyro and accelerometer columns swapped, and the gyro in
// deg/s read as rad/s (or the reverse), which the norm ratio of the rotations already shows.
#pragma once
#include <string>
#include <vector>

#include "camimu/calib/solver_options.hpp"
#include "camimu/core/types.hpp"

namespace camimu {

// One sentence naming the reading the data looks like, or saying that none of them fits (the
// files may not belong together). `norm_ratio` is the as-read median |phi_imu| / |phi_cam|;
// each alternative is re-aligned over +-search_window_s (the alignment's window).
std::string diagnose_readings(const std::vector<ImuSample>& imu, const std::vector<StampedPose>& poses,
                              double time_offset_s, double norm_ratio, double pose_rotation_noise_rad,
                              const SolverOptions& options, double search_window_s);

}  // namespace camimu
