// step2_info and step2_intrinsics (calib/step2.hpp): a solve's outputs as the result holds them.
#include "camimu/calib/step2.hpp"
#include "camimu/core/units.hpp"

namespace camimu {
namespace {

// Whether auto's accelerometer-scale decision is also a run warning: when it uses the common
// factor, or holds a scale the data dispute (a common factor the bias prior rejects; or one the
// motion does not determine while the accelerometer reads gravity off its size). A scale within
// 1 % of identity (a calibrated IMU), or an undetermined one while the accelerometer reads gravity
// at its size, is only in the note (calib/step2_intrinsics.cpp).
bool accel_scale_warns(AccelScaleReason why, bool gravity_reading_off) {
  switch (why) {
    case AccelScaleReason::common_factor:
    case AccelScaleReason::held_inseparable: return true;
    case AccelScaleReason::held_undetermined: return gravity_reading_off;
    case AccelScaleReason::not_decided:
    case AccelScaleReason::per_axis:
    case AccelScaleReason::held_calibrated: return false;
  }
  return false;
}

bool any(const std::array<bool, 3>& b) { return b[0] || b[1] || b[2]; }

}  // namespace

Step2Info step2_info(const Step2Result& s2) {
  Step2Info info;
  info.interval_s = s2.interval.length_s;
  info.poses_per_interval = s2.interval.poses_per_interval;
  info.configured = s2.interval.configured;
  info.linear_init_window_s = s2.linear_init_window_s;
  info.linear_init_gravity_norm_fixed = s2.linear_init_gravity_norm_fixed;
  info.pose_position_noise = s2.interval.pose_position_noise;
  info.pose_position_noise_attenuation = s2.interval.pose_position_noise_attenuation;
  info.pose_rotation_noise_deg = s2.pose_rotation_noise_rad * kRadToDeg;
  info.candidates = s2.interval.candidates;
  info.neighbours = s2.interval.neighbours;
  info.rotation_noise = s2.interval.rotation_noise;
  info.intervals = s2.intervals_step2;
  return info;
}

// The model written: none; scale (per axis, or one factor); scale-misalignment with the
// accelerometer's off-diagonal entries; scale when only the gyro matrix was estimated.
ImuIntrinsics step2_intrinsics(const Step2Result& s2) {
  ImuIntrinsics in;
  in.accel_scale_estimated = s2.accel_scale_estimated;
  in.accel_scale_correction = s2.state.accel_scale;
  in.note = s2.accel_scale_decision;
  in.note_warns = accel_scale_warns(s2.accel_scale_reason, s2.accel_gravity_reading_off);
  in.held_scale_sensitivity = s2.accel_scale_held_sensitivity;
  in.gyro_scale_held_sensitivity = s2.gyro_scale_held_sensitivity;
  in.accel_bias_prior_sigma_mps2 = s2.accel_bias_prior_sigma_mps2;
  in.accel_misalignment_estimated = s2.accel_misalignment_estimated;
  in.accel_misalignment = s2.state.accel_misalignment;
  in.gyro_matrix_estimated = s2.gyro_matrix_estimated;
  in.gyro_correction = s2.state.gyro_correction;
  in.model = !any(s2.accel_scale_estimated) ? "none"
             : s2.accel_scale_isotropic     ? "scale (one factor for all axes)"
                                            : "scale";
  if (any(s2.accel_misalignment_estimated)) in.model = "scale-misalignment";
  else if (in.any_gyro()) in.model = "scale";
  return in;
}

}  // namespace camimu
