// The verdict on the final (widened) sigmas (analysis/final_sigma_verdict.hpp) on hand-made
// results: the table's rule (weak beyond 10 resolutions, unobservable beyond 100) on r.sigma.
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "camimu/analysis/final_sigma_verdict.hpp"

namespace camimu {
namespace {

ParameterObservability parameter(const std::string& name, Verdict v) {
  ParameterObservability p;
  p.name = name;
  p.verdict = v;
  return p;
}

const ParameterObservability& find(const CalibrationResult& r, const std::string& name) {
  for (const auto& p : r.observability.parameters)
    if (p.name == name) return p;
  throw std::runtime_error("no " + name);
}

// A free scale of 0.6 whose information sigma is 2.3 % ("weak") and whose length check widened it
// to 46 %: unobservable, the run degenerate, an advice line naming log_scale and the length check.
TEST(FinalSigmaVerdict, WidenedScaleIsUnobservableAndNamed) {
  CalibrationResult r;
  r.status = Status::failed;  // what the pipeline's analysis starts from (judge() sets ok)
  r.scale = 0.6;
  r.sigma.scale = 0.023 * 0.6;
  r.observability.parameters = {parameter("log_scale", Verdict::weak)};
  const CalibrationResult::Sigma information = r.sigma;
  r.sigma.scale = 0.46 * 0.6;
  r.step2.length_sensitivity_scale = 0.45 * 0.6;
  EXPECT_TRUE(judge_final_sigmas(information, r));
  EXPECT_EQ(r.status, Status::degenerate);
  EXPECT_EQ(find(r, "log_scale").verdict, Verdict::unobservable);
  EXPECT_NE(find(r, "log_scale").note.find("46 % of the scale"), std::string::npos) << find(r, "log_scale").note;
  ASSERT_EQ(r.observability.advice.size(), 1u);
  EXPECT_EQ(r.observability.advice[0].rfind("the trajectory scale (log_scale) is not determined", 0), 0u)
      << r.observability.advice[0];
  EXPECT_NE(r.observability.advice[0].find("length check"), std::string::npos) << r.observability.advice[0];
}

// Just inside the limits nothing is unobservable: 9.9 % of scale and 199 mm of lever arm stay at
// most weak; 1.5 mm (below 10 x 2 mm) stays observable; fixed parameters are left alone.
TEST(FinalSigmaVerdict, InsideTheLimitsOnlyWeakens) {
  CalibrationResult r;
  r.status = Status::failed;
  r.scale = 2.0;
  r.sigma.scale = 0.099 * 2.0;
  r.sigma.translation_m = Eigen::Vector3d(0.199, 0.0015, 0.03);
  r.observability.parameters = {parameter("log_scale", Verdict::observable),
                                parameter("translation_m.x", Verdict::observable),
                                parameter("translation_m.y", Verdict::observable),
                                parameter("translation_m.z", Verdict::weak), parameter("rotation", Verdict::fixed)};
  EXPECT_FALSE(judge_final_sigmas(r.sigma, r));
  EXPECT_EQ(r.status, Status::failed);  // untouched
  EXPECT_EQ(find(r, "log_scale").verdict, Verdict::weak);
  EXPECT_EQ(find(r, "translation_m.x").verdict, Verdict::weak);
  EXPECT_EQ(find(r, "translation_m.y").verdict, Verdict::observable);
  EXPECT_EQ(find(r, "translation_m.z").verdict, Verdict::weak);
  EXPECT_EQ(find(r, "rotation").verdict, Verdict::fixed);
  // Only the weak scale is advised (issue 29: the advice said "none" while the scale was weak).
  ASSERT_EQ(r.observability.advice.size(), 1u);
  EXPECT_EQ(r.observability.advice[0].rfind("the trajectory scale (log_scale) is weakly determined", 0), 0u)
      << r.observability.advice[0];
  EXPECT_NE(r.observability.advice[0].find("9.9 % of the scale"), std::string::npos) << r.observability.advice[0];
}

// An observable scale gets no advice line.
TEST(FinalSigmaVerdict, ObservableScaleIsNotAdvised) {
  CalibrationResult r;
  r.scale = 2.0;
  r.sigma.scale = 0.005 * 2.0;
  r.observability.parameters = {parameter("log_scale", Verdict::observable)};
  EXPECT_FALSE(judge_final_sigmas(r.sigma, r));
  EXPECT_TRUE(r.observability.advice.empty());
}

// A verdict is never made better: an unobservable one stays so even with a small sigma, and
// rotation sigmas (deg in r.sigma) are judged in radians: 6 deg > 100 x 1e-3 rad.
TEST(FinalSigmaVerdict, NeverBetterAndRotationInRadians) {
  CalibrationResult r;
  r.sigma.rotation_deg = Eigen::Vector3d(0.01, 0.01, 6.0);
  r.sigma.time_offset_s = 1e-4;
  r.observability.parameters = {parameter("rotation.x", Verdict::unobservable),
                                parameter("rotation.z", Verdict::observable),
                                parameter("time_offset_s", Verdict::weak)};
  EXPECT_TRUE(judge_final_sigmas(r.sigma, r));
  EXPECT_EQ(find(r, "rotation.x").verdict, Verdict::unobservable);
  EXPECT_EQ(find(r, "rotation.z").verdict, Verdict::unobservable);
  EXPECT_EQ(find(r, "time_offset_s").verdict, Verdict::weak);
  EXPECT_EQ(r.status, Status::degenerate);
}

}  // namespace
}  // namespace camimu
