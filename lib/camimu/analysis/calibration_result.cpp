#include "camimu/analysis/calibration_result.hpp"

namespace camimu {

const char* verdict_name(Verdict v) {
  switch (v) {
    case Verdict::observable: return "observable";
    case Verdict::weak: return "weak";
    case Verdict::unobservable: return "unobservable";
    case Verdict::fixed: return "fixed";
    case Verdict::not_estimated: return "not_estimated";
  }
  return "unknown";
}

std::string result_frame(const CalibrationResult& r) {
  const std::string& f = r.trajectory.pose_frame;
  return f.empty() || f == "camera" ? "cam" : f;
}

}  // namespace camimu
