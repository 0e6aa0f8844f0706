// Loading and validating a batch manifest (batch_manifest.hpp).
#include "camimu/pipeline/batch_manifest.hpp"

#include <cctype>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "camimu/core/errors.hpp"
#include "camimu/core/sha256.hpp"
#include "camimu/core/yaml_read.hpp"
#include "camimu/pipeline/gates.hpp"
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
    if (YAML::Node* existing = find(k))
      existing->reset(merge(*existing, it->second));  // rebind, never assign (assignment writes through to `base`)
    else entries.emplace_back(k, it->second);
  }
  YAML::Node out(YAML::NodeType::Map);
  for (const auto& [k, v] : entries) out[k] = v;
  return out;
}

}  // namespace

void emit_canonical_yaml(doc::Builder& e, const YAML::Node& n) {
  if (!n || n.IsNull()) {
    e << YAML::Null;
  } else if (n.IsScalar()) {
    e << doc::Plain{n.Scalar()};
  } else if (n.IsSequence()) {
    bool flat = true;
    for (const auto& c : n) flat = flat && (c.IsScalar() || c.IsNull());
    if (flat) e << YAML::Flow;
    e << YAML::BeginSeq;
    for (const auto& c : n) emit_canonical_yaml(e, c);
    e << YAML::EndSeq;
  } else {
    std::map<std::string, YAML::Node> sorted;
    for (auto it = n.begin(); it != n.end(); ++it) sorted[it->first.as<std::string>()] = it->second;
    e << YAML::BeginMap;
    for (const auto& [k, v] : sorted) {
      e << YAML::Key << k << YAML::Value;
      emit_canonical_yaml(e, v);
    }
    e << YAML::EndMap;
  }
}

std::string canonical_yaml(const YAML::Node& node) {
  doc::Builder b;
  emit_canonical_yaml(b, node);
  return doc::to_yaml(b.root(), 6) + "\n";  // scalars are as written: the precision is unused
}

BatchManifest parse_batch_manifest(const std::string& text, const std::string& src, const std::string& base_dir,
                                   const BatchGateOverrides& cli) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw InputError(src, static_cast<size_t>(e.mark.line + 1), "", "invalid YAML: " + e.msg);
  }
  if (!root || !root.IsMap())
    throw InputError(src, line_of(root), "", "a batch manifest is a map with 'jobs:' (and optional 'defaults:')");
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
  for (const GateOption& o : kGateOptions)
    if (cli.*o.limit) cli_gates["gates"][o.key] = *(cli.*o.limit);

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

}  // namespace camimu
