#include "camimu/pipeline/batch.hpp"

#include <algorithm>
#include <atomic>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>

#include "camimu/core/errors.hpp"
#include "camimu/core/exit_code.hpp"
#include "camimu/core/yaml_read.hpp"
#include "camimu/core/log.hpp"
#include "camimu/core/sha256.hpp"
#include "camimu/core/units.hpp"
#include "camimu/pipeline/calibrate.hpp"
#include "camimu/pipeline/gates.hpp"
#include "camimu/pipeline/run_job.hpp"
#include "camimu/report/output_dir.hpp"
#include "camimu/report/write_results.hpp"

namespace fs = std::filesystem;

namespace camimu {
namespace {

using yaml_read::line_of;

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

bool safe_name(const std::string& s) {
  if (s.empty() || s == "." || s == "..") return false;
  for (char c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '-')) return false;
  return true;
}

// `imu: path` / `trajectory: path` -> `{path: path}`, in place (the key keeps its line).
void expand_shorthand(YAML::Node& map) {
  for (const char* key : {"imu", "trajectory"}) {
    const YAML::Node v = static_cast<const YAML::Node&>(map)[key];  // const lookup adds no key
    if (v && v.IsScalar()) {
      YAML::Node m(YAML::NodeType::Map);
      m["path"] = v.Scalar();
      map[key] = m;
    }
  }
}

// Maps merge key by key (recursively); anything else in `over` replaces `base`. Never mutates inputs.
YAML::Node merge(const YAML::Node& base, const YAML::Node& over) {
  if (!over || over.IsNull()) return base;
  if (!base || !base.IsMap() || !over.IsMap()) return over;
  std::vector<std::pair<std::string, YAML::Node>> entries;
  auto find = [&](const std::string& k) -> YAML::Node* {
    for (auto& e : entries)
      if (e.first == k) return &e.second;
    return nullptr;
  };
  for (auto it = base.begin(); it != base.end(); ++it) entries.emplace_back(it->first.as<std::string>(), it->second);
  for (auto it = over.begin(); it != over.end(); ++it) {
    const std::string k = it->first.as<std::string>();
    if (YAML::Node* existing = find(k)) existing->reset(merge(*existing, it->second));  // rebind, never assign (assignment writes through to `base`)
    else entries.emplace_back(k, it->second);
  }
  YAML::Node out(YAML::NodeType::Map);
  for (const auto& [k, v] : entries) out[k] = v;
  return out;
}

void emit_canonical(YAML::Emitter& e, const YAML::Node& n) {
  if (!n || n.IsNull()) {
    e << YAML::Null;
  } else if (n.IsScalar()) {
    e << n.Scalar();
  } else if (n.IsSequence()) {
    bool flat = true;
    for (const auto& c : n) flat = flat && (c.IsScalar() || c.IsNull());
    if (flat) e << YAML::Flow;
    e << YAML::BeginSeq;
    for (const auto& c : n) emit_canonical(e, c);
    e << YAML::EndSeq;
  } else {
    std::map<std::string, YAML::Node> sorted;
    for (auto it = n.begin(); it != n.end(); ++it) sorted[it->first.as<std::string>()] = it->second;
    e << YAML::BeginMap;
    for (const auto& [k, v] : sorted) {
      e << YAML::Key << k << YAML::Value;
      emit_canonical(e, v);
    }
    e << YAML::EndMap;
  }
}

std::optional<double> max_coeff(const std::optional<Eigen::Vector3d>& v) {
  if (!v) return std::nullopt;
  return v->maxCoeff();
}

void fill_expectation_errors(BatchJobOutcome& o, const QualityGates& g) {
  if (!g.expect_T_imu_cam) return;
  const Eigen::Quaterniond q(o.q_imu_cam_xyzw[3], o.q_imu_cam_xyzw[0], o.q_imu_cam_xyzw[1], o.q_imu_cam_xyzw[2]);
  const Eigen::Matrix3d R_exp = g.expect_T_imu_cam->topLeftCorner<3, 3>();
  const Eigen::Matrix3d R_err = R_exp.transpose() * q.normalized().toRotationMatrix();
  o.rotation_error_deg = Eigen::AngleAxisd(R_err).angle() * 180.0 / kPi;
  if (o.p_imu_cam_m) o.translation_error_m = (*o.p_imu_cam_m - g.expect_T_imu_cam->topRightCorner<3, 1>()).norm();
}

void fill_from_result(BatchJobOutcome& o, const CalibrationResult& r, const QualityGates& g) {
  o.has_result = true;
  const Eigen::Quaterniond q = r.q_imu_cam.normalized();
  o.q_imu_cam_xyzw = Eigen::Vector4d(q.x(), q.y(), q.z(), q.w());
  o.p_imu_cam_m = r.p_imu_cam_m;
  o.time_offset_s = r.time_offset_s;
  o.sigma_rotation_max_deg = max_coeff(r.sigma.rotation_deg);
  o.sigma_translation_max_m = max_coeff(r.sigma.translation_m);
  o.sigma_time_offset_s = r.sigma.time_offset_s;
  o.rotation_residual_rms_after_deg = r.rotation_residuals.after.rms;
  if (r.position_residuals) o.position_residual_rms_after_m = r.position_residuals->after.rms;
  fill_expectation_errors(o, g);
}

std::optional<double> yaml_num(const YAML::Node& n) {
  if (!n || n.IsNull() || !n.IsScalar()) return std::nullopt;
  return n.as<double>();
}
std::optional<Eigen::Vector3d> yaml_vec3(const YAML::Node& n) {
  if (!n || !n.IsSequence() || n.size() != 3) return std::nullopt;
  return Eigen::Vector3d(n[0].as<double>(), n[1].as<double>(), n[2].as<double>());
}

// Reads the summary fields back from a previous calibration.yaml.
void fill_from_calibration_yaml(BatchJobOutcome& o, const YAML::Node& cal, const QualityGates& g) {
  const YAML::Node q = cal["q_imu_cam_xyzw"];
  if (!q || !q.IsSequence() || q.size() != 4) throw InputError("calibration.yaml: no q_imu_cam_xyzw");
  o.has_result = true;
  o.q_imu_cam_xyzw = Eigen::Vector4d(q[0].as<double>(), q[1].as<double>(), q[2].as<double>(), q[3].as<double>());
  o.p_imu_cam_m = yaml_vec3(cal["p_imu_cam_m"]);
  o.time_offset_s = yaml_num(cal["time_offset_s"]).value_or(0.0);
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

std::string job_dir(const std::string& output_dir, const std::string& name) {
  return (fs::path(output_dir) / name).string();
}

std::string job_yaml(const BatchJob& job, const BatchJobOutcome& o) {
  YAML::Emitter e;
  e.SetDoublePrecision(6);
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
    << YAML::Key << "trajectory" << YAML::Value
    << fs::absolute(job.config.trajectory_path).lexically_normal().string() << YAML::EndMap;
  e << YAML::Key << "result" << YAML::Value << YAML::BeginMap << YAML::Key << "status" << YAML::Value << o.status
    << YAML::Key << "exit_code" << YAML::Value << o.exit_code << YAML::Key << "message" << YAML::Value << o.message
    << YAML::Key << "wall_time_s" << YAML::Value << o.wall_time_s << YAML::EndMap;
  e << YAML::Key << "options" << YAML::Value;
  emit_canonical(e, job.options);
  e << YAML::EndMap;
  return std::string(e.c_str()) + "\n";
}

std::string join(const std::vector<std::string>& v, const std::string& sep) {
  std::string s;
  for (size_t i = 0; i < v.size(); ++i) s += (i ? sep : "") + v[i];
  return s;
}

}  // namespace

std::string canonical_yaml(const YAML::Node& node) {
  YAML::Emitter e;
  emit_canonical(e, node);
  return std::string(e.c_str()) + "\n";
}

BatchManifest parse_batch_manifest(const std::string& text, const std::string& src, const std::string& base_dir,
                                   const BatchGateOverrides& cli) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw InputError(src, static_cast<size_t>(e.mark.line + 1), "", "invalid YAML: " + e.msg);
  }
  if (!root || !root.IsMap()) throw InputError(src, line_of(root), "", "a batch manifest is a map with 'jobs:' (and optional 'defaults:')");
  yaml_read::check_keys(root, src, "", {"defaults", "jobs"});
  const YAML::Node given_defaults = static_cast<const YAML::Node&>(root)["defaults"];
  const bool has_defaults = given_defaults && !given_defaults.IsNull();
  YAML::Node defaults = has_defaults ? given_defaults : YAML::Node(YAML::NodeType::Map);
  if (has_defaults) {
    if (!defaults.IsMap()) throw InputError(src, line_of(defaults), "defaults", "expected a map of calibrate options");
    const YAML::Node dname = given_defaults["name"];
    if (dname) throw InputError(src, line_of(dname), "defaults.name", "a name belongs to a job, not to the defaults");
    expand_shorthand(defaults);
    CalibrateConfig scratch;
    apply_config_yaml(defaults, src, base_dir, scratch);  // errors with the defaults' own lines
  }
  const YAML::Node jobs = static_cast<const YAML::Node&>(root)["jobs"];
  if (!jobs || !jobs.IsSequence()) throw InputError(src, jobs ? line_of(jobs) : 0, "jobs", "expected a list of jobs");

  YAML::Node cli_gates(YAML::NodeType::Map);
  if (cli.max_rotation_residual_deg) cli_gates["gates"]["max_rotation_residual_deg"] = *cli.max_rotation_residual_deg;
  if (cli.max_sigma_rotation_deg) cli_gates["gates"]["max_sigma_rotation_deg"] = *cli.max_sigma_rotation_deg;
  if (cli.max_sigma_time_offset_s) cli_gates["gates"]["max_sigma_time_offset_s"] = *cli.max_sigma_time_offset_s;
  if (cli.max_sigma_translation_m) cli_gates["gates"]["max_sigma_translation_m"] = *cli.max_sigma_translation_m;

  BatchManifest m;
  m.path = src;
  std::map<std::string, size_t> seen;  // lower-cased name -> line (case-insensitive file systems)
  for (size_t i = 0; i < jobs.size(); ++i) {
    YAML::Node j = jobs[i];
    const std::string where = "jobs[" + std::to_string(i) + "]";
    if (!j.IsMap()) throw InputError(src, line_of(j), where, "expected a map with name, imu, trajectory");
    BatchJob job;
    job.index = i;
    job.line = line_of(j);
    const YAML::Node name = static_cast<const YAML::Node&>(j)["name"];
    if (!name || !name.IsScalar() || name.Scalar().empty())
      throw InputError(src, job.line, where + ".name", "every job needs a name (its output folder)");
    job.name = name.Scalar();
    if (!safe_name(job.name))
      throw InputError(src, line_of(name), where + ".name",
                       "'" + job.name + "' is not a safe folder name (use letters, digits, '.', '_', '-')");
    if (lower(job.name).rfind("summary.", 0) == 0)
      throw InputError(src, line_of(name), where + ".name", "'" + job.name + "' would collide with the summary files");
    const auto [it, fresh] = seen.emplace(lower(job.name), line_of(name));
    if (!fresh)
      throw InputError(src, line_of(name), where + ".name",
                       "duplicate job name '" + job.name + "' (first used at line " + std::to_string(it->second) + ")");
    expand_shorthand(j);
    {
      CalibrateConfig scratch;
      apply_config_yaml(j, src, base_dir, scratch);  // unknown keys / bad values with this job's lines
    }
    job.options = merge(merge(defaults, j), cli_gates);
    job.config.source = src;
    job.config.solver.num_threads = 1;  // jobs run in parallel; solver.threads may still override
    apply_config_yaml(job.options, src, base_dir, job.config);
    if (job.config.imu_path.empty() && (job.config.gyro_path.empty() || job.config.accel_path.empty()))
      throw InputError(src, job.line, where + ".imu", "job '" + job.name + "' has no imu path (here or in defaults)");
    if (job.config.trajectory_path.empty())
      throw InputError(src, job.line, where + ".trajectory",
                       "job '" + job.name + "' has no trajectory path (here or in defaults)");
    try {
      check_export_formats(job.config.exports);
    } catch (const UsageError& e) {
      throw InputError(src, job.line, where + ".outputs.export", e.what());
    }
    job.fingerprint = sha256_hex(canonical_yaml(job.options));
    m.jobs.push_back(std::move(job));
  }
  return m;
}

