// Held-prior propagation (analysis/held_prior.hpp): the algebra on a case small enough to do by
// hand, and the hold prior's own information is exactly what a held solve adds to J^T J.
#include <gtest/gtest.h>

#include <ceres/problem.h>
#include <ceres/sized_cost_function.h>

#include "camimu/analysis/held_prior.hpp"
#include "camimu/analysis/observability.hpp"
#include "camimu/calib/cost_storage.hpp"
#include "camimu/calib/hold_prior.hpp"
#include "camimu/calib/information.hpp"
#include "camimu/calib/right_quaternion_manifold.hpp"

namespace camimu {
namespace {

// Two parameters, x1 = rotation.z (resolution 1e-3 rad) and x2 = translation_m.z (2e-3 m, held).
// With H = [[a, c], [c, b]] the held solve gives x1*(x2) = x1_0 - (c / a) (x2 - x2_0), so
//   d x1 / d x2 = -c / a,   Var(x1) = f / a + (c / a)^2 sigma_prior^2,
// whatever b is (the data's information along the held direction does not enter).
TEST(HeldPrior, PropagationMatchesTwoParameterAlgebra) {
  const double a = 4e6, b = 123.0, c = 3e4, f = 1.7, sigma_prior_m = 0.05;
  HoldSpec spec;
  spec.names = {"rotation.z", "translation_m.z"};
  spec.resolution = Eigen::Vector2d(1e-3, 2e-3);
  spec.directions = Eigen::RowVector2d(0.0, 1.0);
  Eigen::Matrix2d H;
  H << a, c, c, b;
  const HeldPropagation p = propagate_held_prior(H, f, spec, Eigen::Vector2d(0.1, sigma_prior_m));
  ASSERT_EQ(p.sensitivity.rows(), 2);
  ASSERT_EQ(p.sensitivity.cols(), 1);
  // sensitivity is per resolution-scaled unit of the held coordinate (2e-3 m).
  EXPECT_NEAR(p.sensitivity(0, 0) / 2e-3, -c / a, 1e-12);
  EXPECT_NEAR(p.sensitivity(1, 0) / 2e-3, 1.0, 1e-12);
  EXPECT_NEAR(p.held_sigma(0) * 2e-3, sigma_prior_m, 1e-15);
  EXPECT_NEAR(p.covariance(0, 0), f / a + (c / a) * (c / a) * sigma_prior_m * sigma_prior_m, 1e-15);
  EXPECT_NEAR(p.covariance(1, 1), sigma_prior_m * sigma_prior_m, 1e-15);
  EXPECT_NEAR(p.covariance(0, 1), -(c / a) * sigma_prior_m * sigma_prior_m, 1e-15);

  // Dependence entry in display units: deg per m; 0.0075 rad/m * 0.05 m = 0.0215 deg per prior
  // sigma, above a tenth of the 1e-3 rad resolution.
  const std::vector<HeldDependence> d = held_dependences(p, spec, {false, true}, 0.1);
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d[0].parameter, "rotation.z");
  EXPECT_EQ(d[0].held, "translation_m.z");
  EXPECT_EQ(d[0].parameter_unit, "deg");
  EXPECT_EQ(d[0].held_unit, "m");
  EXPECT_NEAR(d[0].held_prior_sigma, sigma_prior_m, 1e-15);
  EXPECT_NEAR(d[0].per_held_unit, -c / a * 180.0 / M_PI, 1e-9);
  EXPECT_NEAR(d[0].shift_per_prior_sigma, c / a * sigma_prior_m * 180.0 / M_PI, 1e-9);
  // Above one resolution only: nothing listed.
  EXPECT_TRUE(held_dependences(p, spec, {false, true}, 10.0).empty());
}

// No coupling: the held prior adds nothing to the other parameter's variance.
TEST(HeldPrior, UncoupledParameterKeepsItsSigma) {
  HoldSpec spec;
  spec.names = {"rotation.z", "translation_m.z"};
  spec.resolution = Eigen::Vector2d(1e-3, 2e-3);
  spec.directions = Eigen::RowVector2d(0.0, 1.0);
  const Eigen::Matrix2d H = Eigen::Vector2d(4e6, 50.0).asDiagonal();
  const HeldPropagation p = propagate_held_prior(H, 1.0, spec, Eigen::Vector2d(0.1, 0.05));
  EXPECT_NEAR(p.covariance(0, 0), 1.0 / 4e6, 1e-18);
  EXPECT_TRUE(held_dependences(p, spec, {false, true}, 0.1).empty());
}

// A linear residual r = A x - b over [p (3), b_a (3)] with fixed random A.
class LinearCost : public ceres::SizedCostFunction<4, 3, 3> {
 public:
  explicit LinearCost(Eigen::Matrix<double, 4, 6> A) : A_(A) {}
  bool Evaluate(double const* const* x, double* r, double** J) const override {
    Eigen::Matrix<double, 6, 1> v;
    v << x[0][0], x[0][1], x[0][2], x[1][0], x[1][1], x[1][2];
    using Block = Eigen::Map<Eigen::Matrix<double, 4, 3, Eigen::RowMajor>>;
    Eigen::Map<Eigen::Vector4d> residual(r);
    residual = A_ * v - Eigen::Vector4d::Ones();
    if (J && J[0]) Block{J[0]} = A_.leftCols<3>();
    if (J && J[1]) Block{J[1]} = A_.rightCols<3>();
    return true;
  }

