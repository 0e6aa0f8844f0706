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
  // The chains' first poses cut every row into pieces, from one chain phase to the next (13-pose
  // rows on 4 chains: pieces of 3, 3, 3 and 4 intervals). Each piece is composed once and shared
  // by the rows of every chain that covers it, so a row costs chains - 1 compositions instead of
  // stride - 1 (1 h at 30 Hz: 0.40 M -> 0.18 M). Composition is associative (dR, dv, dp, their
  // Jacobians and the covariance compose exactly), so grouping the products changes rounding only.
  // gap[p]: from chain phase p to the next one (cyclic; they add up to stride over one cycle).
  std::vector<size_t> gap(stride, 0);
  for (size_t p = 0; p < stride; ++p)
    if (phase[p])
      for (gap[p] = 1; !phase[(p + gap[p]) % stride];) ++gap[p];
  // piece[b]: the piece starting at pose b (null when one of its intervals is missing or
  // invalid); one interval's piece is the interval itself.
  std::vector<size_t> piece_starts;
  for (size_t b = 0; b + 1 < n_poses; ++b)
    if (phase[b % stride] && b + gap[b % stride] < n_poses) piece_starts.push_back(b);
  std::vector<const Preintegrated*> piece(n_poses, nullptr);
  std::vector<Preintegrated> composed(piece_starts.size());
  parallel_chunks(piece_starts.size(), useful_threads(num_threads, piece_starts.size()),
                  [&](size_t, size_t begin, size_t end) {
                    for (size_t r = begin; r < end; ++r) {
                      const size_t b = piece_starts[r], g = gap[b % stride];
                      size_t k = 0;
                      while (k < g && slot[b + k] != kNone) ++k;
                      if (k < g) continue;
                      if (g == 1) {
                        piece[b] = &consecutive.preintegrated[slot[b]];
                        continue;
                      }
                      Preintegrated& p = composed[r];
                      p = compose(consecutive.preintegrated[slot[b]], consecutive.preintegrated[slot[b + 1]]);
                      for (k = 2; k < g; ++k) p = compose(p, consecutive.preintegrated[slot[b + k]]);
                      if (p.valid) piece[b] = &p;
                    }
                  });
  // The rows' first poses, then one slot per row (not per pose: one chain of 19-pose rows over
  // 1 h at 30 Hz is 5.7k rows, not 108k).
  std::vector<size_t> starts;
  for (size_t i = 0; i < n; ++i)
    if (phase[i % stride] && piece[i]) starts.push_back(i);
  std::vector<Preintegrated> rows(starts.size());
  std::vector<char> kept(starts.size(), 0);
  parallel_chunks(starts.size(), useful_threads(num_threads, starts.size()), [&](size_t, size_t begin, size_t end) {
    for (size_t r = begin; r < end; ++r) {
      const size_t i = starts[r];
      Preintegrated& row = rows[r];
      row = *piece[i];
      size_t b = i + gap[i % stride];
      for (; b < i + stride && piece[b]; b += gap[b % stride]) row = compose(row, *piece[b]);
      kept[r] = b == i + stride && row.valid;
    }
  });
  // The kept rows closed up in place (a row is 1.45 KB of fixed-size matrices, which a move
  // copies: none is copied when all are kept).
  out.preintegrated = std::move(rows);
  out.pose_i.reserve(starts.size());
  out.pose_j.reserve(starts.size());
  size_t w = 0;
  for (size_t r = 0; r < starts.size(); ++r) {
    if (!kept[r]) continue;
    if (w != r) out.preintegrated[w] = std::move(out.preintegrated[r]);
    out.pose_i.push_back(starts[r]);
    out.pose_j.push_back(starts[r] + stride);
    ++w;
  }
  out.preintegrated.resize(w);
  return out;
}

IntervalSet compose_rows(const IntervalSet& consecutive, const std::vector<StampedPose>& poses, const Step1State& lin,
                         const SolverOptions& options, size_t stride, size_t chains) {
  IntervalSet out = compose_intervals(consecutive, stride, chains, options.num_threads);
  const size_t n = out.preintegrated.size();
  out.rotation.resize(n);
  parallel_chunks(n, useful_threads(options.num_threads, n), [&](size_t, size_t begin, size_t end) {
    for (size_t k = begin; k < end; ++k)
      out.rotation[k] = rotation_row(out.preintegrated[k], poses[out.pose_i[k]], poses[out.pose_j[k]], lin, options);
  });
  set_gyro_rates(out, lin.q_imu_cam);
  return out;
}

}  // namespace camimu