BatchManifest load_batch_manifest(const std::string& path, const BatchGateOverrides& gates) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "", "cannot read the batch manifest");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_batch_manifest(ss.str(), path, fs::path(path).parent_path().string(), gates);
}

Shard parse_shard(const std::string& text) {
  const auto bad = [&]() {
    return UsageError("--shard '" + text + "': expected K/N with 1 <= K <= N, e.g. 2/4 (K = SLURM_ARRAY_TASK_ID)");
  };
  const size_t slash = text.find('/');
  if (slash == std::string::npos || slash == 0 || slash + 1 >= text.size()) throw bad();
  const std::string a = text.substr(0, slash), b = text.substr(slash + 1);
  for (const std::string* s : {&a, &b})
    for (char c : *s)
      if (!std::isdigit(static_cast<unsigned char>(c))) throw bad();
  if (a.size() > 9 || b.size() > 9) throw bad();
  Shard s;
  s.k = std::stoul(a);
  s.n = std::stoul(b);
  s.given = true;
  if (s.n < 1 || s.k < 1 || s.k > s.n) throw bad();
  return s;
}

bool in_shard(size_t job_index, const Shard& shard) { return job_index % shard.n + 1 == shard.k; }

std::vector<size_t> shard_job_indices(size_t job_count, const Shard& shard) {
  std::vector<size_t> out;
  for (size_t i = 0; i < job_count; ++i)
    if (in_shard(i, shard)) out.push_back(i);
  return out;
}

