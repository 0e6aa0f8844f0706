#include "camimu/sync/time_alignment.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include <fmt/format.h>

#include "camimu/core/errors.hpp"
#include "camimu/core/fft.hpp"
#include "camimu/core/log.hpp"
#include "camimu/core/robust_stats.hpp"
#include "camimu/lie/so3.hpp"
#include "camimu/sync/pose_noise.hpp"
#include "camimu/sync/rotation_misfit.hpp"

namespace camimu {
namespace {

// The local passes' window after a whole-span search has placed the peak: +-1 s, the window of
// the earlier fixed search (so recordings whose stamps already agree are searched exactly as
// before), and far wider than any whole-span peak's error (2 bins of at most 0.1 s).
constexpr double kLocalWindowS = 1.0;
constexpr double kMaxAgreeingMisfit = 0.5;

// The rotation misfit of the chosen whole-span candidate (NaN when none or not evaluated).
double chosen_misfit(const TimeAlignment& a) {
  for (const OffsetCandidate& c : a.candidates)
    if (c.chosen) return c.rotation_misfit;
  return NAN;
}

// The math. Times are seconds: IMU times relative to the first IMU sample, camera times relative
// to the first pose; an offset d maps camera time t to IMU time t + d.
//
// Score of one offset. Camera pair k spans [s_k, e_k] with rate a_k = |Log(R_k^T R_{k+1})| / (e_k - s_k).
// With C(t) the integral of the gyro from 0 to t (trapezoid between samples, linear in between,
// constant outside the IMU span), the gyro's mean rate over the same window is
//   b_k(d) = |C(e_k + d) - C(s_k + d)| / (e_k - s_k)
// and score(d) = Pearson(a_k, b_k(d)) over the pairs with [s_k + d, e_k + d] inside the IMU span,
// -2 when fewer than max(10, N/4) of the N pairs are inside.
//
// Many offsets at once. C is resampled once, in O(IMU samples), at the uniform nodes t = i h
// (h = the search step / r, about the IMU period) and interpolated linearly between nodes; at IMU
// rate this differs from interpolating between the samples far below the gyro noise. For the
// offsets d_j = d0 + j m h, C(s_k + d_j) = lerp(C[i_k + m j], C[i_k + m j + 1], f_k) with i_k, f_k
// fixed per stamp, so one pass over the pairs with a branch-free inner loop over j accumulates
// S_b(j), S_bb(j), S_ab(j) for every offset (the end stamp of a pair is the next pair's start, so
// each stamp is interpolated once). A pair is inside the span for one contiguous range of j, so
// n(j), S_a(j), S_aa(j) come from difference arrays. Then
//   score = (S_ab - S_a S_b / n) / sqrt((S_aa - S_a^2 / n) (S_bb - S_b^2 / n)),
// with a and b shifted by the mean camera rate first so that the subtractions stay well
// conditioned. Cost O(pairs x offsets + IMU samples), not O((pairs + IMU samples) x offsets).
//
// Search: coarse grid over the window (step and pair subsample chosen in align_time), fine grid
// at the grid step around the coarse peak, parabola through the best fine value and neighbours.
//
// Whole-span search (every shift leaving a third of the shorter stream in common, whether or not
// the stamps overlap) in O(n log n). Both rates are averaged into bins of width
// D = max(coarse step, min(0.1 s, max(camera period, searched span / 32768))): the camera's
// a_k by pair midpoint, the gyro's box-filtered rate |C(t + w) - C(t - w)| / 2w (w = the median
// camera half interval) over the nodes of each bin. The binned Pearson correlation at every lag L
// (offset L D) needs S_b, S_bb, S_ab as cross-correlations (camera mask x gyro, mask x gyro^2,
// camera x gyro), done by FFT, and the camera-side sums as prefix sums. Averaging over D widens
// the correlation lobe to at least about D, so the lag lattice cannot step over the true peak. The
// five best binned peaks at least 1 s apart are then scored exactly over +-2 D at the coarse step,
// and the rotation misfit (sync/rotation_misfit.hpp) settles between them; the chosen shift's
// whole seconds become clock_offset_s unless it is within the local window of the stamps.

// Camera angular-rate norms, one per pair of consecutive poses with increasing stamps.
struct CameraRates {
  std::vector<double> start_s, end_s;  // pose stamps of the pair, seconds relative to the first pose
  std::vector<double> rate;            // |omega| rad/s
  double median_half_interval_s = 0.0;
};

// C(t) at t = i * step_s, i = 0 .. size - 1 (structure of arrays). Nodes beyond span_s hold the
// final value, and there are at least two of them, so any t in [0, span_s] interpolates in range.
struct GyroGrid {
  double step_s = 0.0;
  double span_s = 0.0;  // last IMU stamp, relative
  std::vector<double> x, y, z;
  long size() const { return static_cast<long>(x.size()); }
};

GyroGrid resample_gyro_integral(const std::vector<ImuSample>& imu, double step_s) {
  GyroGrid g;
  g.step_s = step_s;
  const int64_t t0 = imu.front().t_ns;
  g.span_s = 1e-9 * static_cast<double>(imu.back().t_ns - t0);
  const long n = static_cast<long>(std::floor(g.span_s / step_s)) + 3;
  g.x.reserve(n);
  g.y.reserve(n);
  g.z.reserve(n);
  // Samples k - 1 and k bracket the nodes t_a <= t < t_b, with the integral (a*) and (b*) at them.
  double t_a = 0.0, t_b = 0.0;
  double ax = 0, ay = 0, az = 0, bx = 0, by = 0, bz = 0;
  long i = 0;
  for (size_t k = 1; k < imu.size(); ++k) {
    t_a = t_b;
    ax = bx;
    ay = by;
    az = bz;
    t_b = 1e-9 * static_cast<double>(imu[k].t_ns - t0);
    const double half_dt = 0.5 * (t_b - t_a);
    const Eigen::Vector3d& g0 = imu[k - 1].gyro_radps;
    const Eigen::Vector3d& g1 = imu[k].gyro_radps;
    bx += half_dt * (g0.x() + g1.x());
    by += half_dt * (g0.y() + g1.y());
    bz += half_dt * (g0.z() + g1.z());
    if (!(t_b > t_a)) continue;
    const double inv_dt = 1.0 / (t_b - t_a);
    for (double t = static_cast<double>(i) * step_s; t < t_b; t = static_cast<double>(++i) * step_s) {
      const double u = (t - t_a) * inv_dt;
      g.x.push_back(ax + u * (bx - ax));
      g.y.push_back(ay + u * (by - ay));
      g.z.push_back(az + u * (bz - az));
    }
  }
  for (; i < n; ++i) {  // at and beyond the last sample
    g.x.push_back(bx);
    g.y.push_back(by);
    g.z.push_back(bz);
  }
  return g;
}

double mean_of(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? 0.0 : s / static_cast<double>(v.size());
}

// Camera rates, stamps relative to the camera's own first stamp.
CameraRates camera_rates(const std::vector<StampedPose>& poses) {
  CameraRates cam;
  const int64_t t0_cam = poses.front().t_ns;
  std::vector<double> half;
  for (size_t k = 0; k + 1 < poses.size(); ++k) {
    const double dt = 1e-9 * static_cast<double>(poses[k + 1].t_ns - poses[k].t_ns);
    if (dt <= 0) continue;
    const double angle = lie::log_q(poses[k].q_world_cam.conjugate() * poses[k + 1].q_world_cam).norm();
    cam.start_s.push_back(1e-9 * static_cast<double>(poses[k].t_ns - t0_cam));
    cam.end_s.push_back(1e-9 * static_cast<double>(poses[k + 1].t_ns - t0_cam));
    cam.rate.push_back(angle / dt);
    half.push_back(0.5 * dt);
  }
  if (cam.rate.empty()) throw CalibrationError("time alignment needs camera poses with increasing stamps");
  cam.median_half_interval_s = median(half);
  return cam;
}

// Runs of 16 consecutive pairs out of every 16 * stride, stride = floor(pairs / max_pairs): a
// uniform subsample of at most about 2 max_pairs pairs for the coarse passes (all pairs when there
// are fewer than 2 max_pairs). Runs keep most pairs sharing their stamps with a neighbour.
CameraRates coarse_subsample(const CameraRates& cam, size_t max_pairs) {
  constexpr size_t kRun = 16;
  const size_t stride = cam.rate.size() / max_pairs;
  if (stride <= 1) return cam;
  CameraRates out;
  out.median_half_interval_s = cam.median_half_interval_s;
  for (size_t k = 0; k < cam.rate.size(); ++k)
    if ((k / kRun) % stride == 0) {
      out.start_s.push_back(cam.start_s[k]);
      out.end_s.push_back(cam.end_s[k]);
      out.rate.push_back(cam.rate[k]);
    }
  return out;
}

// Pearson correlation from sums of (a, b) already shifted by a common constant; 0 when either
// side has no variance.
double pearson_from_sums(double n, double sa, double saa, double sb, double sbb, double sab) {
  const double vaa = saa - sa * sa / n, vbb = sbb - sb * sb / n;
  if (!(vaa > 0) || !(vbb > 0)) return 0.0;
  return std::clamp((sab - sa * sb / n) / std::sqrt(vaa * vbb), -1.0, 1.0);
}

struct Search {
  std::vector<double> offsets, values;
  size_t best = 0;
};

// C(t + d0 + j * m * h) for j = j0 .. j1 into (px, py, pz)[j]; t = (i + f) * h - d0.
void interpolate_offsets(const GyroGrid& grid, long i, double f, long m, long j0, long j1, double* px, double* py,
                         double* pz) {
  const double* x = grid.x.data() + i;
  const double* y = grid.y.data() + i;
  const double* z = grid.z.data() + i;
  for (long j = j0; j <= j1; ++j) {
    const long o = m * j;
    px[j] = x[o] + f * (x[o + 1] - x[o]);
    py[j] = y[o] + f * (y[o + 1] - y[o]);
    pz[j] = z[o] + f * (z[o + 1] - z[o]);
  }
}

// score(d) for d = d0 + j * m * grid.step_s, j = 0 .. count - 1 (see the math above).
// min_pair_fraction: an offset counts only when at least max(10, fraction x pairs) are inside.
Search score_offsets(const CameraRates& cam, const GyroGrid& grid, double d0, long m, long count,
                     double min_pair_fraction) {
  using Eigen::ArrayXd;
  Search s;
  if (count <= 0) return s;
  const size_t J = static_cast<size_t>(count);
  ArrayXd sb = ArrayXd::Zero(count), sbb = ArrayXd::Zero(count), sab = ArrayXd::Zero(count), b(count);
  std::vector<double> dn(J + 1, 0.0), dsa(J + 1, 0.0), dsaa(J + 1, 0.0);  // difference arrays
  // C at the start and end stamp of the current pair, per offset (the end is the next start).
  ArrayXd start_x(count), start_y(count), start_z(count), end_x(count), end_y(count), end_z(count);
  const double h = grid.step_s, stride_s = static_cast<double>(m) * h;
  const double mu = mean_of(cam.rate);
  const double u_span = grid.span_s / h;
  const long last_node = grid.size() - 1;
  // Offsets j at which node index i (and i + 1) stays on the grid.
  auto node_range = [&](long i, long& j0, long& j1) {
    j0 = i >= 0 ? 0 : (-i + m - 1) / m;
    j1 = std::min(count - 1, i + 1 > last_node ? -1 : (last_node - 1 - i) / m);
  };
  double end_t = NAN;  // stamp whose values are in end_*
  long end_j0 = 0, end_j1 = -1;
  for (size_t k = 0; k < cam.rate.size(); ++k) {
    const double u0 = (cam.start_s[k] + d0) / h, u1 = (cam.end_s[k] + d0) / h;
    const double fi0 = std::floor(u0), fi1 = std::floor(u1);
    const long i0 = static_cast<long>(fi0), i1 = static_cast<long>(fi1);
    // Inside the span: node i0 + m j >= 0 (start >= 0) and u1 + m j <= span (end inside).
    long j0 = i0 >= 0 ? 0 : (-i0 + m - 1) / m;
    long j1 = std::min(count - 1, static_cast<long>(std::floor((u_span - u1) / static_cast<double>(m))));
    while (j1 >= j0 && i1 + m * j1 + 1 > last_node) --j1;  // rounding guard
    if (j0 > j1) continue;
    long s0, s1;
    if (cam.start_s[k] == end_t) {  // the previous pair's end is this pair's start
      start_x.swap(end_x);
      start_y.swap(end_y);
      start_z.swap(end_z);
      s0 = end_j0;
      s1 = end_j1;
    } else {
      node_range(i0, s0, s1);
      interpolate_offsets(grid, i0, u0 - fi0, m, s0, s1, start_x.data(), start_y.data(), start_z.data());
    }
    node_range(i1, end_j0, end_j1);
    interpolate_offsets(grid, i1, u1 - fi1, m, end_j0, end_j1, end_x.data(), end_y.data(), end_z.data());
    end_t = cam.end_s[k];
    if (j0 < s0 || j1 > s1 || j0 < end_j0 || j1 > end_j1) continue;  // cannot happen; keeps reads in range
    const double a = cam.rate[k] - mu, inv_dt = 1.0 / (cam.end_s[k] - cam.start_s[k]);
    dn[j0] += 1.0;
    dn[j1 + 1] -= 1.0;
    dsa[j0] += a;
    dsa[j1 + 1] -= a;
    dsaa[j0] += a * a;
    dsaa[j1 + 1] -= a * a;
    const long len = j1 - j0 + 1;
    auto bk = b.segment(j0, len);
    bk = ((end_x.segment(j0, len) - start_x.segment(j0, len)).square() +
          (end_y.segment(j0, len) - start_y.segment(j0, len)).square() +
          (end_z.segment(j0, len) - start_z.segment(j0, len)).square())
                 .sqrt() *
             inv_dt -
         mu;
    sb.segment(j0, len) += bk;
    sbb.segment(j0, len) += bk.square();
    sab.segment(j0, len) += a * bk;
  }
  // Require a reasonable overlap so edge offsets with a handful of pairs do not win.
  const double min_pairs = std::max(10.0, std::floor(min_pair_fraction * static_cast<double>(cam.rate.size())));
  double n = 0, sa = 0, saa = 0;
  s.offsets.resize(J);
  s.values.resize(J);
  for (size_t j = 0; j < J; ++j) {
    n += dn[j];
    sa += dsa[j];
    saa += dsaa[j];
    s.offsets[j] = d0 + stride_s * static_cast<double>(j);
    s.values[j] = n + 0.5 < min_pairs ? -2.0 : pearson_from_sums(n, sa, saa, sb[j], sbb[j], sab[j]);
    if (s.values[j] > s.values[s.best]) s.best = j;
  }
  return s;
}

// The grid d = lo + i * step for i = 0 .. floor((hi - lo) / step), step = m * grid.step_s.
Search grid_search(const CameraRates& cam, const GyroGrid& grid, double lo, double hi, long m,
                   double min_pair_fraction) {
  const double step = static_cast<double>(m) * grid.step_s;
  return score_offsets(cam, grid, lo, m, static_cast<long>(std::floor((hi - lo) / step)) + 1, min_pair_fraction);
}

// A rate signal averaged into bins of width bin_s: value[i] (shifted by the mean camera rate) and
// weight[i] (camera: pairs in the bin; gyro: 1). Empty bins have weight 0 and value 0.
struct BinnedRates {
  std::vector<double> value, weight;
};

// Camera rates binned by pair midpoint.
BinnedRates bin_camera(const CameraRates& cam, double bin_s, double mu) {
  BinnedRates out;
  const size_t n = static_cast<size_t>(std::floor(cam.end_s.back() / bin_s)) + 1;
  out.value.assign(n, 0.0);
  out.weight.assign(n, 0.0);
  for (size_t k = 0; k < cam.rate.size(); ++k) {
    const size_t i = std::min(n - 1, static_cast<size_t>(0.5 * (cam.start_s[k] + cam.end_s[k]) / bin_s));
    out.weight[i] += 1.0;
    out.value[i] += cam.rate[k] - mu;
  }
  for (size_t i = 0; i < n; ++i)
    if (out.weight[i] > 0) out.value[i] /= out.weight[i];
  return out;
}

// The gyro's box-filtered rate |C(t + w) - C(t - w)| / 2w (w = the median camera half interval,
// rounded to whole nodes) at every node, averaged over the nodes in each bin of the IMU span.
BinnedRates bin_gyro(const GyroGrid& grid, double half_window_s, double bin_s, double mu) {
  BinnedRates out;
  const size_t n = std::max<size_t>(1, static_cast<size_t>(std::floor(grid.span_s / bin_s)));
  out.value.assign(n, 0.0);
  out.weight.assign(n, 0.0);
  const double h = grid.step_s;
  const long nodes = static_cast<long>(std::floor(grid.span_s / h));
  const long q = std::max(1L, std::lround(half_window_s / h));
  const double inv_window = 1.0 / (2.0 * static_cast<double>(q) * h);
  std::vector<double> count(n, 0.0);
  for (long i = q; i + q <= nodes; ++i) {
    const size_t b = static_cast<size_t>(static_cast<double>(i) * h / bin_s);
    if (b >= n) break;
    const double dx = grid.x[i + q] - grid.x[i - q], dy = grid.y[i + q] - grid.y[i - q];
    const double dz = grid.z[i + q] - grid.z[i - q];
    out.value[b] += std::sqrt(dx * dx + dy * dy + dz * dz) * inv_window - mu;
    count[b] += 1.0;
  }
  for (size_t i = 0; i < n; ++i)
    if (count[i] > 0) {
      out.value[i] /= count[i];
      out.weight[i] = 1.0;
    }
  return out;
}

// Pearson correlation of the binned camera rates c against the binned gyro rates g shifted by
// every lag L in [lag_lo, lag_hi] (camera bin i against gyro bin i + L), over the non-empty camera
// bins whose gyro bin exists; -2 where those hold fewer than min_pairs camera pairs or 3 bins.
// Gyro bins are all taken as non-empty (only the first and last can be), so the camera-side sums
// are prefix sums, and the three sums that involve g are cross-correlations done by FFT.
std::vector<double> binned_correlation(const BinnedRates& c, const BinnedRates& g, long lag_lo, long lag_hi,
                                       double min_pairs) {
  const size_t nc = c.value.size(), ng = g.value.size();
  std::vector<double> mask(nc, 0.0), a2(nc, 0.0), g2(ng, 0.0);
  for (size_t i = 0; i < nc; ++i) {
    mask[i] = c.weight[i] > 0 ? 1.0 : 0.0;
    a2[i] = c.value[i] * c.value[i];
  }
  for (size_t i = 0; i < ng; ++i) g2[i] = g.value[i] * g.value[i];
  const size_t n = next_power_of_two(nc + ng);
  const Spectrum f_mask = fft_of(mask, n), f_a = fft_of(c.value, n), f_g = fft_of(g.value, n), f_g2 = fft_of(g2, n);
  const std::vector<double> s_b = cross_correlation(f_mask, f_g, nc, ng);
  const std::vector<double> s_bb = cross_correlation(f_mask, f_g2, nc, ng);
  const std::vector<double> s_ab = cross_correlation(f_a, f_g, nc, ng);
  std::vector<double> p_bins(nc + 1, 0.0), p_a(nc + 1, 0.0), p_aa(nc + 1, 0.0), p_pairs(nc + 1, 0.0);
  for (size_t i = 0; i < nc; ++i) {
    p_bins[i + 1] = p_bins[i] + mask[i];
    p_a[i + 1] = p_a[i] + c.value[i];
    p_aa[i + 1] = p_aa[i] + a2[i];
    p_pairs[i + 1] = p_pairs[i] + c.weight[i];
  }
  std::vector<double> r(static_cast<size_t>(std::max(0L, lag_hi - lag_lo + 1)), -2.0);
  for (long lag = lag_lo; lag <= lag_hi; ++lag) {
    const long i_lo = std::max(0L, -lag), i_hi = std::min(static_cast<long>(nc), static_cast<long>(ng) - lag);
    if (i_hi <= i_lo) continue;
    const double bins = p_bins[i_hi] - p_bins[i_lo];
    if (bins < 3 || p_pairs[i_hi] - p_pairs[i_lo] + 0.5 < min_pairs) continue;
    const size_t q = static_cast<size_t>(lag + static_cast<long>(nc) - 1);
    r[static_cast<size_t>(lag - lag_lo)] =
        pearson_from_sums(bins, p_a[i_hi] - p_a[i_lo], p_aa[i_hi] - p_aa[i_lo], s_b[q], s_bb[q], s_ab[q]);
  }
  return r;
}

// Distinct correlation peaks of the whole-span search over relative offsets [lo, hi] (see the
// math above), best first: binned peaks at least kLocalWindowS apart (closer ones are left to the
// local passes), each scored exactly over +-2 bins at the coarse step. Empty when no lag had
// enough overlap. bin_s is the bin width used.
struct SpanPeaks {
  std::vector<Search> peaks;
  double bin_s = 0.0;
};

SpanPeaks whole_span_peaks(const CameraRates& cam, const GyroGrid& grid, double lo, double hi, long m,
                           double min_pair_fraction, size_t max_peaks) {
  SpanPeaks out;
  // Bins of about a camera period: both rates already average over it, so the correlation lobe is
  // at least that wide and the lag lattice cannot step over a peak, at a fraction of the FFT size
  // of coarse-step bins (EuRoC: 50 ms against 20 ms).
  const double coarse_step_s = static_cast<double>(m) * grid.step_s;
  const double bin_s =
      std::max(coarse_step_s, std::min(0.1, std::max(2.0 * cam.median_half_interval_s, (hi - lo) / 32768.0)));
  out.bin_s = bin_s;
  const double mu = mean_of(cam.rate);
  const BinnedRates c = bin_camera(cam, bin_s, mu);
  const BinnedRates g = bin_gyro(grid, cam.median_half_interval_s, bin_s, mu);
  const long lag_lo = std::max(1 - static_cast<long>(c.value.size()), static_cast<long>(std::ceil(lo / bin_s)));
  const long lag_hi = std::min(static_cast<long>(g.value.size()) - 1, static_cast<long>(std::floor(hi / bin_s)));
  const double min_pairs = std::max(10.0, std::floor(min_pair_fraction * static_cast<double>(cam.rate.size())));
  const std::vector<double> r = binned_correlation(c, g, lag_lo, lag_hi, min_pairs);
  // Local maxima, best first.
  std::vector<std::pair<double, long>> maxima;
  for (size_t i = 0; i < r.size(); ++i)
    if (r[i] > -2.0 && (i == 0 || r[i] >= r[i - 1]) && (i + 1 == r.size() || r[i] >= r[i + 1]))
      maxima.push_back({r[i], lag_lo + static_cast<long>(i)});
  std::sort(maxima.begin(), maxima.end(), [](const auto& x, const auto& y) { return x.first > y.first; });
  const long apart = std::max(4L, static_cast<long>(std::ceil(kLocalWindowS / bin_s)));
  std::vector<long> chosen;
  for (const auto& [value, lag] : maxima) {
    if (chosen.size() == max_peaks) break;
    if (std::any_of(chosen.begin(), chosen.end(), [&](long l) { return std::abs(l - lag) <= apart; })) continue;
    chosen.push_back(lag);
    const double centre = static_cast<double>(lag) * bin_s;
    Search s = grid_search(cam, grid, centre - 2.0 * bin_s, centre + 2.0 * bin_s, m, min_pair_fraction);
    if (!s.values.empty() && s.values[s.best] > -2.0) out.peaks.push_back(std::move(s));
  }
  std::stable_sort(out.peaks.begin(), out.peaks.end(),
                   [](const Search& x, const Search& y) { return x.values[x.best] > y.values[y.best]; });
  return out;
}
// The plotted curve: the coarse grid with the fine grid merged in, ascending, relative to base_s
// and floored at -1 (a coarse point within tol of a fine point is dropped).
void merge_curve(const Search& coarse, const Search& fine, double base_s, double tol, std::vector<double>& offsets,
                 std::vector<double>& values) {
  auto put = [&](double d, double v) {
    offsets.push_back(d - base_s);
    values.push_back(std::max(-1.0, v));
  };
  size_t f = 0;
  for (size_t i = 0; i < coarse.offsets.size(); ++i) {
    for (; f < fine.offsets.size() && fine.offsets[f] < coarse.offsets[i] + tol; ++f)
      put(fine.offsets[f], fine.values[f]);
    if (f > 0 && std::abs(fine.offsets[f - 1] - coarse.offsets[i]) < tol) continue;
    put(coarse.offsets[i], coarse.values[i]);
  }
  for (; f < fine.offsets.size(); ++f) put(fine.offsets[f], fine.values[f]);
}

// The median IMU sample step over the first 2001 samples.
double median_imu_period_s(const std::vector<ImuSample>& imu) {
  std::vector<double> steps;
  for (size_t k = 1; k < std::min<size_t>(imu.size(), 2001); ++k)
    steps.push_back(1e-9 * static_cast<double>(imu[k].t_ns - imu[k - 1].t_ns));
  return median(steps);
}

// Where the streams lie, in seconds relative to the first IMU sample. Base offset
// (relative-seconds frame): the camera's relative time + base = IMU's relative time; with the same
// clock, base = t0_cam - t0_imu. overlap_s: of [base, base + camera span] and [0, IMU span].
struct StreamOverlap {
  int64_t t0_imu = 0, t0_cam = 0;
  double base_s = 0, cam_span_s = 0, imu_span_s = 0, overlap_s = 0;
};

StreamOverlap stream_overlap(const std::vector<ImuSample>& imu, const std::vector<StampedPose>& poses,
                             const CameraRates& cam, const GyroGrid& grid) {
  StreamOverlap o;
  o.t0_imu = imu.front().t_ns;
  o.t0_cam = poses.front().t_ns;
  o.base_s = 1e-9 * static_cast<double>(o.t0_cam - o.t0_imu);
  o.cam_span_s = 0.5 * (cam.start_s.back() + cam.end_s.back());  // last pair midpoint
  o.imu_span_s = grid.span_s;
  o.overlap_s = std::min(o.base_s + o.cam_span_s, o.imu_span_s) - std::max(o.base_s, 0.0);
  return o;
}

// "camera stamps [..] s and IMU stamps [..] s overlap by .. s", for messages.
std::string describe_ranges(const std::vector<ImuSample>& imu, const std::vector<StampedPose>& poses,
                            const StreamOverlap& o) {
  return fmt::format("camera stamps [{:.3f}, {:.3f}] s and IMU stamps [{:.3f}, {:.3f}] s overlap by {:.3f} s",
                     1e-9 * static_cast<double>(o.t0_cam), 1e-9 * static_cast<double>(poses.back().t_ns),
                     1e-9 * static_cast<double>(o.t0_imu), 1e-9 * static_cast<double>(imu.back().t_ns),
                     std::max(0.0, o.overlap_s));
}

// The whole-span search (the math above) over every shift that leaves at least a third of the
// shorter stream in common, its distinct peaks settled by the rotation misfit
// (sync/rotation_misfit.hpp): among the peaks whose correlation is at least half the best one's,
// the one whose rotations agree best. The rate norms alone cannot tell a periodic motion's
// repeats apart; the rotation vectors can. Fills out.candidates (total shifts, t_imu = t_cam +
// total) and returns the chosen one's total shift; NaN when no shift had enough overlap.
double settle_whole_span(const GyroOrientation& gyro, const std::vector<StampedPose>& poses,
                         const CameraRates& coarse_cam, const GyroGrid& grid, long coarse_m, const StreamOverlap& o,
                         double min_pair_fraction, TimeAlignment& out) {
  const double min_overlap_s = std::min(o.cam_span_s, o.imu_span_s) / 3.0;
  const double lo = min_overlap_s - o.cam_span_s, hi = o.imu_span_s - min_overlap_s;
  // Five peaks: a periodic motion's neighbouring repeats, the stamps' own alignment and a spare.
  constexpr size_t kMaxPeaks = 5;
  const SpanPeaks span = whole_span_peaks(coarse_cam, grid, lo, hi, coarse_m, min_pair_fraction, kMaxPeaks);
  const double to_total_s = 1e-9 * static_cast<double>(o.t0_imu - o.t0_cam);
  out.searched_range_s = {lo + to_total_s, hi + to_total_s};
  if (span.peaks.empty()) return NAN;
  const double best_r = span.peaks.front().values[span.peaks.front().best];
  const double window_s = misfit_window_s(poses, span.bin_s, estimate_pose_noise(poses).rotation_noise_rad);
  size_t chosen = 0;
  for (size_t i = 0; i < span.peaks.size(); ++i) {
    const Search& s = span.peaks[i];
    OffsetCandidate c;
    c.total_offset_s = s.offsets[s.best] + to_total_s;
    c.correlation = s.values[s.best];
    if (c.correlation >= 0.5 * best_r && c.correlation > 0)
      c.rotation_misfit = rotation_misfit(gyro, poses, c.total_offset_s, window_s);
    out.candidates.push_back(c);
    const double m = c.rotation_misfit, m_chosen = out.candidates[chosen].rotation_misfit;
    if (std::isfinite(m) && (!std::isfinite(m_chosen) || m < m_chosen)) chosen = i;
  }
  out.candidates[chosen].chosen = true;
  return out.candidates[chosen].total_offset_s;
}

// Parabola through the best fine value y0 and its neighbours ym, yp: its vertex lies
// 1/2 (ym - yp) / (ym - 2 y0 + yp) grid steps from the best, clamped to +-1/2; 0 at the grid's
// edge or where the three are not concave.
double parabola_vertex_steps(const Search& fine) {
  const size_t b = fine.best;
  double delta = 0.0;
  if (b > 0 && b + 1 < fine.values.size()) {
    const double ym = fine.values[b - 1], y0 = fine.values[b], yp = fine.values[b + 1];
    const double den = ym - 2 * y0 + yp;
    if (den < 0) delta = std::clamp(0.5 * (ym - yp) / den, -0.5, 0.5);
  }
  return delta;
}

// The main lobe of the coarse curve: the points around the peak down to where the curve first
// drops below half the peak. second: the best coarse value outside it (-1 when every point is
// inside); half_width_s: the larger distance from the peak to the lobe's edge points.
struct Lobe {
  double second = -1.0;
  double half_width_s = 0.0;
};

Lobe main_lobe(const Search& coarse) {
  const size_t cb = coarse.best;
  size_t lo_i = cb, hi_i = cb;
  const double half = 0.5 * coarse.values[cb];
  while (lo_i > 0 && coarse.values[lo_i] > half) --lo_i;
  while (hi_i + 1 < coarse.values.size() && coarse.values[hi_i] > half) ++hi_i;
  Lobe lobe;
  for (size_t i = 0; i < coarse.values.size(); ++i)
    if (i < lo_i || i > hi_i) lobe.second = std::max(lobe.second, coarse.values[i]);
  lobe.half_width_s = std::max(coarse.offsets[cb] - coarse.offsets[lo_i], coarse.offsets[hi_i] - coarse.offsets[cb]);
  return lobe;
}

// What the passes share: the camera rates (every pair, and the coarse passes' subsample), the
// resampled gyro integral, where the streams lie, and the grid steps.
struct AlignmentInputs {
  CameraRates cam, coarse_cam;
  GyroGrid grid;
  StreamOverlap o;
  double step = 0.0;  // the fine search step
  long r = 1;         // nodes of the gyro grid per fine step
  long coarse_m = 1;  // nodes per coarse step
  double fine_half_width_s = 0.0;
  double min_pair_fraction = 0.25;
  bool thin_overlap = false;  // overlapping, by less than kMinOverlapS and half the shorter stream
};

// Streams that overlap, but by too little to calibrate, are an input problem unless the
// whole-span search finds a shift that makes them agree (stamps on clocks seconds apart).
constexpr double kMinOverlapS = 3.0;

[[noreturn]] void throw_thin_overlap(const std::vector<ImuSample>& imu, const std::vector<StampedPose>& poses,
                                     const StreamOverlap& o) {
  throw InputError(describe_ranges(imu, poses, o) + "; at least " + std::to_string(static_cast<int>(kMinOverlapS)) +
                   " s of common time are needed");
}

AlignmentInputs alignment_inputs(const std::vector<ImuSample>& imu, const std::vector<StampedPose>& poses,
                                 const TimeAlignmentOptions& options) {
  if (imu.size() < 10) throw CalibrationError("time alignment needs at least 10 IMU samples");
  if (poses.size() < 10) throw CalibrationError("time alignment needs at least 10 camera poses");
  AlignmentInputs in;
  // Work in seconds relative to the first IMU sample (doubles are exact enough over hours).
  in.cam = camera_rates(poses);
  const double imu_period_s = median_imu_period_s(imu);
  const double step = options.grid_step_s > 0 ? options.grid_step_s : imu_period_s;
  in.step = step;
  // Nodes of the resampled gyro integral: step / r, the nearest to the IMU period that divides the
  // search step (never coarser than the search step).
  in.r = std::max(1L, static_cast<long>(std::lround(step / imu_period_s)));
  in.grid = resample_gyro_integral(imu, step / static_cast<double>(in.r));

  const StreamOverlap& o = in.o = stream_overlap(imu, poses, in.cam, in.grid);
  const bool restricted = options.search_window_s > 0;
  in.thin_overlap =
      o.overlap_s > 0 && o.overlap_s < kMinOverlapS && o.overlap_s < 0.5 * std::min(o.cam_span_s, o.imu_span_s);
  if (in.thin_overlap && (restricted || !options.detect_clock_offset)) throw_thin_overlap(imu, poses, o);
  // Coarse passes step k grid steps, k = max(4, floor(w / (2 step))) with w the median camera half
  // interval: both rates are averages over the camera interval 2w, so the correlation lobe is
  // about as wide as a box's autocorrelation or wider (above half height over +-w), and the coarse
  // grid puts at least 4 points in it. The fine grid covers +-2 coarse steps around the coarse peak.
  const long coarse_k = std::max(4L, static_cast<long>(std::floor(in.cam.median_half_interval_s / (2.0 * step))));
  in.coarse_m = coarse_k * in.r;
  in.fine_half_width_s = 2.0 * static_cast<double>(coarse_k) * step;
  // Long recordings: the coarse passes score a uniform subsample of 2^15 to 2^16 pairs, whose
  // correlation differs from all pairs' by about (1 - r^2) / sqrt(2^15) < 0.006; the fine pass, and
  // so time_offset_s and peak_correlation, always use every pair.
  in.coarse_cam = coarse_subsample(in.cam, size_t{1} << 15);
  // An offset is scored only where at least a third of the shorter stream is in common; when the
  // camera is the shorter stream that is the earlier rule, a quarter of the camera pairs.
  in.min_pair_fraction = std::min(0.25, std::min(o.cam_span_s, o.imu_span_s) / (3.0 * o.cam_span_s));
  return in;
}

// Where to centre the local passes: the stamps' own alignment, or the whole-span search's shift
// (in.o.base_s moves by out.clock_offset_s). Returns the warning that the rotations agree outside
// a restricted window (warned after the local passes' own warnings), or "".
std::string place_local_window(const std::vector<ImuSample>& imu, const std::vector<StampedPose>& poses,
                               const TimeAlignmentOptions& options, AlignmentInputs& in, TimeAlignment& out) {
  StreamOverlap& o = in.o;
  const bool restricted = options.search_window_s > 0;
  const std::string ranges = describe_ranges(imu, poses, o);
  if (o.overlap_s <= 0 && !options.detect_clock_offset) throw InputError(ranges + "; the streams do not share a clock");
  const bool whole_span = options.detect_clock_offset && (!restricted || o.overlap_s <= 0);
  out.search = whole_span ? "whole_overlap" : "window";
  std::string outside_window;
  if (!options.detect_clock_offset) return outside_window;
  // Also run beside a restricted window, to say when the rotations agree outside it.
  if (o.overlap_s <= 0) log::info(ranges + ": searching the whole span for a clock-base shift");
  const double total_s =
      settle_whole_span(integrate_gyro_orientation(imu, Eigen::Vector3d::Zero(), INT64_MAX, options.num_threads), poses,
                        in.coarse_cam, in.grid, in.coarse_m, o, in.min_pair_fraction, out);
  const double best_r = out.candidates.empty() ? -2.0 : out.candidates.front().correlation;
  if (o.overlap_s <= 0 && !(best_r >= 0.3))
    throw CalibrationError(ranges + ", and no clock-base shift makes the angular rates agree");
  // Streams that overlap move off the stamps' own alignment only to a shift whose rotations
  // agree: a misfit below 1/2, halfway between agreement (0, noise aside) and unrelated
  // rotations (about 1). Measured at the true shifts of the 26 shared cases
  // (tools/any_rig/cases.py): EuRoC ground truth 0.008-0.03, EuRoC keyframes 0.05-0.08, VIO
  // 0.01-0.19, TUM-VI 0.09-0.10, phones 0.10-0.13, simulations 0.04-0.13; at the other peaks
  // TUM-VI 0.65-1.14 and the simulations' quasi-periodic motion 0.45-0.80. A spurious match
  // below 1/2 (a simulation's disjoint streams: 0.31) is refused later by step 1's rotation
  // agreement, which is judged against the noise (tests/pipeline/sim_recovery_test.cpp).
  const bool agrees = std::isfinite(total_s) && best_r >= 0.3 && chosen_misfit(out) < kMaxAgreeingMisfit;
  if (whole_span && in.thin_overlap && !agrees) throw_thin_overlap(imu, poses, o);
  if (whole_span && std::isfinite(total_s) && (o.overlap_s <= 0 || agrees)) {
    // Whole seconds go to clock_offset_s unless the shift is inside the local window around the
    // stamps' own alignment (then the search is the earlier one exactly).
    const bool near_stamps = o.overlap_s > 0 && std::abs(total_s) + 0.2 <= kLocalWindowS;
    out.clock_offset_s = near_stamps ? 0.0 : std::round(total_s);
    o.base_s += out.clock_offset_s;
    if (out.clock_offset_s != 0 && o.overlap_s > 0)
      log::info(ranges + "; the rotations agree best at t_imu = t_cam + " + std::to_string(total_s) +
                " s (whole-overlap search)");
  } else if (whole_span && o.overlap_s > 0) {
    out.warnings.push_back("no shift over the whole overlap makes the angular rates agree (best correlation " +
                           std::to_string(best_r) + "); the stamps' own alignment is searched");
  } else if (restricted && agrees && std::abs(total_s) > options.search_window_s + in.fine_half_width_s) {
    outside_window = fmt::format(
        "the camera and IMU rotations agree best at t_imu = t_cam + {:.6g} s, outside the time-offset search window "
        "(+-{:.6g} s); remove time_offset.search_window_s (--time-offset-window) to search the whole overlap",
        total_s, options.search_window_s);
    out.agreeing_shift_outside_window_s = total_s;
  }
  return outside_window;
}

// Coarse pass over the local window around in.o.base_s, then the fine grid around the coarse
// peak, then parabola refinement; fills the offset, the peak, its lobe and the curve.
void search_local_window(const AlignmentInputs& in, const TimeAlignmentOptions& options, TimeAlignment& out) {
  const bool restricted = options.search_window_s > 0;
  const double base_s = in.o.base_s, step = in.step;
  const double w = restricted ? options.search_window_s : kLocalWindowS;
  out.search_window_s = w;
  const Search coarse = grid_search(in.coarse_cam, in.grid, base_s - w, base_s + w, in.coarse_m, in.min_pair_fraction);
  if (coarse.values.empty() || coarse.values[coarse.best] <= -2.0)
    throw CalibrationError("camera and IMU stamps do not overlap enough to align them");
  const double centre = coarse.offsets[coarse.best];
  const Search fine = grid_search(in.cam, in.grid, std::max(base_s - w, centre - in.fine_half_width_s),
                                  std::min(base_s + w, centre + in.fine_half_width_s), in.r, in.min_pair_fraction);
  const size_t b = fine.best;
  const double delta = parabola_vertex_steps(fine);
  if (restricted && (coarse.best == 0 || coarse.best + 1 == coarse.values.size()))
    out.warnings.push_back("time-offset correlation peak lies at the edge of the search window (+-" +
                           std::to_string(w) + " s); widen it with time_offset.search_window_s");
  out.time_offset_s = fine.offsets[b] + delta * step - base_s;
  out.peak_correlation = fine.values[b];
  const Lobe lobe = main_lobe(coarse);
  const double second = lobe.second;
  out.second_peak_correlation = second;
  out.peak_half_width_s = lobe.half_width_s;
  out.weak_peak = out.peak_correlation < 0.5 || second > 0.9 * out.peak_correlation;
  if (out.weak_peak) {
    out.warnings.push_back(fmt::format(
        "weak or ambiguous time-offset correlation peak ({:.6g}, second {:.6g}); the time offset may be wrong",
        out.peak_correlation, second));
  }
  merge_curve(coarse, fine, base_s, 1e-3 * step, out.curve_offsets_s, out.curve_correlation);
}

}  // namespace

TimeAlignment align_time(const std::vector<ImuSample>& imu, const std::vector<StampedPose>& poses,
                         const TimeAlignmentOptions& options) {
  AlignmentInputs in = alignment_inputs(imu, poses, options);
  TimeAlignment out;
  const std::string outside_window = place_local_window(imu, poses, options, in, out);
  search_local_window(in, options, out);
  if (!outside_window.empty()) out.warnings.push_back(outside_window);
  return out;
}

}  // namespace camimu
