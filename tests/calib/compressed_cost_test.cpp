// CompressedCost (calib/compressed_cost.hpp): many robust residual blocks handed to Ceres as one
// block must give Ceres exactly what the separate blocks give it: the cost, the gradient and the
// Gauss-Newton Hessian J^T J (loss corrector included), so a solve takes the same steps.
#include "camimu/calib/compressed_cost.hpp"

#include <ceres/ceres.h>
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <random>
#include <vector>

#include "camimu/calib/cost_storage.hpp"
#include "camimu/calib/right_quaternion_manifold.hpp"
#include "camimu/calib/rotation_cost.hpp"
#include "camimu/calib/rotation_normal_equations.hpp"
#include "camimu/calib/step1_problem.hpp"
#include "camimu/lie/so3.hpp"
#include "support/numeric_jacobian.hpp"
#include "support/random.hpp"

namespace {

using camimu::CompressedCost;
using camimu::RotationInterval;
using Eigen::Matrix3d;
using Eigen::MatrixXd;
using Eigen::Quaterniond;
using Eigen::Vector3d;
using Eigen::VectorXd;
namespace lie = camimu::lie;
using camimu::test::random_vec;
using camimu::test::relative_error;
using camimu::test::uniform;

// Random 30-200 ms intervals that agree with a true state up to `noise_rad` of rotation; the
// weight L ~ 1/(0.01 rad) makes |r| ~ 100 noise_rad, so with noise 0.02 rad and a Huber
// threshold of 1 most intervals are outliers (the loss corrector matters).
struct Data {
  std::vector<RotationInterval> iv;
  Quaterniond q;
  Vector3d bg;
  double off = 0;
};

Data make_data(std::mt19937_64& rng, int n, double noise_rad) {
  Data d;
  d.q = Quaterniond(lie::exp_q(random_vec(rng, 2.0)));
  d.bg = random_vec(rng, 0.01);
  d.off = 0.004;
  for (int k = 0; k < n; ++k) {
    RotationInterval m;
    const double T = uniform(rng, 0.03, 0.2);
    m.d_dR_d_bg = -T * Matrix3d::Identity() + 0.1 * T * Matrix3d::Random();
    m.gyro_bias_lin_radps = d.bg + random_vec(rng, 0.005);
    m.w_i_radps = random_vec(rng, 1.5);
    m.w_j_radps = random_vec(rng, 1.5);
    m.R_cam_i_cam_j = lie::exp(random_vec(rng, 1.5) * T);
    m.time_offset_lin_s = 0.0;
    m.tau_i_s = uniform(rng, -100.0, 100.0);  // camera stamps up to 100 s from the drift's reference
    m.tau_j_s = m.tau_i_s + T;
    const Matrix3d R = d.q.toRotationMatrix();
    m.dR = R * m.R_cam_i_cam_j * R.transpose() * lie::exp(random_vec(rng, noise_rad));
    Matrix3d L = Matrix3d::Zero();
    for (int r = 0; r < 3; ++r)
      for (int c = r; c < 3; ++c) L(r, c) = r == c ? uniform(rng, 50.0, 150.0) : uniform(rng, -20.0, 20.0);
    m.sqrt_information = L;
    d.iv.push_back(m);
  }
  return d;
}

struct Evaluated {
  double cost = 0;
  std::vector<double> gradient;
  MatrixXd JtJ;
};

Evaluated evaluate(ceres::Problem& problem, bool jacobians) {
  Evaluated out;
  ceres::CRSMatrix J;
  ceres::Problem::EvaluateOptions eo;
  problem.Evaluate(eo, &out.cost, nullptr, jacobians ? &out.gradient : nullptr, jacobians ? &J : nullptr);
  if (jacobians) {
    MatrixXd dense = MatrixXd::Zero(J.num_rows, J.num_cols);
    for (int r = 0; r < J.num_rows; ++r)
      for (int i = J.rows[r]; i < J.rows[r + 1]; ++i) dense(r, J.cols[i]) = J.values[i];
    out.JtJ = dense.transpose() * dense;
  }
  return out;
}

// Separate RotationCost blocks (each with the loss) vs one CompressedCost<8> fed by
// RotationNormalEquations (loss inside the sums), at a perturbed state: same cost, gradient and
// J^T J to rounding (1e-10 relative; the compression is algebraically exact), for no loss,
// Huber and Cauchy, and the cost-only evaluation gives the same cost.
TEST(CompressedCost, CeresSeesTheSameCostGradientAndHessianAsSeparateBlocks) {
  std::mt19937_64 rng(3);
  const Data d = make_data(rng, 700, 0.02);  // 700 > 512: two groups in the sums
  for (int kind = 0; kind < 3; ++kind) {
    auto make_loss = [&]() -> ceres::LossFunction* {
      if (kind == 1) return new ceres::HuberLoss(1.0);
      if (kind == 2) return new ceres::CauchyLoss(1.0);
      return nullptr;
    };
    double q[4], bg[3], off[1] = {d.off + 0.003}, drift[1] = {20.0};  // ppm
    Eigen::Vector4d::Map(q) = (d.q * lie::exp_q(Vector3d(0.01, -0.02, 0.015))).coeffs();
    Vector3d::Map(bg) = d.bg + Vector3d(0.002, -0.001, 0.003);
    camimu::RightQuaternionManifold manifold;

    camimu::CostStorage separate_costs;
    ceres::Problem separate(camimu::CostStorage::problem_options());
    ceres::LossFunction* loss = separate_costs.keep(make_loss());
    for (const RotationInterval& m : d.iv)
      separate.AddResidualBlock(separate_costs.make<camimu::RotationCost>(m), loss, q, bg, off, drift);
    separate.SetManifold(q, &manifold);

    camimu::CostStorage compressed_costs;
    camimu::RotationNormalEquations sums(d.iv, q, bg, off, drift, compressed_costs.keep(make_loss()), 2);
    ceres::Problem compressed(camimu::CostStorage::problem_options(&sums));
    compressed.AddResidualBlock(compressed_costs.make<CompressedCost<camimu::kRotationDim>>(
                                    &sums.normal_equations(), std::vector<int>{4, 3, 1, 1}),
                                nullptr, q, bg, off, drift);
    compressed.SetManifold(q, &manifold);

    const Evaluated a = evaluate(separate, true), b = evaluate(compressed, true);
    EXPECT_NEAR(a.cost, b.cost, 1e-12 * a.cost) << "loss kind " << kind;
    ASSERT_EQ(a.gradient.size(), b.gradient.size());
    const VectorXd ga = VectorXd::Map(a.gradient.data(), 8), gb = VectorXd::Map(b.gradient.data(), 8);
    EXPECT_LT((ga - gb).norm(), 1e-10 * ga.norm()) << "loss kind " << kind;
    EXPECT_LT(relative_error(b.JtJ, a.JtJ), 1e-10) << "loss kind " << kind;
    EXPECT_NEAR(evaluate(compressed, false).cost, a.cost, 1e-12 * a.cost) << "loss kind " << kind;
    EXPECT_EQ(camimu::represented_residuals(*compressed.GetCostFunctionForResidualBlock([&] {
                std::vector<ceres::ResidualBlockId> ids;
                compressed.GetResidualBlocks(&ids);
                return ids[0];
              }())),
              3 * static_cast<int>(d.iv.size()));
  }
}

// So a Huber solve from the same start takes the same path: same iteration count, same optimum
// (1e-10 rad / rad/s / s: both stop at function tolerance 1e-12 and differ only by rounding).
TEST(CompressedCost, SolveMatchesSeparateBlocks) {
  std::mt19937_64 rng(5);
  const Data d = make_data(rng, 400, 0.01);
  camimu::RightQuaternionManifold manifold;
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.function_tolerance = 1e-12;
  so.gradient_tolerance = 1e-14;
  so.parameter_tolerance = 1e-14;
  auto start = [&](double* q, double* bg, double* off, double* drift) {
    Eigen::Vector4d::Map(q) = (d.q * lie::exp_q(Vector3d(0.05, -0.03, 0.04))).coeffs();
    Vector3d::Map(bg) = d.bg + Vector3d(0.01, -0.01, 0.005);
    off[0] = d.off + 0.01;
    drift[0] = 100.0;  // ppm
  };
  double q1[4], bg1[3], off1[1], drift1[1], q2[4], bg2[3], off2[1], drift2[1];
  start(q1, bg1, off1, drift1);
  start(q2, bg2, off2, drift2);
  camimu::CostStorage c1, c2;
  ceres::Problem p1(camimu::CostStorage::problem_options());
  ceres::LossFunction* loss1 = c1.keep(new ceres::HuberLoss(1.0));
  for (const RotationInterval& m : d.iv)
    p1.AddResidualBlock(c1.make<camimu::RotationCost>(m), loss1, q1, bg1, off1, drift1);
  p1.SetManifold(q1, &manifold);
  camimu::RotationNormalEquations sums(d.iv, q2, bg2, off2, drift2, c2.keep(new ceres::HuberLoss(1.0)));
  ceres::Problem p2(camimu::CostStorage::problem_options(&sums));
  p2.AddResidualBlock(
      c2.make<CompressedCost<camimu::kRotationDim>>(&sums.normal_equations(), std::vector<int>{4, 3, 1, 1}), nullptr,
      q2, bg2, off2, drift2);
  p2.SetManifold(q2, &manifold);
  ceres::Solver::Summary s1, s2;
  ceres::Solve(so, &p1, &s1);
  ceres::Solve(so, &p2, &s2);
  ASSERT_TRUE(s1.IsSolutionUsable());
  ASSERT_TRUE(s2.IsSolutionUsable());
  EXPECT_EQ(s1.iterations.size(), s2.iterations.size());
  EXPECT_NEAR(s1.final_cost, s2.final_cost, 1e-12 * s1.final_cost);
  const Quaterniond a(q1[3], q1[0], q1[1], q1[2]), b(q2[3], q2[0], q2[1], q2[2]);
  EXPECT_LT(a.angularDistance(b), 1e-10);
  EXPECT_LT((Vector3d(bg1) - Vector3d(bg2)).norm(), 1e-10);
  EXPECT_NEAR(off1[0], off2[0], 1e-10);
  EXPECT_NEAR(drift1[0], drift2[0], 1e-6);  // ppm, as 1e-12 of the dimensionless drift
}

// The compression itself on a rank-deficient H (one exactly null direction, as a sphere's
// radial direction gives): J_c^T J_c = H, J_c^T r_c = g, |r_c|^2 = F, with badly scaled columns.
TEST(CompressedCost, CompressionReproducesHessianGradientAndCost) {
  std::mt19937_64 rng(7);
  const int n = 7, m = 40;
  MatrixXd J = MatrixXd::Random(m, n);
  J.col(3) = 0.5 * J.col(1) - 2.0 * J.col(5);  // rank n - 1
  const VectorXd scale = (VectorXd(n) << 1e-3, 1.0, 1e2, 1.0, 1e4, 1.0, 1e-1).finished();
  J = J * scale.asDiagonal();
  const VectorXd e = VectorXd::Random(m);
  const MatrixXd H = J.transpose() * J;
  const VectorXd g = J.transpose() * e;
  const double F = e.squaredNorm();
  VectorXd r(n + 1);
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> Jc(n + 1, n);
  camimu::compress_normal_equations(H, g, F, r.data(), Jc.data());
  EXPECT_LT(relative_error(MatrixXd(Jc.transpose() * Jc), H), 1e-12);
  EXPECT_LT((Jc.transpose() * r - g).norm(), 1e-10 * g.norm());
  EXPECT_NEAR(r.squaredNorm(), F, 1e-12 * F);
}

}  // namespace

