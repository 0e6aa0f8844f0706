#include "camimu/calib/predicted_intervals.hpp"

#include "camimu/lie/so3.hpp"

namespace camimu {

namespace {
Eigen::Matrix3d predicted_C0(const RotationInterval& m, const Step1State& x) {
  const Eigen::Matrix3d R_imu_cam = x.q_imu_cam.normalized().toRotationMatrix();
  const Eigen::Matrix3d A = m.dR * lie::exp(m.d_dR_d_bg * (x.gyro_bias_radps - m.gyro_bias_lin_radps));
  return R_imu_cam.transpose() * A * R_imu_cam;
}
}  // namespace

std::vector<RotationInterval> predicted_rotation_intervals(const IntervalSet& set, const Step1State& x) {
  const Eigen::Matrix3d R_imu_cam = x.q_imu_cam.normalized().toRotationMatrix();
  std::vector<RotationInterval> out = set.rotation;
  for (size_t k = 0; k < out.size(); ++k) {
    RotationInterval& m = out[k];
    const Eigen::Vector3d db = x.gyro_bias_radps - m.gyro_bias_lin_radps;
    m.R_cam_i_cam_j = predicted_C0(m, x);
    m.w_i_radps = R_imu_cam.transpose() * (m.omega_i_radps - db);
    m.w_j_radps = R_imu_cam.transpose() * (m.omega_j_radps - db);
    m.time_offset_lin_s = x.time_offset_s;
    m.clock_drift_lin_ppm = x.clock_drift_ppm;
  }
  return out;
}

std::vector<TranslationInterval> predicted_translation_intervals(const IntervalSet& set,
                                                                 const std::vector<TranslationInterval>& translation,
                                                                 const Step1State& x) {
  std::vector<TranslationInterval> out = translation;
  for (size_t k = 0; k < out.size() && k < set.rotation.size(); ++k)
    out[k].R_world_cam_j = out[k].R_world_cam_i * predicted_C0(set.rotation[k], x);
  return out;
}

}  // namespace camimu
