// Step 2's length check (step2_solve.hpp).
//
// The chosen row length minimises a predicted error (step2_interval.hpp), and that prediction sees
// only noise. A pose source whose errors follow the motion (VIO and SLAM estimates: their own
// extrinsic error, lag, smoothing) gives a lever arm that depends on the row length, which no
// sigma of one solve can show: on MH_01's and V2_01's stereo VIO the lever arm moves by 27 mm
// between 0.05 s and 0.1 s rows, against sigmas of 2-3 mm, while ground truth and motion capture
// move by about their sigmas (MH_01 ground truth: 0.4 mm against 0.6-0.8 mm). So step 2 is
// solved again at the candidate lengths next to the chosen one (the previous and the next in the
// table), with R_imu_cam, the gyro bias and the offset held at the solution; analysis/sigma_widening.hpp turns the spread into an uncertainty.
//
// Rows are composed from the consecutive preintegrations (composed_intervals.hpp), on one chain
// (rows start every n poses, weight 1): measured against up to 4 chains on the 26 cases of
// tools/any_rig/cases.py, one chain changed no sigma's coverage and costs a quarter (1 h at
// 1 kHz / 30 Hz: ~0.5 s for the two neighbours instead of ~1.8 s; it runs beside the finalise
// stage, see solve_step2). Then, as the rounds do, least squares and a robust solve from the
// solution, the variance component re-estimated after each (a robust solve alone stops near its start: Huber's reweighting crawls, and on V2_01's
// stereo VIO it ended 9 mm short of where least squares first takes it).
//
// The rotation-noise check (check_rotation_noise, below) solves at the chosen length the same way,
// on poses whose orientations it turns (step2_solve.hpp; docs/step2_intervals.md).
#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include "camimu/calib/composed_intervals.hpp"
#include "camimu/calib/step2_solve.hpp"
#include "camimu/core/log.hpp"
#include "camimu/lie/so3.hpp"

