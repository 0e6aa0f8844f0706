#include "camimu/sync/rotation_misfit.hpp"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>

#include "camimu/core/robust_stats.hpp"
#include "camimu/lie/so3.hpp"

namespace camimu {
namespace {

// Gamma at t seconds since the first IMU sample (constant rate within the step); false outside.
bool orientation_at(const GyroOrientation& g, double t, Eigen::Quaterniond& out) {
  const int64_t t0_ns = g.t_ns(0);
  auto seconds = [&](size_t k) { return 1e-9 * static_cast<double>(g.t_ns(k) - t0_ns); };
  if (!(t >= 0.0) || !(t <= seconds(g.size() - 1))) return false;
  const std::vector<ImuSample>& s = *g.imu;
  const size_t i = static_cast<size_t>(
      std::upper_bound(s.begin(), s.end(), t,
                       [&](double v, const ImuSample& x) { return v < 1e-9 * static_cast<double>(x.t_ns - t0_ns); }) -
      s.begin());
  if (i >= g.size()) {
    out = g.gamma.back();
    return true;
  }
  const double span = seconds(i) - seconds(i - 1);
  const double u = span > 0 ? (t - seconds(i - 1)) / span : 0.0;
  out = g.gamma[i - 1] * lie::exp_q(u * g.step_phi(i - 1));
  return true;
}

// The windows k -> m of consecutive poses, each at least window_s long (and one step).
template <class F>
void for_each_window(const std::vector<StampedPose>& poses, double window_s, F&& f) {
  for (size_t k = 0; k + 1 < poses.size();) {
    size_t m = k + 1;
    while (m + 1 < poses.size() && 1e-9 * static_cast<double>(poses[m].t_ns - poses[k].t_ns) < window_s) ++m;
    if (poses[m].t_ns > poses[k].t_ns) f(poses[k], poses[m]);
    k = m;
  }
}

}  // namespace

double misfit_window_s(const std::vector<StampedPose>& poses, double min_window_s, double rotation_noise_rad) {
  double window_s = min_window_s;
  const double needed = 20.0 * std::sqrt(2.0) * rotation_noise_rad;
  for (int doubling = 0; doubling < 6; ++doubling) {
    std::vector<double> angles;
    for_each_window(poses, window_s, [&](const StampedPose& a, const StampedPose& b) {
      angles.push_back(lie::log_q(a.q_world_cam.conjugate() * b.q_world_cam).norm());
    });
    if (angles.size() < 40 || median(angles) >= needed) break;  // doubling keeps >= 20 windows
    window_s *= 2.0;
  }
  return window_s;
}

double rotation_misfit(const GyroOrientation& g, const std::vector<StampedPose>& poses, double total_shift_s,
                       double window_s) {
  if (g.size() < 2 || poses.size() < 2) return NAN;
  // Camera stamp -> seconds since the first IMU sample, shifted: t_imu = t_cam + total_shift_s.
  const int64_t t0_cam_ns = poses.front().t_ns;
  const double cam_to_imu_s =
      1e-9 * static_cast<double>(t0_cam_ns) - 1e-9 * static_cast<double>(g.t_ns(0)) + total_shift_s;
  auto imu_time = [&](const StampedPose& p) { return 1e-9 * static_cast<double>(p.t_ns - t0_cam_ns) + cam_to_imu_s; };
  std::vector<Eigen::Vector3d> cam, gyro;
  std::vector<double> length_s;
  for_each_window(poses, window_s, [&](const StampedPose& a, const StampedPose& b) {
    Eigen::Quaterniond qa, qb;
    if (!orientation_at(g, imu_time(a), qa) || !orientation_at(g, imu_time(b), qb)) return;
    cam.push_back(lie::log_q(a.q_world_cam.conjugate() * b.q_world_cam));
    gyro.push_back(lie::log_q(qa.conjugate() * qb));
    length_s.push_back(1e-9 * static_cast<double>(b.t_ns - a.t_ns));
  });
  if (cam.size() < 10) return NAN;
  double norms = 0, lengths = 0;
  for (size_t k = 0; k < cam.size(); ++k) {
    norms += 0.5 * (cam[k].squaredNorm() + gyro[k].squaredNorm());
    lengths += length_s[k] * length_s[k];
  }
  if (!(norms > 0) || !(lengths > 0)) return NAN;
  // The gyro bias b adds b * length to phi_imu (to first order) and is as large as the rotation
  // of a slow window on some IMUs (EuRoC MH_01: 0.08 rad/s): R and b are fitted in turn,
  //   R = V diag(1, 1, det(V U^T)) U^T minimising sum |(gyro - b l) - R cam|^2 (H = U S V^T),
  //   b = sum l (gyro - R cam) / sum l^2.
  // Three rounds: the misfit changes by < 1e-3 after the second on every shared recording.
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  for (int round = 0; round < 3; ++round) {
    Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
    for (size_t k = 0; k < cam.size(); ++k) H += cam[k] * (gyro[k] - b * length_s[k]).transpose();
    const Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
    D(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0 ? -1.0 : 1.0;
    R = svd.matrixV() * D * svd.matrixU().transpose();
    Eigen::Vector3d s = Eigen::Vector3d::Zero();
    for (size_t k = 0; k < cam.size(); ++k) s += length_s[k] * (gyro[k] - R * cam[k]);
    b = s / lengths;
  }
  double sum = 0;
  for (size_t k = 0; k < cam.size(); ++k) sum += (gyro[k] - b * length_s[k] - R * cam[k]).squaredNorm();
  return std::sqrt(sum / norms);
}

}  // namespace camimu
