#include "camimu/analysis/single_axis.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "camimu/imu/preintegration.hpp"

namespace camimu {
namespace {

// Two unit vectors spanning the plane across `n`.
Eigen::Matrix<double, 3, 2> plane_basis(const Eigen::Vector3d& n) {
  const Eigen::Vector3d helper = std::abs(n.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  Eigen::Matrix<double, 3, 2> E;
  E.col(0) = n.cross(helper).normalized();
  E.col(1) = n.cross(E.col(0));
  return E;
}

double median_step_s(const std::vector<double>& t_s) {
  std::vector<double> d;
  for (size_t k = 1; k < t_s.size(); ++k) d.push_back(t_s[k] - t_s[k - 1]);
  if (d.empty()) return 0;
  std::nth_element(d.begin(), d.begin() + d.size() / 2, d.end());
  return d[d.size() / 2];
}

// 1. Dominant axis of the rate: n_b the top eigenvector of sum w w^T; the rate across it,
// snr_rate = rms|w - (w.n_b) n_b| / (sqrt(2) sigma_g / sqrt(dt)). Returns n_b.
Eigen::Vector3d analyse_rate_axis(const RateSeries& rates, double dt_rates, double sigma_g, SingleAxisCheck& out) {
  const size_t n_rates = rates.gyro_radps.size();
  Eigen::Matrix3d M = Eigen::Matrix3d::Zero();
  for (const auto& w : rates.gyro_radps) M += w * w.transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(M);
  const Eigen::Vector3d n_b = eig.eigenvectors().col(2).normalized();
  double sum_perp = 0;
  for (const auto& w : rates.gyro_radps) sum_perp += (w - w.dot(n_b) * n_b).squaredNorm();
  const double rms_perp = std::sqrt(sum_perp / static_cast<double>(n_rates));
  out.off_axis_rate_snr = rms_perp / (std::sqrt(2.0) * sigma_g / std::sqrt(dt_rates));
  out.axis_imu = n_b;
  return n_b;
}

// One camera interval k: R_world_imu at its start, M_k = -dv_dba / dt (the mean dR), the mean
// world specific force s_k = R_world_imu dv / dt and its per-component noise variance
// sigma_a^2 / dt + (sigma_rot |s_k|)^2.
struct SpecificForceRow {
  Eigen::Matrix3d R_wi, Mk;
  Eigen::Vector3d s;
  double var;
};

// 2a. The rows of every camera interval inside the IMU span that preintegrates (no accel bias,
// gyro bias from `state`); n_sum accumulates R_world_imu n_b over them.
std::vector<SpecificForceRow> specific_force_rows(const std::vector<ImuSample>& imu,
                                                  const std::vector<StampedPose>& poses, const Step1State& state,
                                                  const Eigen::Matrix3d& R_ic, const Eigen::Vector3d& n_b,
                                                  double sigma_g, double sigma_a, double sigma_rot,
                                                  Eigen::Vector3d& n_sum) {
  std::vector<double> imu_t_s;
  imu_t_s.reserve(std::min<size_t>(imu.size(), 1000));
  for (size_t k = 0; k < imu.size() && k < 1000; ++k) imu_t_s.push_back(1e-9 * static_cast<double>(imu[k].t_ns));
  const int64_t max_step_ns = static_cast<int64_t>(std::llround(1e9 * 10.0 * median_step_s(imu_t_s)));
  const int64_t offset_ns = static_cast<int64_t>(std::llround(state.time_offset_s * 1e9));
  const ImuNoise noise{sigma_g, sigma_a};
  std::vector<SpecificForceRow> rows;
  rows.reserve(poses.size());
  size_t hint = 0;
  for (size_t k = 0; k + 1 < poses.size(); ++k) {
    const int64_t t_i = poses[k].t_ns + offset_ns, t_j = poses[k + 1].t_ns + offset_ns;
    if (t_i < imu.front().t_ns || t_j > imu.back().t_ns || t_j <= t_i) continue;
    const Preintegrated pre = preintegrate(imu, t_i, t_j, state.gyro_bias_radps, Eigen::Vector3d::Zero(), noise,
                                           max_step_ns, &hint, CovarianceMode::none);
    if (!pre.valid || pre.dt_s <= 0) continue;
    SpecificForceRow r;
    r.R_wi = poses[k].q_world_cam.normalized().toRotationMatrix() * R_ic.transpose();
    r.s = r.R_wi * pre.dv / pre.dt_s;
    r.Mk = -pre.d_dv_d_ba / pre.dt_s;
    r.var = sigma_a * sigma_a / pre.dt_s + sigma_rot * sigma_rot * r.s.squaredNorm();
    n_sum += r.R_wi * n_b;
    rows.push_back(r);
  }
  return rows;
}

// 2b. The fit P s = A + P R_wi M_k B: linear least squares in x = [A (2), B (2)], 2 rows per
// interval, y = Ew^T s, J = [I, Ew^T R_wi M_k Eb], through a pseudo-inverse (eigenvalues below
// 1e-10 of the largest dropped: B cannot be told from A when n is along gravity, harmless).
// Returns snr_accel = sqrt(ssr / (2 rows - 4)) / sqrt(mean var).
double cross_axis_accel_snr(const std::vector<SpecificForceRow>& rows, const Eigen::Vector3d& n,
                            const Eigen::Vector3d& n_b) {
  const Eigen::Matrix<double, 3, 2> Ew = plane_basis(n), Eb = plane_basis(n_b);
  auto jacobian = [&](const SpecificForceRow& r) {
    Eigen::Matrix<double, 2, 4> J;
    J.leftCols<2>() = Eigen::Matrix2d::Identity();
    J.rightCols<2>() = Ew.transpose() * r.R_wi * r.Mk * Eb;
    return J;
  };
  Eigen::Matrix4d N = Eigen::Matrix4d::Zero();
  Eigen::Vector4d rhs = Eigen::Vector4d::Zero();
  double var_sum = 0;
  for (const SpecificForceRow& r : rows) {
    const Eigen::Matrix<double, 2, 4> J = jacobian(r);
    N += J.transpose() * J;
    rhs += J.transpose() * (Ew.transpose() * r.s);
    var_sum += r.var;
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> en(N);
  const double lam_max = std::max(en.eigenvalues().maxCoeff(), 1e-300);
  Eigen::Vector4d inv = Eigen::Vector4d::Zero();
  for (int i = 0; i < 4; ++i) inv(i) = en.eigenvalues()(i) > 1e-10 * lam_max ? 1.0 / en.eigenvalues()(i) : 0.0;
  const Eigen::Vector4d x = en.eigenvectors() * inv.asDiagonal() * en.eigenvectors().transpose() * rhs;
  double ssr = 0;
  for (const SpecificForceRow& r : rows) ssr += (Ew.transpose() * r.s - jacobian(r) * x).squaredNorm();
  const double dof = 2.0 * static_cast<double>(rows.size()) - 4.0;
  const double rms = std::sqrt(ssr / dof);
  const double noise_rms = std::sqrt(var_sum / static_cast<double>(rows.size()));
  return rms / noise_rms;
}

}  // namespace

SingleAxisCheck check_single_axis(const RateSeries& rates, const std::vector<ImuSample>& imu,
                                  const std::vector<StampedPose>& poses, const Step1State& state, double sigma_g,
                                  double sigma_a, double sigma_rot, double snr_below) {
  SingleAxisCheck out;
  const size_t n_rates = rates.gyro_radps.size();
  const double dt_rates = median_step_s(rates.t_s);
  if (n_rates < 10 || poses.size() < 11 || imu.size() < 2 || dt_rates <= 0 || sigma_g <= 0 || sigma_a <= 0) return out;

  // 1. Dominant axis of the rate and the rate across it.
  const Eigen::Vector3d n_b = analyse_rate_axis(rates, dt_rates, sigma_g, out);
  const Eigen::Matrix3d R_ic = state.q_imu_cam.normalized().toRotationMatrix();
  out.axis_cam = R_ic.transpose() * n_b;
  out.analysed = true;
  if (!(out.off_axis_rate_snr < snr_below)) return out;

  // 2. Mean world specific force per camera interval; the fit P s = A + P R_wi M_k B.
  Eigen::Vector3d n_sum = Eigen::Vector3d::Zero();
  const std::vector<SpecificForceRow> rows =
      specific_force_rows(imu, poses, state, R_ic, n_b, sigma_g, sigma_a, sigma_rot, n_sum);
  if (rows.size() < 10) {
    out.analysed = false;
    return out;
  }
  const Eigen::Vector3d n = n_sum.normalized();
  out.axis_world = n;
  out.cross_axis_accel_snr = cross_axis_accel_snr(rows, n, n_b);
  out.symmetric = *out.cross_axis_accel_snr < snr_below;
  return out;
}

}  // namespace camimu