int combined_exit_code(const std::vector<BatchJobOutcome>& outcomes) {
  int code = 0;
  for (const auto& o : outcomes) code = std::max(code, o.exit_code);
  return code;
}

BatchJobOutcome run_batch_job(const BatchJob& job, const std::string& output_dir) {
  BatchJobOutcome o;
  o.name = job.name;
  const auto t0 = std::chrono::steady_clock::now();
  const std::string dir = job_dir(output_dir, job.name);
  try {
    CalibrateConfig config = job.config;
    config.output_dir = dir;
    validate_calibrate_config(config);
    // A stale record must never vouch for results this run is about to replace.
    std::error_code ec;
    fs::remove(fs::path(dir) / "job.yaml", ec);
    log::info("[" + job.name + "] calibrating");
    // Batch outputs carry no wall-clock times unless the manifest asks (outputs.timings: true), so
    // two runs over the same inputs write byte-identical files.
    const JobOutcome job_outcome = run_job(config, output_request(config, dir, false));
    const CalibrationResult& r = job_outcome.result;
    for (const auto& w : r.warnings) log::warn("[" + job.name + "] " + w);
    fill_from_result(o, r, config.gates);
    o.status = job_outcome.status;
    o.exit_code = job_outcome.exit_code;
    if (job_outcome.exit_code == kExitUntrustworthy) {
      o.message = "calibration not trustworthy: status " + r.status;
      if (!r.observability.advice.empty()) o.message += "; " + join(r.observability.advice, "; ");
    } else {
      o.message = join(job_outcome.gate_failures, "; ");
    }
    o.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    fs::create_directories(dir, ec);  // an untrustworthy job wrote no results, but keeps its record
    write_file_atomic((fs::path(dir) / "job.yaml").string(), job_yaml(job, o));
  } catch (const InputError& e) {
    o.status = "error", o.exit_code = kExitInput, o.message = e.what();
  } catch (const UsageError& e) {
    o.status = "error", o.exit_code = kExitInput, o.message = e.what();
  } catch (const CalibrationError& e) {
    o.status = "error", o.exit_code = kExitUntrustworthy, o.message = std::string("calibration not trustworthy: ") + e.what();
  } catch (const std::exception& e) {
    o.status = "error", o.exit_code = kExitInternal, o.message = std::string("internal error: ") + e.what();
  } catch (...) {
    o.status = "error", o.exit_code = kExitInternal, o.message = "internal error: unknown exception";
  }
  o.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (o.exit_code != 0) log::error("[" + job.name + "] " + o.status + " (exit " + std::to_string(o.exit_code) + "): " + o.message);
  return o;
}