 private:
  Eigen::Matrix<double, 4, 6> A_;
};

// information_at_solution of a problem with the hold, minus hold_information, equals the
// information of the same problem without the hold. The hold term is ~1e11-1e12 (1e3 per
// resolution, squared), the data's ~1: double rounding leaves ~1e-4 absolute, so 1e-3.
TEST(HeldPrior, HoldInformationIsWhatTheHeldSolveAdds) {
  std::srand(7);
  const Eigen::Matrix<double, 4, 6> A = Eigen::Matrix<double, 4, 6>::Random();
  Eigen::Vector3d p(0.01, -0.02, 0.003), ba(0.1, 0.0, -0.05);
  const Eigen::Quaterniond q = Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()));
  double qa[4] = {q.x(), q.y(), q.z(), q.w()};
  const std::vector<std::string> names = {"rotation.x",        "rotation.y",        "rotation.z",
                                          "translation_m.x",   "translation_m.y",   "translation_m.z",
                                          "accel_bias_mps2.x", "accel_bias_mps2.y", "accel_bias_mps2.z"};
  HoldSpec spec;
  spec.names = names;
  spec.resolution.resize(9);
  spec.resolution << 1e-3, 1e-3, 1e-3, 2e-3, 2e-3, 2e-3, 2e-2, 2e-2, 2e-2;
  spec.directions = Eigen::MatrixXd::Zero(2, 9);
  spec.directions(0, 5) = 1.0;                               // translation_m.z
  spec.directions(1, 2) = 0.6, spec.directions(1, 8) = 0.8;  // mixed rotation.z / accel_bias.z
  spec.q_imu_cam = Eigen::Quaterniond(Eigen::AngleAxisd(0.28, Eigen::Vector3d(1, 2, 3).normalized()));
  spec.p_imu_cam_m = Eigen::Vector3d(0, 0, 0.004);

  auto information = [&](bool with_hold) {
    RightQuaternionManifold manifold;
    CostStorage storage;
    ceres::Problem problem(CostStorage::problem_options());
    problem.AddParameterBlock(qa, 4, &manifold);
    problem.AddResidualBlock(storage.make<LinearCost>(A), nullptr, p.data(), ba.data());
    if (with_hold) {
      HoldBlocks rotation_part, translation_part;
      rotation_part.q_imu_cam = qa;
      translation_part.p_imu_cam = p.data();
      translation_part.accel_bias = ba.data();
      add_hold_prior(problem, storage, spec, rotation_part);
      add_hold_prior(problem, storage, spec, translation_part);
    }
    return information_at_solution(problem,
                                   {{qa, {"rotation.x", "rotation.y", "rotation.z"}},
                                    {p.data(), {"translation_m.x", "translation_m.y", "translation_m.z"}},
                                    {ba.data(), {"accel_bias_mps2.x", "accel_bias_mps2.y", "accel_bias_mps2.z"}}});
  };
  const Information held = information(true), data = information(false);
  Step1State state;
  state.q_imu_cam = q;
  const Information hold = hold_information(spec, state, &p, &ba, names);
  EXPECT_GT(hold.H.maxCoeff(), 1e10);  // the stiff hold is really in there
  const Information recovered = without_hold(held, hold);
  EXPECT_LT((recovered.H - data.H).cwiseAbs().maxCoeff(), 1e-3) << recovered.H - data.H;
  EXPECT_EQ(recovered.num_residuals, data.num_residuals);
  EXPECT_NEAR(recovered.weighted_sum_sq, data.weighted_sum_sq, 1e-6 * data.weighted_sum_sq);
}

