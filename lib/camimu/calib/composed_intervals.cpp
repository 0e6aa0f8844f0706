#include "camimu/calib/composed_intervals.hpp"

#include <algorithm>
#include <vector>

#include "camimu/core/parallel.hpp"
#include "camimu/imu/preintegration.hpp"

namespace camimu {

IntervalSet compose_intervals(const IntervalSet& consecutive, size_t stride, size_t chains, int num_threads) {
  IntervalSet out;
  const std::vector<size_t>& pi = consecutive.pose_i;
  if (pi.empty() || stride == 0) return out;
  // slot[pose] = the consecutive interval starting at that pose, or none.
  const size_t n_poses = consecutive.pose_j.back() + 1;
  constexpr size_t kNone = static_cast<size_t>(-1);
  std::vector<size_t> slot(n_poses, kNone);
  for (size_t k = 0; k < pi.size(); ++k)
    if (consecutive.pose_j[k] == pi[k] + 1) slot[pi[k]] = k;
  const std::vector<char> phase = chain_phases(stride, chains);
  const size_t n = n_poses > stride ? n_poses - stride : 0;
  // The rows' first poses, then one slot per row (not per pose: one chain of 19-pose rows over
  // 1 h at 30 Hz is 5.7k rows, not 108k).
  std::vector<size_t> starts;
  for (size_t i = 0; i < n; ++i)
    if (phase[i % stride] && slot[i] != kNone) starts.push_back(i);
  std::vector<Preintegrated> rows(starts.size());
  std::vector<char> kept(starts.size(), 0);
  parallel_chunks(starts.size(), useful_threads(num_threads, starts.size()), [&](size_t, size_t begin, size_t end) {
    for (size_t r = begin; r < end; ++r) {
      const size_t i = starts[r];
      Preintegrated& row = rows[r];
      row = consecutive.preintegrated[slot[i]];
      size_t k = 1;
      for (; k < stride && slot[i + k] != kNone; ++k) row = compose(row, consecutive.preintegrated[slot[i + k]]);
      kept[r] = k == stride && row.valid;
    }
  });
  for (size_t r = 0; r < starts.size(); ++r) {
    if (!kept[r]) continue;
    out.preintegrated.push_back(rows[r]);
    out.pose_i.push_back(starts[r]);
    out.pose_j.push_back(starts[r] + stride);
  }
  return out;
}

IntervalSet compose_rows(const IntervalSet& consecutive, const std::vector<StampedPose>& poses, const Step1State& lin,
                         const SolverOptions& options, size_t stride, size_t chains) {
  IntervalSet out = compose_intervals(consecutive, stride, chains, options.num_threads);
  out.rotation.resize(out.preintegrated.size());
  for (size_t k = 0; k < out.preintegrated.size(); ++k)
    out.rotation[k] = rotation_row(out.preintegrated[k], poses[out.pose_i[k]], poses[out.pose_j[k]], lin, options);
  set_gyro_rates(out, lin.q_imu_cam);
  return out;
}

}  // namespace camimu