std::optional<BatchJobOutcome> resume_outcome(const BatchJob& job, const std::string& output_dir) {
  const fs::path dir = job_dir(output_dir, job.name);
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
    o.status = "skipped (resume)";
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

BatchResult run_batch(const BatchManifest& manifest, const BatchOptions& options) {
  if (options.output_dir.empty()) throw UsageError("batch: an output directory is required (--output-dir)");
  const auto t0 = std::chrono::steady_clock::now();
  std::error_code ec;
  fs::create_directories(options.output_dir, ec);
  if (ec || !fs::is_directory(options.output_dir))
    throw InputError(options.output_dir, 0, "", "cannot create the output directory: " + ec.message());

  const std::vector<size_t> indices = shard_job_indices(manifest.jobs.size(), options.shard);
  BatchResult result;
  result.outcomes.resize(indices.size());
  std::atomic<size_t> next{0};
  std::mutex done_mutex;
  size_t done = 0;

  auto worker = [&]() {
    for (size_t i = next++; i < indices.size(); i = next++) {
      const BatchJob& job = manifest.jobs[indices[i]];
      BatchJobOutcome o;
      try {
        const auto tj = std::chrono::steady_clock::now();
        std::optional<BatchJobOutcome> skipped;
        if (options.resume) skipped = resume_outcome(job, options.output_dir);
        if (skipped) {
          o = *skipped;
          o.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - tj).count();
          log::info("[" + job.name + "] skipped (resume): results of the same inputs and options exist");
        } else {
          o = run_batch_job(job, options.output_dir);
        }
      } catch (const std::exception& e) {  // never lose a worker (run_batch_job does not throw)
        o.name = job.name, o.status = "error", o.exit_code = kExitInternal, o.message = std::string("internal error: ") + e.what();
      }
      std::lock_guard<std::mutex> lock(done_mutex);
      result.outcomes[i] = o;
      ++done;
      if (options.on_job_done) {
        try {
          options.on_job_done(done, indices.size(), o);
        } catch (...) {
        }
      }
    }
  };
  const size_t n_threads = std::max<size_t>(1, std::min(options.threads, indices.size()));
  if (n_threads == 1) {
    worker();
  } else {
    std::vector<std::thread> pool;
    for (size_t t = 0; t < n_threads; ++t) pool.emplace_back(worker);
    for (auto& t : pool) t.join();
  }

  result.exit_code = combined_exit_code(result.outcomes);
  const std::string base = (fs::path(options.output_dir) / batch_summary_basename(options.shard)).string();
  result.summary_csv_path = base + ".csv";
  result.summary_md_path = base + ".md";
  write_file_atomic(result.summary_csv_path, batch_summary_csv(result.outcomes));
  write_file_atomic(result.summary_md_path, batch_summary_markdown(result.outcomes));
  result.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

// ---- summary tables ----
namespace {

const std::vector<std::string>& summary_columns() {
  static const std::vector<std::string> cols = {
      "name", "status", "exit_code", "rotation_error_deg", "translation_error_m", "q_imu_cam_xyzw", "p_imu_cam_m",
      "time_offset_s", "sigma_rotation_max_deg", "sigma_translation_max_m", "sigma_time_offset_s",
      "rotation_residual_rms_after_deg", "position_residual_rms_after_m", "wall_time_s", "message"};
  return cols;
}

std::string num(std::optional<double> v, int precision) {
  if (!v || !std::isfinite(*v)) return "";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", precision, *v);
  return buf;
}

std::vector<std::string> row_fields(const BatchJobOutcome& o, int precision) {
  std::string q, p;
  if (o.has_result) {
    for (int k = 0; k < 4; ++k) q += (k ? " " : "") + num(o.q_imu_cam_xyzw[k], precision);
    if (o.p_imu_cam_m)
      for (int k = 0; k < 3; ++k) p += (k ? " " : "") + num((*o.p_imu_cam_m)[k], precision);
  }
  auto r = [&](std::optional<double> v) { return o.has_result ? num(v, precision) : std::string(); };
  char wall[32];
  std::snprintf(wall, sizeof wall, "%.2f", o.wall_time_s);
  return {o.name,
          o.status,
          std::to_string(o.exit_code),
          r(o.rotation_error_deg),
          r(o.translation_error_m),
          q,
          p,
          r(o.time_offset_s),
          r(o.sigma_rotation_max_deg),
          r(o.sigma_translation_max_m),
          r(o.sigma_time_offset_s),
          r(o.rotation_residual_rms_after_deg),
          r(o.position_residual_rms_after_m),
          wall,
          o.message};
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::string md_field(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '|') out += "\\|";
    else if (c == '\n' || c == '\r') out += ' ';
    else out += c;
  }
  return out;
}

}  // namespace

