// The batch job record and resume (batch_job_record.hpp).
#include "camimu/pipeline/batch_job_record.hpp"

#include <filesystem>

#include "camimu/core/log.hpp"
#include "camimu/core/sha256.hpp"
#include "camimu/pipeline/calibrate.hpp"

namespace fs = std::filesystem;

namespace camimu {

std::string batch_job_dir(const std::string& output_dir, const std::string& name) {
  return (fs::path(output_dir) / name).string();
}

std::string batch_job_record_yaml(const BatchJob& job, const BatchJobOutcome& o) {
  doc::Builder e;
  e << YAML::Comment(
      "camimu batch job record, written after this job's results. --resume skips the job while this\n"
      "fingerprint (sha256 of the canonical options below) and the input sha256 in calibration.yaml match.");
  e << YAML::BeginMap;
  e << YAML::Key << "name" << YAML::Value << job.name;
  e << YAML::Key << "fingerprint" << YAML::Value << job.fingerprint;
  e << YAML::Key << "manifest_index" << YAML::Value << job.index;
  e << YAML::Key << "inputs" << YAML::Value << YAML::BeginMap << YAML::Key << "imu" << YAML::Value
    << (job.config.gyro_path.empty() ? fs::absolute(job.config.imu_path).lexically_normal().string()
                                     : fs::absolute(job.config.gyro_path).lexically_normal().string() + " + " +
                                           fs::absolute(job.config.accel_path).lexically_normal().string())
    << YAML::Key << "trajectory" << YAML::Value << fs::absolute(job.config.trajectory_path).lexically_normal().string()
    << YAML::EndMap;
  e << YAML::Key << "result" << YAML::Value << YAML::BeginMap << YAML::Key << "status" << YAML::Value
    << job_status_name(o.status) << YAML::Key << "exit_code" << YAML::Value << o.exit_code << YAML::Key << "message"
    << YAML::Value << o.message << YAML::Key << "wall_time_s" << YAML::Value << o.wall_time_s << YAML::EndMap;
  e << YAML::Key << "options" << YAML::Value;
  emit_canonical_yaml(e, job.options);
  e << YAML::EndMap;
  return doc::to_yaml(e.root(), 6) + "\n";
}

std::optional<BatchJobOutcome> resume_outcome(const BatchJob& job, const std::string& output_dir) {
  const fs::path dir = batch_job_dir(output_dir, job.name);
  const fs::path cal_path = dir / "calibration.yaml", job_path = dir / "job.yaml";
  if (!fs::exists(cal_path) || !fs::exists(job_path)) return std::nullopt;
  try {
    const YAML::Node rec = YAML::LoadFile(job_path.string());
    if (!rec["fingerprint"] || rec["fingerprint"].as<std::string>() != job.fingerprint) {
      log::info("[" + job.name + "] options changed since the previous run: re-running");
      return std::nullopt;
    }
    const YAML::Node cal = YAML::LoadFile(cal_path.string());
    const YAML::Node in = cal["inputs"];
    if (!in || !in["imu"] || !in["trajectory"]) return std::nullopt;
    if (in["imu"]["sha256"].as<std::string>("") != imu_sha256(job.config) ||
        in["trajectory"]["sha256"].as<std::string>("") != sha256_file(job.config.trajectory_path)) {
      log::info("[" + job.name + "] input files changed since the previous run: re-running");
      return std::nullopt;
    }
    BatchJobOutcome o;
    o.name = job.name;
    fill_from_calibration_yaml(o, cal, job.config.gates);
    const YAML::Node res = rec["result"];
    o.exit_code = res && res["exit_code"] ? res["exit_code"].as<int>() : 0;
    o.status = JobStatus::skipped_resume;
    const std::string prev_status = res && res["status"] ? res["status"].as<std::string>() : "?";
    const std::string prev_msg = res && res["message"] ? res["message"].as<std::string>("") : "";
    o.message = "previous run: " + prev_status + (prev_msg.empty() ? "" : ": " + prev_msg);
    return o;
  } catch (const std::exception& e) {
    // Unreadable record or input (a missing input becomes this job's error when it runs).
    log::info("[" + job.name + "] cannot resume (" + e.what() + "): re-running");
    return std::nullopt;
  }
}

}  // namespace camimu
