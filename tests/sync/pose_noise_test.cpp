// sync/pose_noise.hpp: the trajectory's own noise, and its glitch poses.
#include <gtest/gtest.h>

#include <random>

#include "camimu/lie/so3.hpp"
#include "camimu/sync/pose_noise.hpp"

namespace camimu {
namespace {

// A smooth hand-held-like trajectory at `rate_hz` with white noise of the given per-axis sigmas.
std::vector<StampedPose> noisy_trajectory(double rate_hz, double rot_sigma_rad, double pos_sigma_m, uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  std::vector<StampedPose> out;
  for (int k = 0; k < static_cast<int>(60 * rate_hz); ++k) {
    const double t = k / rate_hz;
    StampedPose p;
    p.t_ns = static_cast<int64_t>(std::llround(t * 1e9));
    const Eigen::Vector3d phi(0.6 * std::sin(1.7 * t), 0.5 * std::sin(2.2 * t + 1), 0.9 * std::sin(2.8 * t + 2));
    const Eigen::Vector3d e(n(rng), n(rng), n(rng));
    p.q_world_cam = lie::exp_q(phi) * lie::exp_q(rot_sigma_rad * e);
    p.p_world_cam = Eigen::Vector3d(0.8 * std::sin(1.1 * t), 0.7 * std::sin(1.4 * t), 0.4 * std::sin(1.6 * t)) +
                    pos_sigma_m * Eigen::Vector3d(n(rng), n(rng), n(rng));
    out.push_back(p);
  }
  return out;
}

// At 120 Hz the motion's fourth difference is far below the noise: the estimate is within the
// sampling error of a median over ~7000 runs (a few %); 15 % leaves room for the motion leak.
TEST(PoseNoise, RecoversWhiteNoiseAtMocapRates) {
  const auto poses = noisy_trajectory(120, 0.05 * M_PI / 180, 0.0005, 1);
  const PoseNoise n = estimate_pose_noise(poses);
  EXPECT_NEAR(n.rotation_noise_rad, 0.05 * M_PI / 180, 0.15 * 0.05 * M_PI / 180);
  EXPECT_NEAR(n.position_noise, 0.0005, 0.15 * 0.0005);
  EXPECT_GT(n.runs_used, 7000u);
}

// A 30 Hz trajectory with single-pose glitches (7 deg, 0.3 m) at kGlitchPoses. (Two consecutive
// poses with the same jump look like a two-frame plateau to the neighbour test and stay; the
// robust loss handles them.)
const std::vector<size_t> kGlitchPoses = {100, 500, 900, 1300, 1700};
std::vector<StampedPose> glitched_trajectory() {
  std::vector<StampedPose> poses = noisy_trajectory(30, 0.1 * M_PI / 180, 0.001, 2);
  for (size_t k : kGlitchPoses) {
    poses[k].q_world_cam = poses[k].q_world_cam * lie::exp_q(Eigen::Vector3d(0.1, -0.12, 0.05));
    poses[k].p_world_cam += Eigen::Vector3d(0.2, 0.1, -0.2);
  }
  return poses;
}

TEST(PoseNoise, FindsExactlyTheGlitches) {
  const std::vector<StampedPose> poses = glitched_trajectory();
  const std::vector<size_t>& glitches = kGlitchPoses;
  const PoseGlitches g = remove_pose_glitches(poses);
  EXPECT_EQ(g.removed, glitches);
  EXPECT_EQ(g.kept.size(), poses.size() - glitches.size());
}

// Glitches next to one or two dropped frames are judged too (a glitch in ten sits next to a drop
// when 5 % of the frames are dropped): the same glitches, the frame after each (or the two after
// it) missing.
TEST(PoseNoise, FindsGlitchesNextToDroppedFrames) {
  for (size_t missing : {1u, 2u}) {
    const std::vector<StampedPose> poses = glitched_trajectory();
    const std::vector<size_t>& at = kGlitchPoses;
    std::vector<StampedPose> dropped;
    std::vector<size_t> glitches;
    for (size_t k = 0; k < poses.size(); ++k) {
      bool skip = false;
      for (size_t g : at) skip = skip || (k > g && k <= g + missing);
      if (skip) continue;
      for (size_t g : at)
        if (k == g) glitches.push_back(dropped.size());
      dropped.push_back(poses[k]);
    }
    EXPECT_EQ(remove_pose_glitches(dropped).removed, glitches) << missing << " frame(s) missing";
  }
}

TEST(PoseNoise, CleanTrajectoryKeepsEveryPose) {
  for (double rate : {20.0, 120.0}) {
    const PoseGlitches g = remove_pose_glitches(noisy_trajectory(rate, 0.02 * M_PI / 180, 0.0005, 3));
    EXPECT_TRUE(g.removed.empty()) << rate << " Hz: " << g.removed.size() << " removed";
  }
}

// A pose next to a 1 s gap is never judged (interpolation across the gap says nothing).
TEST(PoseNoise, GapNeighboursAreNotGlitches) {
  std::vector<StampedPose> poses = noisy_trajectory(30, 0.02 * M_PI / 180, 0.0005, 4);
  std::vector<StampedPose> gapped;
  for (size_t k = 0; k < poses.size(); ++k)
    if (k < 600 || k >= 630) gapped.push_back(poses[k]);
  EXPECT_TRUE(remove_pose_glitches(gapped).removed.empty());
}

}  // namespace
}  // namespace camimu