// The analysis of a held solve, on a hand-made information matrix where R_imu_cam's rotation.z
// really does depend on the held lever arm translation_m.z: H_data couples them with
// c = 0.87 a (so d rotation.z / d p_z = -0.87 rad/m = -0.05 deg/mm), and the solve's information
// carries the hold on top. Expected: the hold is taken out, the rotation.z sigma is
// sqrt(1/a + 0.87^2 * 0.05^2) (f = 1; 2.5 deg instead of 0.03 deg with the held p_z known exactly),
// the verdict drops to weak (> 10 resolutions), the note and the lever-arm warning appear, and the
// uncoupled rotation.x keeps its 1/sqrt(1e8) sigma.
TEST(HeldPrior, HeldSolveAnalysisPropagatesTheLeverArmPriorIntoYaw) {
  const std::vector<std::string> names = {"rotation.x",      "rotation.y",      "rotation.z",
                                          "translation_m.x", "translation_m.y", "translation_m.z"};
  const double a = 4e6, c = 0.87 * a;
  Eigen::MatrixXd H_data = Eigen::VectorXd((Eigen::VectorXd(6) << 1e8, 1e8, a, 1e6, 1e6, 4e6).finished()).asDiagonal();
  H_data(2, 5) = H_data(5, 2) = c;  // c^2 < a * H_55: positive definite
  Eigen::MatrixXd H_pred = H_data;  // the motion's structure: p_z is a null direction
  H_pred.row(5).setZero();
  H_pred.col(5).setZero();

  HoldSpec spec;
  spec.names = names;
  spec.resolution = (Eigen::VectorXd(6) << 1e-3, 1e-3, 1e-3, 2e-3, 2e-3, 2e-3).finished();
  spec.directions = Eigen::MatrixXd::Zero(1, 6);
  spec.directions(0, 5) = 1.0;
  Step1State state;
  CalibrationResult r;
  r.p_imu_cam_m = Eigen::Vector3d::Zero();  // at the hold value
  const Information hold = hold_information(spec, state, &*r.p_imu_cam_m, nullptr, names);
  auto with_hold = [&](const Eigen::MatrixXd& H) {
    Information info;
    info.names = names;
    info.H = H + hold.H;
    info.num_parameters = 6;
    info.num_residuals = 1000 + hold.num_residuals;
    info.weighted_sum_sq = 994.0 + hold.weighted_sum_sq;  // variance factor 1
    return info;
  };
  SolverOptions solver;
  solver.hold = spec;
  solver.fix_gyro_bias = solver.fix_time_offset = true;
  apply_uncertainty_and_observability(with_hold(H_data), with_hold(H_pred), {}, {}, state, solver,
                                      ObservabilityThresholds{}, true, r);

  ASSERT_TRUE(r.sigma.rotation_deg.has_value());
  EXPECT_NEAR(r.sigma.rotation_deg->z(), std::sqrt(1.0 / a + 0.87 * 0.87 * 0.05 * 0.05) * 180.0 / M_PI, 1e-6);
  EXPECT_NEAR(r.sigma.rotation_deg->x(), 1e-4 * 180.0 / M_PI, 1e-9);
  EXPECT_FALSE(r.sigma.translation_m.has_value());  // p_z itself stays unobservable
  const ParameterObservability* yaw = nullptr;
  for (const auto& p : r.observability.parameters)
    if (p.name == "rotation.z") yaw = &p;
  ASSERT_NE(yaw, nullptr);
  EXPECT_EQ(yaw->verdict, Verdict::weak);
  EXPECT_NE(yaw->note.find("determined only given the held translation_m.z prior: moves 0.05 deg per mm"),
            std::string::npos)
      << yaw->note;
  ASSERT_EQ(r.observability.held_prior_dependence.size(), 1u);
  EXPECT_NEAR(r.observability.held_prior_dependence[0].per_held_unit, -0.87 * 180.0 / M_PI, 1e-6);
  EXPECT_TRUE(r.observability.held_prior_dependence[0].held_lever_arm);  // the warning below reads it
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_NE(r.warnings[0].find("R_imu_cam about the single rotation axis is determined only given the held lever-arm "
                               "prior (translation_m.z)"),
            std::string::npos)
      << r.warnings[0];
  EXPECT_NE(r.warnings[0].find("rotate about a second axis"), std::string::npos);
}

TEST(HeldPrior, DefaultsDependOnAConfiguredExtrinsic) {
  const HeldPriorSigmas none = resolve_held_prior_sigmas({}, false), given = resolve_held_prior_sigmas({}, true);
  EXPECT_EQ(*none.translation_m, 0.05);
  EXPECT_EQ(*given.translation_m, 0.01);
  EXPECT_EQ(*none.time_offset_s, 0.02);
  EXPECT_EQ(*none.accel_bias_mps2, 0.2);
  HeldPriorSigmas configured;
  configured.translation_m = 0.002;
  EXPECT_EQ(*resolve_held_prior_sigmas(configured, false).translation_m, 0.002);
}

}  // namespace
}  // namespace camimu
