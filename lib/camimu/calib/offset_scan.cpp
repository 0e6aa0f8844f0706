#include "camimu/calib/offset_scan.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>

#include "camimu/core/parallel.hpp"
#include "camimu/core/robust_stats.hpp"
#include "camimu/core/units.hpp"
#include "camimu/imu/gyro_orientation.hpp"
#include "camimu/imu/preintegration.hpp"
#include "camimu/lie/so3.hpp"

namespace camimu {
namespace {

using Eigen::Matrix3d;
using Eigen::Quaterniond;
using Eigen::Vector3d;

constexpr size_t kMaxScanIntervals = 1000;
// Runs of the drift seed: a line through 8 points leaves 6 degrees of freedom for its scatter;
// each run keeps over 100 of the scan's intervals on a recording of 1000 or more.
constexpr size_t kDriftSeedSegments = 8;

// The sample step holding t inside the span (t_ns(i) <= t < t_ns(i + 1)), found from a guess by a
// short walk (the scan's guesses are the step at zero shift plus the shift in median IMU periods:
// right or one off on a regular stream), else by find_sample's bisection.
size_t step_holding(const GyroOrientation& g, int64_t t, long guess) {
  const long last = static_cast<long>(g.size()) - 1;
  long i = std::clamp(guess, 0L, last);
  for (int walk = 0; walk < 4; ++walk) {
    if (g.t_ns(static_cast<size_t>(i)) > t) --i;
    else if (i < last && g.t_ns(static_cast<size_t>(i) + 1) <= t) ++i;
    else return static_cast<size_t>(i);
  }
  return find_sample(*g.imu, t);
}

// Gamma(t) (constant rate within the sample step), or false outside the IMU span; `guess` as in
// step_holding.
bool orientation_at(const GyroOrientation& g, int64_t t, Quaterniond& q, size_t& index, long guess) {
  if (t < g.t_ns(0) || t > g.t_ns(g.size() - 1)) return false;
  const size_t i = step_holding(g, t, guess);
  index = i;
  if (i + 1 >= g.size()) {
    q = g.gamma.back();
    return true;
  }
  const double u = static_cast<double>(t - g.t_ns(i)) / static_cast<double>(g.t_ns(i + 1) - g.t_ns(i));
  q = g.gamma[i] * lie::exp_q(u * g.step_phi(i));
  return true;
}

// The grid (header): the half width, the coarse pass's step and the fine one.
struct ScanGrid {
  double half = 0, coarse = 0, fine = 0;
};

ScanGrid scan_grid(const std::vector<StampedPose>& poses, const std::vector<size_t>& pose_i,
                   const std::vector<size_t>& pose_j, const OffsetScanOptions& o) {
  const double imu_period_s = o.imu_period_s;
  std::vector<double> pose_steps;
  for (size_t k = 0; k < pose_i.size(); ++k)
    pose_steps.push_back(1e-9 * static_cast<double>(poses[pose_j[k]].t_ns - poses[pose_i[k]].t_ns));
  const double pose_step_s = median(pose_steps);
  ScanGrid grid;
  grid.half = o.half_width_s > 0
                  ? o.half_width_s
                  : std::min(o.max_half_width_s, std::max({3 * pose_step_s, 3 * imu_period_s, o.min_half_width_s}));
  grid.fine = 0.5 * imu_period_s;
  grid.coarse = std::max(grid.fine, grid.half / 30.0);
  return grid;
}

// The intervals that enter F (at most kMaxScanIntervals, evenly spread), built once and read only
// while grid points are scored on several threads.
struct ScanIntervals {
  std::vector<int64_t> t_i_ns, t_j_ns;  // the used intervals' end stamps
  std::vector<long> step_i, step_j;     // the sample steps holding each used interval's ends at zero shift
  std::vector<Quaterniond> cam;         // R C_k R^T
  std::vector<double> inv_s2;           // 1 / s_k^2
  // The drift seed's runs (0 without a seed): consecutive used intervals, each interval's run,
  // the runs' sizes and their mean stamps from the reference.
  size_t runs = 0;
  std::vector<size_t> run_of, run_size;
  std::vector<double> run_tau_s;
};

ScanIntervals scan_intervals(const GyroOrientation& g, const std::vector<StampedPose>& poses,
                             const std::vector<size_t>& pose_i, const std::vector<size_t>& pose_j,
                             const Quaterniond& q_imu_cam, const OffsetScanOptions& o) {
  ScanIntervals iv;
  // The camera side of each (subsampled) interval, in the IMU frame: R C_k R^T, and its weight.
  const Matrix3d R = q_imu_cam.normalized().toRotationMatrix();
  const size_t stride = std::max<size_t>(1, pose_i.size() / kMaxScanIntervals);
  for (size_t k = 0; k < pose_i.size(); k += stride) {
    const StampedPose& a = poses[pose_i[k]];
    const StampedPose& b = poses[pose_j[k]];
    iv.t_i_ns.push_back(a.t_ns);
    iv.t_j_ns.push_back(b.t_ns);
    iv.step_i.push_back(static_cast<long>(find_sample(*g.imu, a.t_ns)));
    iv.step_j.push_back(static_cast<long>(find_sample(*g.imu, b.t_ns)));
    iv.cam.push_back(Quaterniond(R * (a.q_world_cam.conjugate() * b.q_world_cam).toRotationMatrix() * R.transpose()));
    const double dt = 1e-9 * static_cast<double>(b.t_ns - a.t_ns);
    iv.inv_s2.push_back(1.0 / (2 * o.camera_rotation_noise_rad * o.camera_rotation_noise_rad +
                               o.gyro_noise_density_radps_sqrthz * o.gyro_noise_density_radps_sqrthz * dt));
  }
  // The drift seed's runs: consecutive used intervals, and their mean stamps from the reference.
  const size_t used = iv.t_i_ns.size();
  iv.runs = o.seed_drift && used >= 4 * kDriftSeedSegments ? kDriftSeedSegments : 0;
  iv.run_of.assign(used, 0);
  iv.run_tau_s.assign(iv.runs, 0.0);
  iv.run_size.assign(iv.runs, 0);
  for (size_t m = 0; m < used && iv.runs > 0; ++m) {
    const size_t run = m * iv.runs / used;
    iv.run_of[m] = run;
    iv.run_tau_s[run] += 0.5e-9 * static_cast<double>(iv.t_i_ns[m] + iv.t_j_ns[m] - 2 * o.time_reference_ns);
    ++iv.run_size[run];
  }
  for (size_t run = 0; run < iv.runs; ++run) iv.run_tau_s[run] /= static_cast<double>(iv.run_size[run]);
  return iv;
}

// F(d) and the intervals inside, from the read-only data above (so grid points can be scored
// on several threads; the memo maps are written by the caller's thread only).
// The runs' own F (as F, over each run; +inf when fewer than half its intervals are inside) into
// run_cost when given.
std::pair<double, size_t> scan_cost(const GyroOrientation& g, const ScanIntervals& iv, const OffsetScanOptions& o,
                                    double d, double* run_cost) {
  const double c2 = o.loss_scale * o.loss_scale;
  const int64_t d_ns = static_cast<int64_t>(std::llround(d * 1e9));
  const long shift = std::lround(d / o.imu_period_s);
  const size_t runs = iv.runs, used = iv.t_i_ns.size();
  double sum = 0;
  size_t n = 0;
  std::array<double, kDriftSeedSegments> run_sum{};  // runs <= kDriftSeedSegments: no allocation per point
  std::array<size_t, kDriftSeedSegments> run_n{};
  for (size_t m = 0; m < used; ++m) {
    Quaterniond qa, qb;
    size_t ia = 0, ib = 0;
    if (!orientation_at(g, iv.t_i_ns[m] + d_ns, qa, ia, iv.step_i[m] + shift) ||
        !orientation_at(g, iv.t_j_ns[m] + d_ns, qb, ib, iv.step_j[m] + shift))
      continue;
    if (g.gaps_before(ib) != g.gaps_before(ia)) continue;
    const double s = lie::log_q((qa.conjugate() * qb).conjugate() * iv.cam[m]).squaredNorm() * iv.inv_s2[m];
    const double rho = s <= c2 ? s : 2 * o.loss_scale * std::sqrt(s) - c2;  // Huber: rho(s) for |r| = sqrt(s)
    sum += rho;
    ++n;
    if (run_cost) run_sum[iv.run_of[m]] += rho, ++run_n[iv.run_of[m]];
  }
  for (size_t run = 0; run_cost && run < runs; ++run)
    run_cost[run] = 2 * run_n[run] >= iv.run_size[run] && run_n[run] > 0
                        ? run_sum[run] / static_cast<double>(run_n[run])
                        : HUGE_VAL;
  const double value = 2 * n >= used && n > 0 ? sum / static_cast<double>(n) : HUGE_VAL;
  return std::make_pair(value, n);
}

// The grid points `todo` scored in parallel chunks (values identical for any thread count); with
// `run_costs`, each point's runs' F as row i of iv.runs values.
std::vector<std::pair<double, size_t>> score_points(const GyroOrientation& g, const ScanIntervals& iv,
                                                    const OffsetScanOptions& o, const std::vector<double>& todo,
                                                    std::vector<double>* run_costs) {
  std::vector<std::pair<double, size_t>> scored(todo.size());
  if (run_costs) run_costs->assign(todo.size() * iv.runs, HUGE_VAL);
  parallel_chunks(todo.size(), useful_threads(o.num_threads, todo.size(), 8), [&](size_t, size_t b, size_t e) {
    for (size_t i = b; i < e; ++i)
      scored[i] = scan_cost(g, iv, o, todo[i], run_costs ? run_costs->data() + i * iv.runs : nullptr);
  });
  return scored;
}

// The drift seed (header) from the runs' F over the coarse grid (row j: the grid point from + j
// step): each run's bracketed minimum, refined by a parabola, then the least-squares line
// d = d0 + kappa tau through them, with sigma(kappa)^2 = s^2 / sum (tau - mean tau)^2 and s^2 the
// residuals' sum of squares over n - 2.
void seed_drift_from_runs(const std::vector<double>& run_costs, size_t runs, const std::vector<double>& run_tau_s,
                          double from, double step, OffsetScan& out) {
  const size_t points = run_costs.size() / runs;
  std::vector<double> tau, offset;
  for (size_t run = 0; run < runs; ++run) {
    auto f = [&](size_t j) { return run_costs[j * runs + run]; };
    size_t best = 0;
    for (size_t j = 1; j < points; ++j)
      if (f(j) < f(best)) best = j;
    if (best == 0 || best + 1 >= points || !std::isfinite(f(best - 1)) || !std::isfinite(f(best + 1))) continue;
    const double fm = f(best - 1), f0 = f(best), fp = f(best + 1), curvature = fm - 2 * f0 + fp;
    if (!(curvature > 0)) continue;
    tau.push_back(run_tau_s[run]);
    offset.push_back(from + step * (static_cast<double>(best) + 0.5 * (fm - fp) / curvature));
  }
  const size_t n = tau.size();
  if (n < 4) return;
  double tau_mean = 0, offset_mean = 0;
  for (size_t k = 0; k < n; ++k)
    tau_mean += tau[k] / static_cast<double>(n), offset_mean += offset[k] / static_cast<double>(n);
  double stt = 0, sto = 0;
  for (size_t k = 0; k < n; ++k)
    stt += (tau[k] - tau_mean) * (tau[k] - tau_mean), sto += (tau[k] - tau_mean) * (offset[k] - offset_mean);
  if (!(stt > 0)) return;
  const double kappa = sto / stt, d0 = offset_mean - kappa * tau_mean;
  double ss = 0;
  for (size_t k = 0; k < n; ++k) ss += std::pow(offset[k] - d0 - kappa * tau[k], 2);
  const double sigma = std::sqrt(ss / static_cast<double>(n - 2) / stt);
  const auto [lo, hi] = std::minmax_element(tau.begin(), tau.end());
  if (std::abs(kappa) <= 3 * sigma || std::abs(kappa) * (*hi - *lo) <= step) return;
  out.drift_seeded = true;
  out.drift_seed_ppm = 1e6 * kappa;
  out.drift_seed_sigma_ppm = 1e6 * sigma;
  out.seeded_time_offset_s = d0;
}

}  // namespace

OffsetScanOptions offset_scan_options(const SolverOptions& options, double imu_period_s) {
  OffsetScanOptions so;
  so.imu_period_s = imu_period_s;
  so.max_half_width_s = options.time_offset_scan_max_half_width_s;
  so.min_half_width_s = options.time_offset_scan_min_half_width_s;
  so.camera_rotation_noise_rad =
      (options.pose_rotation_noise_estimate_deg > 0 ? options.pose_rotation_noise_estimate_deg
                                                    : options.rotation_noise_deg) *
      kDegToRad;
  so.gyro_noise_density_radps_sqrthz = options.imu_noise.gyro_noise_density_radps_sqrthz;
  so.loss_scale = options.loss_scale;
  so.max_gap_periods = options.max_gap_periods;
  so.num_threads = options.num_threads;
  so.seed_drift = options.estimate_clock_drift;
  so.time_reference_ns = options.time_reference_ns;
  return so;
}

OffsetScan scan_time_offset(const std::vector<ImuSample>& imu, const std::vector<StampedPose>& poses,
                            const std::vector<size_t>& pose_i, const std::vector<size_t>& pose_j,
                            const Quaterniond& q_imu_cam, const Vector3d& bg, double start_offset_s,
                            const OffsetScanOptions& o) {
  OffsetScan out;
  out.time_offset_s = start_offset_s;
  if (imu.size() < 3 || pose_i.empty()) return out;
  const double imu_period_s = o.imu_period_s;
  if (!(imu_period_s > 0)) return out;
  const ScanGrid grid = scan_grid(poses, pose_i, pose_j, o);
  const double half = grid.half, coarse = grid.coarse, fine = grid.fine;
  out.half_width_s = half;
  out.step_s = fine;

  const GyroOrientation g =
      integrate_gyro_orientation(imu, bg, static_cast<int64_t>(o.max_gap_periods * 1e9 * imu_period_s), o.num_threads);
  const ScanIntervals iv = scan_intervals(g, poses, pose_i, pose_j, q_imu_cam, o);
  // F(d) / number of intervals inside the IMU span (so offsets that push intervals out of the
  // span are not favoured), +inf when fewer than half of them are inside.
  std::map<double, double> evaluated;
  std::map<double, size_t> inside;
  auto F = [&](double d) {
    if (auto it = evaluated.find(d); it != evaluated.end()) return it->second;
    const auto [value, n] = scan_cost(g, iv, o, d, nullptr);
    evaluated[d] = value;
    inside[d] = n;
    return value;
  };
  // The grid's points not yet scored are scored in parallel chunks (score_points), then the best
  // is taken in grid order.
  // With `run_costs`, the runs' F at every grid point (row j of runs values; the grid's points are
  // all new then: the first pass).
  auto best_on = [&](double from, double to, double step, std::vector<double>* run_costs = nullptr) {
    const long count = static_cast<long>(std::floor((to - from) / step + 1e-9));
    std::vector<double> todo;
    for (long j = 0; j <= count; ++j)
      if (const double d = from + static_cast<double>(j) * step; !evaluated.count(d)) todo.push_back(d);
    const std::vector<std::pair<double, size_t>> scored = score_points(g, iv, o, todo, run_costs);
    for (size_t i = 0; i < todo.size(); ++i) {
      evaluated[todo[i]] = scored[i].first;
      inside[todo[i]] = scored[i].second;
    }
    double best = start_offset_s, best_value = HUGE_VAL;
    for (long j = 0; j <= count; ++j) {
      const double d = from + static_cast<double>(j) * step;
      const double v = F(d);
      if (v < best_value) {
        best_value = v;
        best = d;
      }
    }
    return best;
  };
  std::vector<double> run_costs;
  const double d_coarse =
      best_on(start_offset_s - half, start_offset_s + half, coarse, iv.runs > 0 ? &run_costs : nullptr);
  if (iv.runs > 0) seed_drift_from_runs(run_costs, iv.runs, iv.run_tau_s, start_offset_s - half, coarse, out);
  const double d_fine = best_on(d_coarse - 2 * coarse, d_coarse + 2 * coarse, fine);
  const double fm = F(d_fine - fine), f0 = F(d_fine), fp = F(d_fine + fine);
  double d_best = d_fine;
  const double curvature = fm - 2 * f0 + fp;
  // The vertex only of a bracketed minimum (it then lies within half a step); a minimum at the
  // grid's edge stays there, so a caller can move the grid on (calib/offset_windows.cpp).
  if (std::isfinite(fm) && std::isfinite(fp) && curvature > 0 && f0 <= fm && f0 <= fp) {
    d_best = d_fine + 0.5 * fine * (fm - fp) / curvature;
    out.curvature_per_s2 = curvature / (fine * fine);
  }
  out.cost_at_minimum = f0;
  out.intervals_inside = inside[d_fine];
  out.time_offset_s = std::isfinite(f0) ? d_best : start_offset_s;
  out.intervals = iv.t_i_ns.size();
  return out;
}

}  // namespace camimu
