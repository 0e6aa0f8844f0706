// The trajectory put on the IMU by a result: its poses as the IMU's (aligned-trajectory export)
// and the specific force they predict against the accelerometer (report.html), both from the
// result's numbers alone (docs/report.md, docs/formats.md).
//
// Time model (docs/design.md): a pose stamped t_cam on the trajectory's clock is at
//   t_imu = t_cam + clock_offset_s + time_offset_s + clock_drift_ppm 1e-6 (t_cam - time_reference_s).
// IMU pose: R_world_imu = R_world_cam R_imu_cam^T, p_world_imu = scale p_world_cam + R_world_cam p_cam_imu
// with p_cam_imu = -R_imu_cam^T p_imu_cam (metric; the lever arm is zero in a rotation-only run).
#pragma once
#include <vector>

#include "camimu/analysis/calibration_result.hpp"
#include "camimu/core/types.hpp"

namespace camimu {

// t_imu of a pose stamp (nanoseconds, the trajectory's clock) in seconds on the IMU clock.
double pose_time_on_imu_clock_s(const CalibrationResult& r, int64_t t_cam_ns);

// Every pose of `trajectory` as the IMU's pose (the file's order).
std::vector<AlignedPose> aligned_trajectory(const Trajectory& trajectory, const CalibrationResult& r);

// Fills r.specific_force when the result has a lever arm, gravity and an accelerometer bias (a
// full run), else leaves it empty. The glitch poses the run left out (alignment.rejected_pose_t_s)
// are left out here too. At pose k, with neighbours k - m and k + m (m poses making
// about the step-2 interval, at least 1) at IMU times t-, t0, t+ (h- = t0 - t-, h+ = t+ - t0):
//   a_k = 2 / (h- + h+) ((p+ - p0) / h+ - (p0 - p-) / h-)        (p = p_world_imu, metric)
// which is exactly the mean of the IMU's acceleration under the hat weight rising over [t-, t0]
// and falling over [t0, t+] (integral (h- + h+) / 2). The trajectory's specific force is
// R_world_imu(t0)^T (a_k - g_world); the accelerometer's is R_world_imu(t0)^T times the same hat
// mean of R_world_imu(t) a_true(t) over the IMU samples, a_true = diag(t_a) (a_measured - b_a)
// (result.hpp ImuIntrinsics), R_world_imu(t) slerped between the poses around t. Rows are
// taken every max(1, m / 2) poses, none where a side spans more than twice m pose steps (a gap).
void fill_specific_force(const ImuSeries& imu, const Trajectory& trajectory, CalibrationResult& r);

}  // namespace camimu
