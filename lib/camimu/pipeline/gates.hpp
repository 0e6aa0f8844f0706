// Quality gates: thresholds and expectations a user (or batch manifest) asks a result to meet.
// Each failure is one readable line naming the gate and by how much it failed (exit code 4).
#pragma once
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "camimu/analysis/calibration_result.hpp"
#include "camimu/pipeline/config.hpp"

namespace camimu {

// The numeric gates, one row each: the key under gates: in YAML, the limit it sets, the help line
// of its flag (gate_flag) on calibrate's and batch's command lines, and what it bounds. The YAML
// parser, both command lines, batch's overrides and check_gates read this table.
struct GateOption {
  const char* key;                             // gates.<key>
  std::optional<double> QualityGates::*limit;  // the bound
  const char* help;
  const char* unit;
  const char* label;  // the gate as its failure names it
  // The value bounded; nullopt when the result does not determine it (the failure then says
  // `undetermined`).
  std::optional<double> (*value)(const CalibrationResult& r);
  const char* undetermined;
};
extern const std::array<GateOption, 4> kGateOptions;

// "--max-sigma-rotation-deg" for max_sigma_rotation_deg.
std::string gate_flag(const GateOption& g);

std::vector<std::string> check_gates(const CalibrationResult& r, const QualityGates& gates);

}  // namespace camimu
