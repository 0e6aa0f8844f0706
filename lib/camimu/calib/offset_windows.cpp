#include "camimu/calib/offset_windows.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace camimu {
namespace {

double seconds(int64_t t_ns) { return 1e-9 * static_cast<double>(t_ns); }

// Weighted least squares of y on the columns of X; returns chi^2 and the solution.
double weighted_fit(const Eigen::MatrixXd& X, const Eigen::VectorXd& y, const Eigen::VectorXd& w, Eigen::VectorXd& beta,
                    Eigen::MatrixXd* cov = nullptr) {
  const Eigen::MatrixXd A = X.transpose() * w.asDiagonal() * X;
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(A);
  beta = ldlt.solve(X.transpose() * w.asDiagonal() * y);
  if (cov) *cov = ldlt.solve(Eigen::MatrixXd::Identity(A.rows(), A.cols()));
  const Eigen::VectorXd r = y - X * beta;
  return r.dot(w.asDiagonal() * r);
}

// The windows as rows of the line: X = (1, t_k - t_ref), y = o_k, weights w = 1 / sigma_k^2.
struct WindowRows {
  Eigen::MatrixXd X;
  Eigen::VectorXd y, w;
};

WindowRows window_rows(const std::vector<OffsetWindow>& windows, double t_ref_s) {
  const Eigen::Index N = static_cast<Eigen::Index>(windows.size());
  WindowRows rows{Eigen::MatrixXd(N, 2), Eigen::VectorXd(N), Eigen::VectorXd(N)};
  for (Eigen::Index k = 0; k < N; ++k) {
    const OffsetWindow& win = windows[static_cast<size_t>(k)];
    rows.X(k, 0) = 1.0;
    rows.X(k, 1) = win.t_s - t_ref_s;
    rows.y(k) = win.offset_s;
    rows.w(k) = 1.0 / (win.sigma_s * win.sigma_s);
  }
  return rows;
}

// The drift's sigma from its variance var (cov(1, 1) of the fit), widened by sqrt(chi^2 / dof)
// when the windows scatter beyond their sigmas, and its significance limit: 3 sigma, or its
// Student's t equivalent (two-sided 0.27 %) when the sigma comes from the scatter.
struct DriftTest {
  bool widened = false;
  double sigma = 0.0, limit = 3.0;
};

DriftTest drift_test(double chi2, double dof, double var) {
  DriftTest test;
  test.widened = chi2 > dof;
  test.sigma = std::sqrt(var * std::max(1.0, chi2 / dof));
  test.limit = test.widened ? t_quantile(3.0, dof) : 3.0;
  return test;
}

// Leave-one-out: the drift counts as significant only when every fit without one window still
// finds it so (one window off the line, e.g. a VIO's initialisation, cannot make a drift). true
// with fewer than 4 windows (no such fit then).
bool significant_without_each(const WindowRows& rows) {
  const Eigen::Index N = rows.X.rows();
  bool significant = true;
  for (Eigen::Index skip = 0; skip < N && significant && N >= 4; ++skip) {
    Eigen::MatrixXd Xo(N - 1, 2);
    Eigen::VectorXd yo(N - 1), wo(N - 1);
    for (Eigen::Index k = 0, m = 0; k < N; ++k)
      if (k != skip) {
        Xo.row(m) = rows.X.row(k);
        yo(m) = rows.y(k);
        wo(m) = rows.w(k);
        ++m;
      }
    Eigen::VectorXd b;
    Eigen::MatrixXd c;
    const double chi2 = weighted_fit(Xo, yo, wo, b, &c);
    const DriftTest test = drift_test(chi2, static_cast<double>(N - 3), c(1, 1));
    significant = std::abs(b(1)) > test.limit * test.sigma;
  }
  return significant;
}

// The step test (header): steps between windows j - 1 and j, and steps inside window j (that
// window, a blend of the two levels, left out of both the line and the step model it is compared
// with); the best one into line.
void fit_step(const WindowRows& rows, const std::vector<OffsetWindow>& windows, OffsetLine& line) {
  const Eigen::Index N = rows.X.rows();
  double best_ratio = 0.0;
  for (int inside = 0; inside < 2; ++inside)
    for (Eigen::Index j = 2; j + inside + 2 <= N; ++j) {  // two windows or more on each side
      const Eigen::Index M = N - inside;
      Eigen::MatrixXd Xs(M, 3);
      Eigen::VectorXd ys(M), ws(M);
      for (Eigen::Index k = 0, m = 0; k < N; ++k) {
        if (inside && k == j) continue;
        Xs.row(m) << rows.X(k, 0), rows.X(k, 1), k >= j ? 1.0 : 0.0;
        ys(m) = rows.y(k);
        ws(m) = rows.w(k);
        ++m;
      }
      Eigen::VectorXd b_line, b_step;
      const double c_line = weighted_fit(Xs.leftCols(2), ys, ws, b_line);
      const double c_step = weighted_fit(Xs, ys, ws, b_step);
      const double nu = static_cast<double>(M - 3);
      if (nu < 3) continue;
      const double f = (c_line - c_step) / std::max(c_step / nu, 1e-300);
      // Bonferroni over the 2N - 3 candidate steps.
      const double t = t_quantile(normal_quantile_two_sided(1e-3 / static_cast<double>(2 * N - 3)), nu);
      if (f / (t * t) > best_ratio) {
        best_ratio = f / (t * t);
        line.step_f = f;
        line.step_f_critical = t * t;
        line.step_s = b_step(2);
        line.step_at_s = inside ? windows[static_cast<size_t>(j)].t_s
                                : 0.5 * (windows[static_cast<size_t>(j - 1)].t_s + windows[static_cast<size_t>(j)].t_s);
      }
    }
  line.step_found = best_ratio > 1.0;
}

}  // namespace

