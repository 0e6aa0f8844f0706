#include "camimu/sync/rotation_misfit.hpp"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>

#include "camimu/lie/so3.hpp"

namespace camimu {
namespace {

// C at t seconds since the first IMU sample (linear between samples); false outside the span.
bool integral_at(const GyroIntegral& g, double t, Eigen::Vector3d& out) {
  if (!(t >= g.t_s.front()) || !(t <= g.t_s.back())) return false;
  const size_t i = static_cast<size_t>(std::upper_bound(g.t_s.begin(), g.t_s.end(), t) - g.t_s.begin());
  if (i >= g.t_s.size()) {
    out = g.c.back();
    return true;
  }
  const double span = g.t_s[i] - g.t_s[i - 1];
  const double u = span > 0 ? (t - g.t_s[i - 1]) / span : 0.0;
  out = g.c[i - 1] + u * (g.c[i] - g.c[i - 1]);
  return true;
}

}  // namespace

GyroIntegral integrate_gyro_vector(const std::vector<ImuSample>& imu) {
  GyroIntegral g;
  if (imu.empty()) return g;
  g.t0_s = 1e-9 * static_cast<double>(imu.front().t_ns);
  g.t_s.reserve(imu.size());
  g.c.reserve(imu.size());
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (size_t k = 0; k < imu.size(); ++k) {
    const double t = 1e-9 * static_cast<double>(imu[k].t_ns - imu.front().t_ns);
    if (k > 0) c += 0.5 * (t - g.t_s.back()) * (imu[k - 1].gyro_radps + imu[k].gyro_radps);
    g.t_s.push_back(t);
    g.c.push_back(c);
  }
  return g;
}

double rotation_misfit(const GyroIntegral& g, const std::vector<StampedPose>& poses, double total_shift_s,
                       double window_s) {
  if (g.t_s.size() < 2 || poses.size() < 2) return NAN;
  // Camera stamp -> seconds since the first IMU sample, shifted: t_imu = t_cam + total_shift_s.
  const int64_t t0_cam_ns = poses.front().t_ns;
  const double cam_to_imu_s = 1e-9 * static_cast<double>(t0_cam_ns) - g.t0_s + total_shift_s;
  auto imu_time = [&](const StampedPose& p) { return 1e-9 * static_cast<double>(p.t_ns - t0_cam_ns) + cam_to_imu_s; };
  std::vector<Eigen::Vector3d> cam, gyro;
  for (size_t k = 0; k + 1 < poses.size();) {
    size_t m = k + 1;
    while (m + 1 < poses.size() && 1e-9 * static_cast<double>(poses[m].t_ns - poses[k].t_ns) < window_s) ++m;
    Eigen::Vector3d ck, cm;
    if (poses[m].t_ns > poses[k].t_ns && integral_at(g, imu_time(poses[k]), ck) &&
        integral_at(g, imu_time(poses[m]), cm)) {
      cam.push_back(lie::log_q(poses[k].q_world_cam.conjugate() * poses[m].q_world_cam));
      gyro.push_back(cm - ck);
    }
    k = m;
  }
  if (cam.size() < 10) return NAN;
  Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
  double norms = 0;
  for (size_t k = 0; k < cam.size(); ++k) {
    H += cam[k] * gyro[k].transpose();
    norms += 0.5 * (cam[k].squaredNorm() + gyro[k].squaredNorm());
  }
  if (!(norms > 0)) return NAN;
  // R = V diag(1, 1, det(V U^T)) U^T minimises sum |gyro - R cam|^2 for H = U S V^T.
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  D(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0 ? -1.0 : 1.0;
  const Eigen::Matrix3d R = svd.matrixV() * D * svd.matrixU().transpose();
  double sum = 0;
  for (size_t k = 0; k < cam.size(); ++k) sum += (gyro[k] - R * cam[k]).squaredNorm();
  return std::sqrt(sum / norms);
}

}  // namespace camimu