namespace camimu {

using Eigen::Vector3d;

void snapshot_solution(const Step2Solve& s, Step2Solve& t) {
  t.options = s.options;
  t.lin = s.lin;
  std::copy(s.q, s.q + 4, t.q);
  std::copy(s.bg, s.bg + 3, t.bg);
  t.off[0] = s.off[0];
  t.drift[0] = s.drift[0];
  t.log_scale[0] = s.log_scale[0];
  t.u = s.u;
  t.p_bc = s.p_bc;
  t.ba = s.ba;
  t.ta = s.ta;
  t.ma = s.ma;
  t.tg = s.tg;
  t.v = s.v;
}

namespace {

// Rows over n poses on one chain, least squares then robust from the solution `x0` (a snapshot);
// false when too few rows remain or the information is singular. The rows are t's own
// (t.consecutive, stride 1 to the solve: its pose pairs are i -> i + n).
bool solve_at_length(Step2Solve& t, const Step2Solve& x0, const IntervalSet& consecutive, size_t n,
                     NeighbourLength& nb) {
  snapshot_solution(x0, t);
  t.options.joint_refinement = false;
  t.stride = 1;
  t.chains = 1;
  t.options.step2_overlap = 1;
  t.consecutive = compose_intervals(consecutive, n, 1, t.options.num_threads);
  t.iv = make_translation_intervals(t.set(), t.poses, t.options, std::exp(t.log_scale[0]));
  if (t.iv.size() < 20) return false;
  for (const bool robust : {false, true}) {
    t.robust = robust;
    {
      const std::unique_ptr<Step2Problem> reduced = build_step2_problem(t, t.iv, &t.v);
      ceres::Solver::Summary summary;
      ceres::Solve(round_solver_options(t.options, robust), reduced->problem.get(), &summary);
    }
    if (t.options.estimate_noise_scale && rescale_translation_noise(t))
      t.iv = make_translation_intervals(t.set(), t.poses, t.options, std::exp(t.log_scale[0]));
  }
  const std::vector<GlobalBlock> global = step2_global_blocks(t);
  const Information info = information_of(t, global, t.iv, t.v, nullptr);
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(info.H);
  if (ldlt.info() != Eigen::Success || !(ldlt.vectorD().array() > 0).all()) return false;
  const Eigen::MatrixXd C = ldlt.solve(Eigen::MatrixXd::Identity(info.H.rows(), info.H.cols()));
  auto variance = [&](const std::string& name) {
    const auto it = std::find(info.names.begin(), info.names.end(), name);
    const Eigen::Index k = it - info.names.begin();
    return it == info.names.end() ? 0.0 : std::max(0.0, C(k, k));
  };
  nb.poses_per_interval = n;
  nb.p_imu_cam_m = t.p_bc;
  nb.sigma_p_m = Vector3d(std::sqrt(variance("translation_m.x")), std::sqrt(variance("translation_m.y")),
                          std::sqrt(variance("translation_m.z")));
  nb.scale = std::exp(t.log_scale[0]);
  nb.sigma_scale = t.options.free_scale ? nb.scale * std::sqrt(variance("log_scale")) : 0.0;
  return true;
}

}  // namespace

std::vector<NeighbourLength> check_neighbour_lengths(const Step2Solve& x0, const IntervalSet& consecutive,
                                                     const Step2Interval& chosen) {
  std::vector<NeighbourLength> out;
  if (chosen.configured || chosen.candidates.empty() || x0.options.fix_translation) return out;
  size_t at = chosen.candidates.size();
  for (size_t k = 0; k < chosen.candidates.size(); ++k)
    if (chosen.candidates[k].poses_per_interval == chosen.poses_per_interval) at = k;
  if (at == chosen.candidates.size()) return out;
  Step2Solve t(x0.imu, x0.poses, x0.step1, x0.options);  // the working state, reset for each length
  for (const size_t k : {at - 1, at + 1}) {              // at - 1 wraps past the end when at = 0
    if (k >= chosen.candidates.size()) continue;
    NeighbourLength nb;
    nb.length_s = chosen.candidates[k].length_s;
    if (solve_at_length(t, x0, consecutive, chosen.candidates[k].poses_per_interval, nb)) out.push_back(nb);
    else log::debug("step 2 length check: no solve at " + std::to_string(nb.length_s) + " s");
  }
  t.clock.lap("length check");
  return out;
}

// Why (free scale): the position rows are solved as r_p / s (translation_residual.hpp), where 1 / s
// multiplies IMU terms rotated by the noisy camera orientation R_i; gravity's share of them,
// R_i^T g dt^2 / 2, carries that noise as sigma_R |g| dt^2 / 2, against the motion's a dt^2 / 2.
// With 0.63 deg per pose and 0.11 m/s^2 of motion (tools/any_rig/promise_audit.py --hard --seed 65,
// recording 36, and 5 seeds of it) 1 / s is attenuated and the scale comes out 12 % high on average
// (up to 21 %, at 4.4 sigma, status ok); at 0.2 deg 0.4 %, at 0.9 deg 25 %. A prediction from the
// three-frame rows (no velocity rows) put it 5 times higher, so the solve itself is asked.
RotationNoiseCheck check_rotation_noise(const Step2Solve& x0, const IntervalSet& consecutive,
                                        const Step2Interval& chosen, double sigma_rad) {
  RotationNoiseCheck out;
  if (!x0.options.free_scale || x0.options.fix_translation || !(sigma_rad > 0)) return out;
  Step2Clock clock;
  std::mt19937_64 rng(0x5eed);
  std::normal_distribution<double> n01(0.0, 1.0);
  std::vector<Vector3d> d(x0.poses.size());
  for (Vector3d& e : d) e = sigma_rad * Vector3d(n01(rng), n01(rng), n01(rng));
  NeighbourLength at[3];
  for (int k = 0; k < 3; ++k) {
    std::vector<StampedPose> poses = x0.poses;
    if (k > 0)
      for (size_t i = 0; i < poses.size(); ++i)
        poses[i].q_world_cam = poses[i].q_world_cam * lie::exp_q((k == 1 ? 1.0 : -1.0) * d[i]);
    Step2Solve t(x0.imu, poses, x0.step1, x0.options);
    if (!solve_at_length(t, x0, consecutive, chosen.poses_per_interval, at[k])) return out;
  }
  clock.lap("rotation-noise check");
  out.done = true;
  out.scale_bias_rel = 0.5 * (at[1].scale + at[2].scale) / at[0].scale - 1.0;
  out.p_bias_m = 0.5 * (at[1].p_imu_cam_m + at[2].p_imu_cam_m) - at[0].p_imu_cam_m;
  return out;
}

}  // namespace camimu