// Two-sided standard normal quantile: z with erfc(z / sqrt 2) = alpha (bisection).
double normal_quantile_two_sided(double alpha) {
  double lo = 0.0, hi = 40.0;
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (std::erfc(mid / std::sqrt(2.0)) > alpha ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

// Student's t quantile from the normal one (Cornish-Fisher to 1 / nu^2: within 2 % for nu >= 3
// at the levels used here).
double t_quantile(double z, double nu) {
  const double z3 = z * z * z, z5 = z3 * z * z;
  return z + (z3 + z) / (4 * nu) + (5 * z5 + 16 * z3 + 3 * z) / (96 * nu * nu);
}

std::vector<OffsetWindow> fit_offset_windows(const std::vector<ImuSample>& imu, const std::vector<StampedPose>& poses,
                                             const std::vector<size_t>& pose_i, const std::vector<size_t>& pose_j,
                                             const Eigen::Quaterniond& q_imu_cam, const Eigen::Vector3d& bg,
                                             double time_offset_s, const OffsetScanOptions& options,
                                             double start_drift_ppm, double t_ref_s) {
  std::vector<OffsetWindow> out;
  if (pose_i.empty() || imu.size() < 3) return out;
  const double t0 = seconds(poses[pose_i.front()].t_ns), t1 = seconds(poses[pose_j.back()].t_ns);
  const double span = t1 - t0;
  const double length = std::min(25.0, span / 6.0);
  if (!(length > 0)) return out;
  const size_t n = std::max<size_t>(1, static_cast<size_t>(std::floor(span / length)));
  const double L = span / static_cast<double>(n);
  size_t k = 0, s = 0;
  for (size_t w = 0; w < n; ++w) {
    const double a = t0 + L * static_cast<double>(w), b = w + 1 == n ? t1 + 1.0 : a + L;
    std::vector<size_t> wi, wj;
    for (; k < pose_i.size() && seconds(poses[pose_i[k]].t_ns) < b; ++k) {
      wi.push_back(pose_i[k]);
      wj.push_back(pose_j[k]);
    }
    // Minimal rows for a curvature: the scan needs half of them inside the IMU span anyway.
    if (wi.size() < 20) continue;
    // Where the window's scan starts: the offset the start drift predicts at its middle.
    const double t_mid_s = 0.5 * (seconds(poses[wi.front()].t_ns) + seconds(poses[wj.back()].t_ns));
    const double window_start_s = time_offset_s + 1e-6 * start_drift_ppm * (t_mid_s - t_ref_s);
    // The IMU samples the window's scan can reach (its offsets +- the scan's maximum width).
    const double margin = options.max_half_width_s + 1.0;
    const double from = seconds(poses[wi.front()].t_ns) + window_start_s - margin;
    const double to = seconds(poses[wj.back()].t_ns) + window_start_s + margin;
    while (s < imu.size() && seconds(imu[s].t_ns) < from) ++s;
    size_t e = s;
    while (e < imu.size() && seconds(imu[e].t_ns) <= to) ++e;
    if (e - s < 3) continue;
    const std::vector<ImuSample> part(imu.begin() + static_cast<long>(s), imu.begin() + static_cast<long>(e));
    // A narrow scan (+-4 half IMU periods, 9 + 5 evaluations) around the solution's offset, moved
    // on while its minimum lies at the edge: between windows the offset moves by far less than
    // the full scan's width, which cost 53 ms of MH_01's 0.3 s (now 10 ms).
    OffsetScanOptions narrow = options;
    narrow.seed_drift = false;  // each window measures one constant offset
    narrow.half_width_s = 4.0 * 0.5 * options.imu_period_s;
    OffsetScan scan;
    double start = window_start_s;
    for (int move = 0; move < 40; ++move) {
      scan = scan_time_offset(part, poses, wi, wj, q_imu_cam, bg, start, narrow);
      if (std::abs(scan.time_offset_s - start) < narrow.half_width_s - 0.75 * options.imu_period_s) break;
      start = scan.time_offset_s;
      if (std::abs(start - window_start_s) > options.max_half_width_s) break;  // off the IMU samples kept
    }
    if (!(scan.curvature_per_s2 > 0) || scan.intervals_inside == 0 || !std::isfinite(scan.cost_at_minimum)) continue;
    OffsetWindow win;
    win.t_s = t_mid_s;
    win.offset_s = scan.time_offset_s;
    const double v = std::max(scan.cost_at_minimum / 3.0, 1e-12);
    win.sigma_s = std::sqrt(2.0 * v / (static_cast<double>(scan.intervals_inside) * scan.curvature_per_s2));
    win.intervals = wi.size();
    out.push_back(win);
  }
  return out;
}

OffsetLine fit_offset_line(const std::vector<OffsetWindow>& windows, double t_ref_s) {
  OffsetLine line;
  line.t_ref_s = t_ref_s;
  if (windows.size() < 3) return line;
  const WindowRows rows = window_rows(windows, t_ref_s);
  Eigen::VectorXd beta;
  Eigen::MatrixXd cov;
  line.chi2 = weighted_fit(rows.X, rows.y, rows.w, beta, &cov);
  line.dof = windows.size() - 2;
  line.offset_at_ref_s = beta(0);
  line.drift = beta(1);
  const DriftTest test = drift_test(line.chi2, static_cast<double>(line.dof), cov(1, 1));
  line.widened = test.widened;
  line.drift_sigma = test.sigma;
  line.significance_limit = test.limit;
  line.valid = true;
  // Beyond the limit, and so in every fit without one window (leave-one-out).
  line.significant =
      std::abs(line.drift) > line.significance_limit * line.drift_sigma && significant_without_each(rows);
  if (windows.size() < 6) return line;  // the step test needs N - 3 >= 3 degrees of freedom
  fit_step(rows, windows, line);  // the step test (header)
  return line;
}

}  // namespace camimu