namespace {
// rho(s) = s + s^2 / 4: rho'' > 0, the one case where NormalEquations adds the 2 rho'' J^T e e^T J
// term (Cauchy and Huber have rho'' <= 0).
class ConvexLoss : public ceres::LossFunction {
 public:
  void Evaluate(double s, double rho[3]) const override {
    rho[0] = s + 0.25 * s * s;
    rho[1] = 1.0 + 0.5 * s;
    rho[2] = 0.5;
  }
};
}  // namespace

// sum_normal_equations adds H's rho' J^T J through a buffer of weighted rows and one rank update
// per buffer (NormalEquationsBatch): it must give what NormalEquations::add gives block by block
// (to rounding: 1e-12 relative), whole and symmetric, for any loss, block count (not a multiple of
// the 64-block buffer or the 512-block group) and thread count (bit for bit).
TEST(CompressedCost, BatchedNormalEquationsEqualBlockByBlockSums) {
  constexpr int N = 16;
  std::mt19937 rng(7);
  std::normal_distribution<double> normal(0.0, 1.0);
  const size_t n = 1337;
  std::vector<Eigen::Matrix<double, 6, 1>> e(n);
  std::vector<Eigen::Matrix<double, 6, N>> J(n);
  for (size_t k = 0; k < n; ++k) {
    for (int i = 0; i < 6; ++i) e[k](i) = 2.0 * normal(rng);
    for (int i = 0; i < 6 * N; ++i) J[k](i) = normal(rng);
  }
  const ceres::CauchyLoss cauchy(1.0);
  const ConvexLoss convex;
  for (const ceres::LossFunction* loss : {static_cast<const ceres::LossFunction*>(nullptr),
                                          static_cast<const ceres::LossFunction*>(&cauchy),
                                          static_cast<const ceres::LossFunction*>(&convex)}) {
    camimu::NormalEquations<N> reference;
    for (size_t k = 0; k < n; ++k) reference.add<6>(e[k], J[k], loss);
    auto add = [&](auto& ne, size_t k) { ne.template add<6>(e[k], J[k], loss); };
    const camimu::NormalEquations<N> one = camimu::sum_normal_equations<N>(n, 1, add);
    const camimu::NormalEquations<N> two = camimu::sum_normal_equations<N>(n, 2, add);
    EXPECT_LT((one.H - reference.H).norm(), 1e-12 * reference.H.norm());
    EXPECT_LT((one.g - reference.g).norm(), 1e-12 * reference.g.norm());
    EXPECT_NEAR(one.F, reference.F, 1e-12 * reference.F);
    EXPECT_EQ(one.residuals, reference.residuals);
    EXPECT_EQ((one.H - one.H.transpose()).norm(), 0.0);
    EXPECT_TRUE(one.H == two.H && one.g == two.g && one.F == two.F) << "depends on the thread count";
  }
}
