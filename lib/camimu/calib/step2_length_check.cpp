// Step 2's length check (step2_solve.hpp).
//
// The chosen row length minimises a predicted error (step2_interval.hpp), and that prediction sees
// only noise. A pose source whose errors follow the motion (VIO and SLAM estimates: their own
// extrinsic error, lag, smoothing) gives a lever arm that depends on the row length, which no
// sigma of one solve can show: on MH_01's and V2_01's stereo VIO the lever arm moves by 27 mm
// between 0.05 s and 0.1 s rows, against sigmas of 2-3 mm, while ground truth and motion capture
// move by about their sigmas (MH_01 ground truth: 0.4 mm against 0.6-0.8 mm). So step 2 is solved again at the candidate lengths next to the
// chosen one (the previous and the next in the table), with R_imu_cam, the gyro bias and the offset
// held at the solution; analysis/sigma_widening.hpp turns the spread into an uncertainty.
//
// Rows are composed from the consecutive preintegrations (composed_intervals.hpp), on one chain
// (rows start every n poses, weight 1): measured against up to 4 chains on the 26 cases of
// tools/any_rig/cases.py, one chain changed no sigma's coverage and costs a quarter (1 h at
// 1 kHz / 30 Hz: ~0.5 s for the two neighbours instead of ~1.8 s). Then, as the rounds do,
// least squares and a robust solve from the solution, the variance component re-estimated after
// each (a robust solve alone stops near its start: Huber's reweighting crawls, and on V2_01's
// stereo VIO it ended 9 mm short of where least squares first takes it).
#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "camimu/calib/composed_intervals.hpp"
#include "camimu/calib/step2_solve.hpp"
#include "camimu/core/log.hpp"

namespace camimu {

using Eigen::Vector3d;

namespace {

// The solution and row set of the main solve, put back after each neighbour.
struct SavedSolve {
  SolverOptions options;
  size_t stride = 1, chains = 1;
  IntervalSet strided;
  std::vector<TranslationInterval> iv;
  Vector3d p_bc, u, ba;
  double log_scale = 0;
  std::vector<Vector3d> v;
  bool robust = false;
};

void restore_solution(Step2Solve& s, const SavedSolve& saved) {
  s.p_bc = saved.p_bc;
  s.u = saved.u;
  s.ba = saved.ba;
  s.log_scale[0] = saved.log_scale;
  s.v = saved.v;
}

// Rows over n poses on one chain, least squares then robust from the solution; false when too
// few rows remain or the information is singular. Leaves s at the neighbour's solution.
bool solve_at_length(Step2Solve& s, const SavedSolve& saved, size_t n, NeighbourLength& nb) {
  s.options = saved.options;
  s.options.joint_refinement = false;
  s.stride = n;
  s.chains = 1;
  s.options.step2_overlap = static_cast<int>(s.chains);
  s.strided = n > 1 ? compose_intervals(s.consecutive, n, s.chains, s.options.num_threads) : IntervalSet{};
  const double scale = std::exp(saved.log_scale);
  s.iv = make_translation_intervals(s.set(), s.poses, s.options, scale);
  if (s.iv.size() < 20) return false;
  restore_solution(s, saved);
  for (const bool robust : {false, true}) {
    s.robust = robust;
    {
      const std::unique_ptr<Step2Problem> reduced = build_step2_problem(s, s.iv, &s.v);
      ceres::Solver::Summary summary;
      ceres::Solve(round_solver_options(s.options, robust), reduced->problem.get(), &summary);
    }
    if (s.options.estimate_noise_scale && rescale_translation_noise(s))
      s.iv = make_translation_intervals(s.set(), s.poses, s.options, std::exp(s.log_scale[0]));
  }
  const std::vector<GlobalBlock> global = step2_global_blocks(s);
  const Information info = information_of(s, global, s.iv, s.v, nullptr);
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(info.H);
  if (ldlt.info() != Eigen::Success || !(ldlt.vectorD().array() > 0).all()) return false;
  const Eigen::MatrixXd C = ldlt.solve(Eigen::MatrixXd::Identity(info.H.rows(), info.H.cols()));
  auto variance = [&](const std::string& name) {
    const auto it = std::find(info.names.begin(), info.names.end(), name);
    const Eigen::Index k = it - info.names.begin();
    return it == info.names.end() ? 0.0 : std::max(0.0, C(k, k));
  };
  nb.poses_per_interval = n;
  nb.p_imu_cam_m = s.p_bc;
  nb.sigma_p_m = Vector3d(std::sqrt(variance("translation_m.x")), std::sqrt(variance("translation_m.y")),
                          std::sqrt(variance("translation_m.z")));
  nb.scale = std::exp(s.log_scale[0]);
  nb.sigma_scale = s.options.free_scale ? nb.scale * std::sqrt(variance("log_scale")) : 0.0;
  return true;
}

}  // namespace

void check_neighbour_lengths(Step2Solve& s, Step2Result& out) {
  Step2Interval& chosen = out.interval;
  if (chosen.configured || chosen.candidates.empty() || s.options.fix_translation) return;
  size_t at = chosen.candidates.size();
  for (size_t k = 0; k < chosen.candidates.size(); ++k)
    if (chosen.candidates[k].poses_per_interval == chosen.poses_per_interval) at = k;
  if (at == chosen.candidates.size()) return;
  SavedSolve saved{s.options,      s.stride, s.chains, std::move(s.strided), std::move(s.iv), s.p_bc, s.u, s.ba,
                   s.log_scale[0], s.v,      s.robust};
  for (const size_t k : {at - 1, at + 1}) {  // at - 1 wraps past the end when at = 0
    if (k >= chosen.candidates.size()) continue;
    NeighbourLength nb;
    nb.length_s = chosen.candidates[k].length_s;
    if (solve_at_length(s, saved, chosen.candidates[k].poses_per_interval, nb)) chosen.neighbours.push_back(nb);
    else log::debug("step 2 length check: no solve at " + std::to_string(nb.length_s) + " s");
  }
  s.options = saved.options;
  s.stride = saved.stride;
  s.chains = saved.chains;
  s.strided = std::move(saved.strided);
  s.iv = std::move(saved.iv);
  s.robust = saved.robust;
  restore_solution(s, saved);
  s.clock.lap("length check");
}

}  // namespace camimu
