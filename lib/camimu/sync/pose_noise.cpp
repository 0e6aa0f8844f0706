#include "camimu/sync/pose_noise.hpp"

#include <algorithm>
#include <cmath>

#include "camimu/core/robust_stats.hpp"
#include "camimu/lie/so3.hpp"

namespace camimu {
namespace {

using Eigen::Vector3d;

// chi^2 with 3 degrees of freedom exceeds this with probability 1e-6.
constexpr double kChi2Dof3P1e6 = 30.66;
constexpr int kMaxGlitchPasses = 4;

double step_s(const std::vector<StampedPose>& p, size_t k) {
  return 1e-9 * static_cast<double>(p[k + 1].t_ns - p[k].t_ns);
}

double median_step(const std::vector<StampedPose>& poses) {
  std::vector<double> d;
  d.reserve(poses.size());
  for (size_t k = 0; k + 1 < poses.size(); ++k) d.push_back(step_s(poses, k));
  return median(d);
}

struct Predictions {
  std::vector<size_t> index;  // judged poses
  std::vector<Vector3d> rotation, position;
  std::vector<double> rotation_span, position_span;  // |Log(R_{k-1}^T R_{k+1})|, |p_{k+1} - p_{k-1}|
};

// Up to two missing frames, with room for the stamps' jitter (pose_noise.hpp).
constexpr double kMaxJudgedStepMedians = 3.5;

// Prediction errors of every pose whose two neighbour steps are at most kMaxJudgedStepMedians.
Predictions predict_from_neighbours(const std::vector<StampedPose>& p, double median_dt) {
  Predictions out;
  const double max_step = kMaxJudgedStepMedians * median_dt;
  for (size_t k = 1; k + 1 < p.size(); ++k) {
    const double a = step_s(p, k - 1), b = step_s(p, k);
    if (!(a > 0 && b > 0) || a > max_step || b > max_step) continue;
    const double u = a / (a + b);
    const Eigen::Quaterniond q_pred = lie::slerp(p[k - 1].q_world_cam, p[k + 1].q_world_cam, u);
    out.index.push_back(k);
    out.rotation.push_back(lie::log_q(q_pred.conjugate() * p[k].q_world_cam));
    out.position.push_back(p[k].p_world_cam - ((1 - u) * p[k - 1].p_world_cam + u * p[k + 1].p_world_cam));
    out.rotation_span.push_back(lie::log_q(p[k - 1].q_world_cam.conjugate() * p[k + 1].q_world_cam).norm());
    out.position_span.push_back((p[k + 1].p_world_cam - p[k - 1].p_world_cam).norm());
  }
  return out;
}

}  // namespace

PoseNoise estimate_pose_noise(const std::vector<StampedPose>& poses) {
  PoseNoise out;
  out.median_step_s = median_step(poses);
  const double dt = out.median_step_s;
  std::vector<Vector3d> d4_rot, d4_pos;
  for (size_t k = 0; k + 4 < poses.size(); ++k) {
    bool regular = true;
    for (size_t i = k; i < k + 4; ++i) regular = regular && step_s(poses, i) > 0 && step_s(poses, i) <= 1.5 * dt;
    if (!regular) continue;
    Vector3d delta[4];
    for (int i = 0; i < 4; ++i)
      delta[i] = lie::log_q(poses[k + i].q_world_cam.conjugate() * poses[k + i + 1].q_world_cam);
    d4_rot.push_back(delta[3] - 3 * delta[2] + 3 * delta[1] - delta[0]);
    const auto& P = [&](size_t i) { return poses[k + i].p_world_cam; };
    d4_pos.push_back(P(4) - 4 * P(3) + 6 * P(2) - 4 * P(1) + P(0));
  }
  out.runs_used = d4_rot.size();
  if (d4_rot.empty()) return out;
  out.rotation_noise_rad = std::sqrt(robust_axis_variance(d4_rot) / 70.0);
  out.position_noise = std::sqrt(robust_axis_variance(d4_pos) / 70.0);
  return out;
}

PoseGlitches remove_pose_glitches(const std::vector<StampedPose>& poses) {
  PoseGlitches out;
  out.kept = poses;
  std::vector<size_t> original(poses.size());
  for (size_t k = 0; k < poses.size(); ++k) original[k] = k;
  for (int pass = 0; pass < kMaxGlitchPasses && out.kept.size() >= 5; ++pass) {
    const Predictions e = predict_from_neighbours(out.kept, median_step(out.kept));
    if (e.index.size() < 5) break;
    const double lim_rot2 = kChi2Dof3P1e6 * robust_axis_variance(e.rotation);
    const double lim_pos2 = kChi2Dof3P1e6 * robust_axis_variance(e.position);
    out.rotation_threshold_rad = std::sqrt(lim_rot2);
    out.position_threshold = std::sqrt(lim_pos2);
    // Exceedance (|e|^2 over its limit) of each flagged pose; the largest of each run is removed.
    std::vector<double> excess(out.kept.size(), 0.0);
    for (size_t m = 0; m < e.index.size(); ++m) {
      const double er2 = e.rotation[m].squaredNorm(), ep2 = e.position[m].squaredNorm();
      const bool rot = lim_rot2 > 0 && er2 > lim_rot2 && er2 > std::pow(e.rotation_span[m], 2);
      const bool pos = lim_pos2 > 0 && ep2 > lim_pos2 && ep2 > std::pow(e.position_span[m], 2);
      const double x = std::max(rot ? er2 / lim_rot2 : 0.0, pos ? ep2 / lim_pos2 : 0.0);
      if (x > 1) excess[e.index[m]] = x;
    }
    std::vector<char> drop(out.kept.size(), 0);
    bool any = false;
    for (size_t k = 0; k < excess.size();) {
      if (excess[k] == 0) {
        ++k;
        continue;
      }
      size_t best = k;
      for (; k < excess.size() && excess[k] > 0; ++k)
        if (excess[k] > excess[best]) best = k;
      drop[best] = 1;
      any = true;
    }
    if (!any) break;
    std::vector<StampedPose> next;
    std::vector<size_t> next_original;
    for (size_t k = 0; k < out.kept.size(); ++k) {
      if (drop[k]) {
        out.removed.push_back(original[k]);
        continue;
      }
      next.push_back(out.kept[k]);
      next_original.push_back(original[k]);
    }
    out.kept = std::move(next);
    original = std::move(next_original);
  }
  std::sort(out.removed.begin(), out.removed.end());
  for (size_t k : out.removed)
    out.removed_t_s.push_back(1e-9 * static_cast<double>(poses[k].t_ns - poses.front().t_ns));
  return out;
}

}  // namespace camimu
