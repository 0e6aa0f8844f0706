#include "camimu/analysis/rotation_agreement.hpp"

#include <algorithm>
#include <cmath>

#include "camimu/core/robust_stats.hpp"
#include "camimu/core/units.hpp"
#include "camimu/lie/so3.hpp"

namespace camimu {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

constexpr double kNoiseFloors = 20.0;  // window rotation >= 20 x noise: noise <= 5 % of it
constexpr size_t kMinWindows = 10;

struct WindowStats {
  size_t count = 0;
  double median_rotation = 0, median_residual = 0, median_imu_rotation = 0, median_duration = 0;
};

// Non-overlapping windows of w chained intervals.
WindowStats windows_of(const IntervalSet& set, const std::vector<StampedPose>& poses, const Step1State& x, size_t w) {
  const Matrix3d R = x.q_imu_cam.normalized().toRotationMatrix();
  std::vector<double> rot, res, imu_rot, dur;
  const size_t n = set.rotation.size();
  for (size_t k = 0; k + w <= n;) {
    bool chained = true;
    for (size_t m = k + 1; m < k + w && chained; ++m) chained = set.pose_i[m] == set.pose_j[m - 1];
    if (!chained) {
      ++k;
      continue;
    }
    Matrix3d dR = Matrix3d::Identity();
    for (size_t m = k; m < k + w; ++m) {
      const RotationInterval& iv = set.rotation[m];
      dR = dR * iv.dR * lie::exp(iv.d_dR_d_bg * (x.gyro_bias_radps - iv.gyro_bias_lin_radps));
    }
    const StampedPose& a = poses[set.pose_i[k]];
    const StampedPose& b = poses[set.pose_j[k + w - 1]];
    const Matrix3d C = (a.q_world_cam.conjugate() * b.q_world_cam).toRotationMatrix();
    rot.push_back(lie::log(C).norm());
    imu_rot.push_back(lie::log(dR).norm());
    res.push_back(lie::log(dR.transpose() * R * C * R.transpose()).norm());
    dur.push_back(1e-9 * static_cast<double>(b.t_ns - a.t_ns));
    k += w;
  }
  WindowStats s;
  s.count = rot.size();
  s.median_rotation = median(rot);
  s.median_residual = median(res);
  s.median_imu_rotation = median(imu_rot);
  s.median_duration = median(dur);
  return s;
}

}  // namespace

RotationAgreement rotation_agreement(const IntervalSet& set, const std::vector<StampedPose>& poses, const Step1State& x,
                                     double sigma_c, double gyro_density) {
  RotationAgreement out;
  out.limit = kMaxRotationExcessRatio;
  if (set.rotation.empty()) return out;
  auto floor_of = [&](double T) { return std::sqrt(3.0 * (2 * sigma_c * sigma_c + gyro_density * gyro_density * T)); };
  WindowStats chosen;
  size_t chosen_w = 0;
  for (size_t w = 1;;) {
    const WindowStats s = windows_of(set, poses, x, w);
    if (s.count < kMinWindows) break;
    if (chosen_w > 0 && s.median_rotation > kPi / 2) break;  // keep the last window below 90 deg
    chosen = s;
    chosen_w = w;
    if (s.median_rotation >= kNoiseFloors * floor_of(s.median_duration)) break;
    w = w < 4 ? w + 1 : w + w / 2;  // 1, 2, 3, 4, 6, 9, 13, ...
  }
  if (chosen_w == 0) return out;
  out.window_intervals = chosen_w;
  out.window_s = chosen.median_duration;
  out.windows = chosen.count;
  // The median of the norm of a 3-D Gaussian with per-axis sigma s is 1.538 s; floor_of() is the
  // rms norm sqrt(3) s, so the median floor is 1.538 / sqrt(3) of it.
  const double floor_rad = floor_of(chosen.median_duration) * 1.538 / std::sqrt(3.0);
  out.noise_floor_deg = floor_rad * kRadToDeg;
  out.median_rotation_deg = chosen.median_rotation * kRadToDeg;
  out.median_residual_deg = chosen.median_residual * kRadToDeg;
  out.excess_ratio =
      chosen.median_rotation > 0 ? std::max(0.0, chosen.median_residual - floor_rad) / chosen.median_rotation : 0.0;
  out.residual_ratio = chosen.median_rotation > 0 ? chosen.median_residual / chosen.median_rotation : 0.0;
  out.norm_ratio = chosen.median_rotation > 0 ? chosen.median_imu_rotation / chosen.median_rotation : 0.0;
  out.agree = out.excess_ratio <= kMaxRotationExcessRatio;
  return out;
}

}  // namespace camimu
