// Quality gates: thresholds and expectations a user (or batch manifest) asks a result to meet.
// Each failure is one readable line naming the gate and by how much it failed (exit code 4).
#pragma once
#include <string>
#include <vector>

#include "camimu/core/result.hpp"
#include "camimu/pipeline/config.hpp"

namespace camimu {

std::vector<std::string> check_gates(const CalibrationResult& r, const QualityGates& gates);

}  // namespace camimu
