// What one batch job produced: status, exit code and the summary fields, filled from the result
// of a run or read back from a previous run's calibration.yaml (--resume).
#pragma once
#include <Eigen/Core>
#include <optional>
#include <string>
#include <yaml-cpp/yaml.h>

#include "camimu/analysis/calibration_result.hpp"
#include "camimu/pipeline/gates.hpp"

namespace camimu {

// A job's outcome: ok; untrustworthy (exit 3, nothing written); gate-failed (exit 4); error
// (input, usage or internal); skipped (--resume: results of the same inputs and options exist).
enum class JobStatus { ok, untrustworthy, gate_failed, error, skipped_resume };
// As written in the summaries and job.yaml: ok | untrustworthy | gate-failed | error | skipped (resume)
const char* job_status_name(JobStatus s);

// What one job produced, for the summary table.
struct BatchJobOutcome {
  std::string name;
  JobStatus status = JobStatus::ok;
  int exit_code = 0;    // the exit code `camimu calibrate` would have returned for this job
  std::string message;  // gate failures, error text, ...
  double wall_time_s = 0;
  bool has_result = false;                                        // the fields below are filled
  std::optional<double> rotation_error_deg, translation_error_m;  // vs expect.T_imu_cam
  // (clock_offset_s + time_offset_s) - expect.time_offset_s, signed, when that is expected
  std::optional<double> time_offset_error_s;
  double clock_offset_s = 0;
  Eigen::Vector4d q_imu_cam_xyzw = Eigen::Vector4d(0, 0, 0, 1);
  std::optional<Eigen::Vector3d> p_imu_cam_m;
  double time_offset_s = 0;
  std::optional<double> sigma_rotation_max_deg, sigma_translation_max_m, sigma_time_offset_s;
  std::optional<double> rotation_residual_rms_after_deg, position_residual_rms_after_m;
};

// The summary fields (has_result and below) from a calibration result; the errors vs
// gates.expect_T_imu_cam and gates.expect_time_offset_s when given.
void fill_from_result(BatchJobOutcome& o, const CalibrationResult& r, const QualityGates& g);
// The same from a previous calibration.yaml. Throws InputError when it holds no q_imu_cam_xyzw.
void fill_from_calibration_yaml(BatchJobOutcome& o, const YAML::Node& cal, const QualityGates& g);

}  // namespace camimu