std::string batch_summary_csv(const std::vector<BatchJobOutcome>& outcomes) {
  std::string s;
  const auto& cols = summary_columns();
  for (size_t i = 0; i < cols.size(); ++i) s += (i ? "," : "") + cols[i];
  s += "\n";
  for (const auto& o : outcomes) {
    const auto f = row_fields(o, 10);
    for (size_t i = 0; i < f.size(); ++i) s += (i ? "," : "") + csv_field(f[i]);
    s += "\n";
  }
  return s;
}

std::string batch_summary_markdown(const std::vector<BatchJobOutcome>& outcomes) {
  std::string s;
  const auto& cols = summary_columns();
  s += "|";
  for (const auto& c : cols) s += " " + c + " |";
  s += "\n|";
  for (size_t i = 0; i < cols.size(); ++i) s += i == 2 || (i >= 3 && i + 1 < cols.size()) ? "---:|" : "---|";
  s += "\n";
  for (const auto& o : outcomes) {
    s += "|";
    for (const auto& f : row_fields(o, 5)) s += " " + md_field(f) + " |";
    s += "\n";
  }
  size_t ok = 0, skipped = 0;
  for (const auto& o : outcomes) {
    ok += o.exit_code == kExitOk;
    skipped += o.status == "skipped (resume)";
  }
  s += "\n" + std::to_string(outcomes.size()) + " jobs: " + std::to_string(ok) + " exit 0, " +
       std::to_string(outcomes.size() - ok) + " failed, " + std::to_string(skipped) +
       " skipped (resume). Combined exit code " + std::to_string(combined_exit_code(outcomes)) +
       " (the highest job exit code; 0 when all are 0).\n";
  return s;
}

std::string batch_summary_basename(const Shard& shard) {
  if (!shard.given) return "summary";
  return "summary.shard-" + std::to_string(shard.k) + "-of-" + std::to_string(shard.n);
}

}  // namespace camimu
