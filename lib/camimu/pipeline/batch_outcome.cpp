// A batch job's summary fields (batch_outcome.hpp).
#include "camimu/pipeline/batch_outcome.hpp"

#include <Eigen/Geometry>

#include "camimu/core/errors.hpp"
#include "camimu/core/units.hpp"

namespace camimu {

const char* job_status_name(JobStatus s) {
  switch (s) {
    case JobStatus::ok: return "ok";
    case JobStatus::untrustworthy: return "untrustworthy";
    case JobStatus::gate_failed: return "gate-failed";
    case JobStatus::error: return "error";
    case JobStatus::skipped_resume: return "skipped (resume)";
  }
  return "unknown";
}

namespace {

std::optional<double> max_coeff(const std::optional<Eigen::Vector3d>& v) {
  if (!v) return std::nullopt;
  return v->maxCoeff();
}

void fill_expectation_errors(BatchJobOutcome& o, const QualityGates& g) {
  // The total offset, as the expect.time_offset_s gate compares it (pipeline/gates.cpp).
  if (g.expect_time_offset_s) o.time_offset_error_s = o.clock_offset_s + o.time_offset_s - *g.expect_time_offset_s;
  if (!g.expect_T_imu_cam) return;
  const Eigen::Quaterniond q(o.q_imu_cam_xyzw[3], o.q_imu_cam_xyzw[0], o.q_imu_cam_xyzw[1], o.q_imu_cam_xyzw[2]);
  const Eigen::Matrix3d R_exp = g.expect_T_imu_cam->topLeftCorner<3, 3>();
  const Eigen::Matrix3d R_err = R_exp.transpose() * q.normalized().toRotationMatrix();
  o.rotation_error_deg = Eigen::AngleAxisd(R_err).angle() * 180.0 / kPi;
  if (o.p_imu_cam_m) o.translation_error_m = (*o.p_imu_cam_m - g.expect_T_imu_cam->topRightCorner<3, 1>()).norm();
}

std::optional<double> yaml_num(const YAML::Node& n) {
  if (!n || n.IsNull() || !n.IsScalar()) return std::nullopt;
  return n.as<double>();
}
std::optional<Eigen::Vector3d> yaml_vec3(const YAML::Node& n) {
  if (!n || !n.IsSequence() || n.size() != 3) return std::nullopt;
  return Eigen::Vector3d(n[0].as<double>(), n[1].as<double>(), n[2].as<double>());
}

}  // namespace

void fill_from_result(BatchJobOutcome& o, const CalibrationResult& r, const QualityGates& g) {
  o.has_result = true;
  const Eigen::Quaterniond q = r.q_imu_cam.normalized();
  o.q_imu_cam_xyzw = Eigen::Vector4d(q.x(), q.y(), q.z(), q.w());
  o.p_imu_cam_m = r.p_imu_cam_m;
  o.time_offset_s = r.time_offset_s;
  o.clock_offset_s = r.clock_offset_s;
  o.sigma_rotation_max_deg = max_coeff(r.sigma.rotation_deg);
  o.sigma_translation_max_m = max_coeff(r.sigma.translation_m);
  o.sigma_time_offset_s = r.sigma.time_offset_s;
  o.rotation_residual_rms_after_deg = r.rotation_residuals.after.rms;
  if (r.position_residuals) o.position_residual_rms_after_m = r.position_residuals->after.rms;
  fill_expectation_errors(o, g);
}

// Reads the summary fields back from a previous calibration.yaml.
void fill_from_calibration_yaml(BatchJobOutcome& o, const YAML::Node& cal, const QualityGates& g) {
  const YAML::Node q = cal["q_imu_cam_xyzw"];
  if (!q || !q.IsSequence() || q.size() != 4) throw InputError("calibration.yaml: no q_imu_cam_xyzw");
  o.has_result = true;
  o.q_imu_cam_xyzw = Eigen::Vector4d(q[0].as<double>(), q[1].as<double>(), q[2].as<double>(), q[3].as<double>());
  o.p_imu_cam_m = yaml_vec3(cal["p_imu_cam_m"]);
  o.time_offset_s = yaml_num(cal["time_offset_s"]).value_or(0.0);
  o.clock_offset_s = yaml_num(cal["clock_offset_s"]).value_or(0.0);
  const YAML::Node s = cal["sigma"];
  if (s) {
    o.sigma_rotation_max_deg = max_coeff(yaml_vec3(s["rotation_deg"]));
    o.sigma_translation_max_m = max_coeff(yaml_vec3(s["translation_m"]));
    o.sigma_time_offset_s = yaml_num(s["time_offset_s"]);
  }
  const YAML::Node res = cal["residuals"];
  if (res && res["rotation_deg"] && res["rotation_deg"]["after"])
    o.rotation_residual_rms_after_deg = yaml_num(res["rotation_deg"]["after"]["rms"]);
  if (res && res["translation_m"] && res["translation_m"]["after"])
    o.position_residual_rms_after_m = yaml_num(res["translation_m"]["after"]["rms"]);
  fill_expectation_errors(o, g);
}

}  // namespace camimu
