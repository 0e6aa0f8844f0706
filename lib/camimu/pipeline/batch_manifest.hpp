// The batch manifest: its jobs, each with its effective calibrate options (defaults merged with
// the job and the command-line gates) and the fingerprint --resume compares.
//
// Manifest (YAML, docs/batch.md):
//   defaults: {...calibrate options...}        # optional, the schema of apply_config_yaml
//   jobs:
//     - name: run1                              # unique, [A-Za-z0-9._-]+
//       imu: ../data/imu0.csv                   # shorthand for {path: ...}, or the full imu map
//       trajectory: {path: traj.tum, format: tum}
//       ...per-job overrides of the defaults (maps merge key by key, lists and scalars replace)
// Relative paths resolve against the manifest's folder. Errors name manifest:line.
#pragma once
#include <yaml-cpp/yaml.h>

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "camimu/pipeline/config.hpp"
#include "camimu/report/document.hpp"

namespace camimu {

// Gate options given on the batch command line; they apply to (and override the gates of) every
// job. Only the numeric gates (pipeline/gates.hpp kGateOptions) are read.
using BatchGateOverrides = QualityGates;

struct BatchJob {
  std::string name;
  size_t index = 0;         // 0-based position in the manifest
  size_t line = 0;          // manifest line of the job entry
  CalibrateConfig config;   // effective options (output_dir not set)
  YAML::Node options;       // defaults merged with the job and the command-line gates (as written)
  std::string fingerprint;  // sha256 of the canonical dump of `options`
};

struct BatchManifest {
  std::string path;
  std::vector<BatchJob> jobs;
};

// Loads and validates a manifest. Throws InputError naming manifest:line on unknown keys, bad
// values, missing or duplicate or unsafe job names, missing imu/trajectory paths. Input files are
// not opened here (a missing file is that job's error, not the manifest's).
BatchManifest load_batch_manifest(const std::string& path, const BatchGateOverrides& gates = {});
// The same from YAML text (`source` names it in messages, `base_dir` resolves relative paths).
BatchManifest parse_batch_manifest(const std::string& text, const std::string& source, const std::string& base_dir,
                                   const BatchGateOverrides& gates = {});

// Canonical text of a YAML node: maps with sorted keys, one fixed layout, scalars as written
// (doc::Plain). Equal options -> equal text.
std::string canonical_yaml(const YAML::Node& node);
// The same into a document tree (the job record embeds the options in this layout).
void emit_canonical_yaml(doc::Builder& e, const YAML::Node& node);

}  // namespace camimu
