// The trajectory put on the IMU (aligned_outputs.hpp).
#include "camimu/pipeline/aligned_outputs.hpp"

#include <algorithm>
#include <cmath>

#include "camimu/lie/so3.hpp"

namespace camimu {
namespace {

struct ImuPose {
  double t_s = 0;  // IMU clock, seconds
  Eigen::Quaterniond q_world_imu;
  Eigen::Vector3d p_world_imu_m;
};

ImuPose imu_pose(const StampedPose& p, const CalibrationResult& r) {
  const Eigen::Quaterniond q_imu_cam = r.q_imu_cam.normalized();
  const Eigen::Vector3d p_imu_cam = r.p_imu_cam_m.value_or(Eigen::Vector3d::Zero());
  const Eigen::Vector3d p_cam_imu = -(q_imu_cam.conjugate() * p_imu_cam);
  ImuPose out;
  out.t_s = pose_time_on_imu_clock_s(r, p.t_ns);
  out.q_world_imu = (p.q_world_cam.normalized() * q_imu_cam.conjugate()).normalized();
  out.p_world_imu_m = r.scale * p.p_world_cam + p.q_world_cam.normalized() * p_cam_imu;
  return out;
}

double median_step_s(const std::vector<ImuPose>& poses) {
  std::vector<double> d;
  for (size_t k = 1; k < poses.size(); ++k) d.push_back(poses[k].t_s - poses[k - 1].t_s);
  if (d.empty()) return 0;
  std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2), d.end());
  return d[d.size() / 2];
}

}  // namespace

double pose_time_on_imu_clock_s(const CalibrationResult& r, int64_t t_cam_ns) {
  const double t_cam_s = 1e-9 * static_cast<double>(t_cam_ns);
  return t_cam_s + r.clock_offset_s + r.time_offset_s + 1e-6 * r.clock_drift_ppm * (t_cam_s - r.time_reference_s);
}

std::vector<AlignedPose> aligned_trajectory(const Trajectory& trajectory, const CalibrationResult& r) {
  std::vector<AlignedPose> out;
  out.reserve(trajectory.poses.size());
  for (const StampedPose& p : trajectory.poses) {
    const ImuPose q = imu_pose(p, r);
    out.push_back({q.t_s, q.p_world_imu_m, q.q_world_imu});
  }
  return out;
}

void fill_specific_force(const ImuSeries& imu, const Trajectory& trajectory, CalibrationResult& r) {
  r.specific_force = {};
  if (!r.p_imu_cam_m || !r.gravity_world_mps2 || !r.accel_bias_mps2 || imu.samples.size() < 3 ||
      trajectory.poses.size() < 3)
    return;
  // The glitch poses the run left out stay out: alignment.rejected_pose_t_s holds their stamps
  // after the first pose (the file's stamps; the drift is a parameter, the poses are never
  // re-stamped), matched within 1 us, far below any pose period.
  const std::vector<double>& rejected = r.alignment.rejected_pose_t_s;
  std::vector<ImuPose> poses;
  poses.reserve(trajectory.poses.size());
  size_t next_rejected = 0;
  for (const StampedPose& p : trajectory.poses) {
    const double after_first_s = 1e-9 * static_cast<double>(p.t_ns - trajectory.poses.front().t_ns);
    while (next_rejected < rejected.size() && rejected[next_rejected] < after_first_s - 1e-6) ++next_rejected;
    if (next_rejected < rejected.size() && std::abs(rejected[next_rejected] - after_first_s) <= 1e-6) continue;
    poses.push_back(imu_pose(p, r));
  }
  if (poses.size() < 3) return;
  const double step_s = median_step_s(poses);
  if (!(step_s > 0)) return;
  const size_t m = std::max<size_t>(1, static_cast<size_t>(std::llround(r.step2.interval_s / step_s)));
  const size_t stride = std::max<size_t>(1, m / 2);
  const Eigen::Vector3d& t_a = r.imu_intrinsics.accel_scale_correction;
  const Eigen::Vector3d& b_a = *r.accel_bias_mps2;
  const Eigen::Vector3d& g_world = *r.gravity_world_mps2;
  const double t_first_s = 1e-9 * static_cast<double>(imu.samples.front().t_ns);
  r.specific_force.smoothing_half_width_s = static_cast<double>(m) * step_s;
  // The accelerometer in the world frame at each IMU sample inside the poses' span, once.
  std::vector<double> t_imu;
  std::vector<Eigen::Vector3d> f_world;
  size_t seg = 0;  // pose segment [seg, seg + 1] holding the current IMU sample
  for (const ImuSample& x : imu.samples) {
    const double t = 1e-9 * static_cast<double>(x.t_ns);
    if (t < poses.front().t_s || t > poses.back().t_s) continue;
    while (seg + 2 < poses.size() && poses[seg + 1].t_s < t) ++seg;
    const ImuPose &p0 = poses[seg], &p1 = poses[seg + 1];
    const double dt = p1.t_s - p0.t_s;
    const double u = dt > 0 ? std::clamp((t - p0.t_s) / dt, 0.0, 1.0) : 0.0;
    t_imu.push_back(t);
    f_world.push_back(lie::slerp(p0.q_world_imu, p1.q_world_imu, u) *
                      Eigen::Vector3d(t_a.cwiseProduct(x.accel_mps2 - b_a)));
  }
  size_t s = 0;  // first IMU sample at or after the window's start (the windows move forward)
  for (size_t k = m; k + m < poses.size(); k += stride) {
    const ImuPose &a = poses[k - m], &o = poses[k], &b = poses[k + m];
    const double hm = o.t_s - a.t_s, hp = b.t_s - o.t_s;
    // A side twice its nominal m poses long spans a gap in the poses (dropped frames): no row
    // there, the accelerometer would be rotated by an orientation slerped across the gap.
    const double nominal_s = static_cast<double>(m) * step_s;
    if (!(hm > 0 && hp > 0) || hm > 2 * nominal_s || hp > 2 * nominal_s) continue;
    const Eigen::Vector3d acc_world =
        2.0 / (hm + hp) * ((b.p_world_imu_m - o.p_world_imu_m) / hp - (o.p_world_imu_m - a.p_world_imu_m) / hm);
    // The accelerometer under the same hat weight.
    while (s < t_imu.size() && t_imu[s] < a.t_s) ++s;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    double weight = 0;
    for (size_t i = s; i < t_imu.size() && t_imu[i] <= b.t_s; ++i) {
      const double w = t_imu[i] <= o.t_s ? (t_imu[i] - a.t_s) / hm : (b.t_s - t_imu[i]) / hp;
      if (w <= 0) continue;
      sum += w * f_world[i];
      weight += w;
    }
    if (!(weight > 0)) continue;
    const Eigen::Quaterniond q_imu_world = o.q_world_imu.conjugate();
    r.specific_force.t_s.push_back(o.t_s - t_first_s);
    r.specific_force.trajectory_mps2.push_back(q_imu_world * (acc_world - g_world));
    r.specific_force.accelerometer_mps2.push_back(q_imu_world * (sum / weight));
  }
}

}  // namespace camimu
