#include "camimu/calib/step1.hpp"

#include <ceres/ceres.h>

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>

#include "camimu/calib/residual_correlation.hpp"
#include "camimu/calib/step1_problem.hpp"
#include "camimu/core/parallel.hpp"
#include "camimu/core/units.hpp"
#include "camimu/lie/so3.hpp"

namespace camimu {

using Eigen::Matrix3d;
using Eigen::Quaterniond;
using Eigen::Vector3d;

namespace {
int64_t to_ns(double s) { return static_cast<int64_t>(std::llround(s * 1e9)); }
}  // namespace

int64_t median_imu_period_ns(const std::vector<ImuSample>& imu) {
  // The median of up to ~65 k sample steps spread evenly over the recording (every step for
  // shorter ones): the gap threshold needs the typical period, not every step.
  const size_t stride = std::max<size_t>(1, imu.size() / 65536);
  std::vector<int64_t> d;
  d.reserve(imu.size() / stride + 1);
  for (size_t k = 1; k < imu.size(); k += stride) d.push_back(imu[k].t_ns - imu[k - 1].t_ns);
  if (d.empty()) return 0;
  std::nth_element(d.begin(), d.begin() + d.size() / 2, d.end());
  return d[d.size() / 2];
}

void set_gyro_rates(IntervalSet& set, const Quaterniond& q_imu_cam) {
  const Matrix3d R_t = q_imu_cam.normalized().toRotationMatrix().transpose();
  for (size_t k = 0; k < set.rotation.size(); ++k) {
    set.rotation[k].w_i_radps = R_t * set.rotation[k].omega_i_radps;
    set.rotation[k].w_j_radps = R_t * set.rotation[k].omega_j_radps;
  }
}

double max_abs_tau_s(const IntervalSet& set) {
  double m = 0;
  for (const RotationInterval& r : set.rotation) m = std::max({m, std::abs(r.tau_i_s), std::abs(r.tau_j_s)});
  return m;
}

std::vector<char> chain_phases(size_t stride, size_t chains) {
  std::vector<char> phase(stride, chains == 0 || chains >= stride ? 1 : 0);
  if (chains > 0 && chains < stride)
    for (size_t c = 0; c < chains; ++c) phase[c * stride / chains] = 1;
  return phase;
}

RotationInterval rotation_row(const Preintegrated& pre, const StampedPose& a, const StampedPose& b,
                              const Step1State& lin, const SolverOptions& options) {
  RotationInterval m;
  m.dR = pre.dR;
  m.d_dR_d_bg = pre.d_dR_d_bg;
  m.intrinsics = pre.intrinsics;
  m.gyro_bias_lin_radps = lin.gyro_bias_radps;
  m.R_cam_i_cam_j = (a.q_world_cam.conjugate() * b.q_world_cam).toRotationMatrix();
  // The linearisation offsets are whole nanoseconds of stamps; the residual measures delta from
  // the continuous ones, and the sub-nanosecond rounding is far inside its first-order range.
  m.time_offset_lin_s = lin.time_offset_s;
  m.clock_drift_lin_ppm = lin.clock_drift_ppm;
  m.tau_i_s = 1e-9 * static_cast<double>(a.t_ns - options.time_reference_ns);
  m.tau_j_s = 1e-9 * static_cast<double>(b.t_ns - options.time_reference_ns);
  // Sigma_e ~ Sigma_phiphi + 2 sigma_c^2 I (docs/math.md §1.3); L = chol(Sigma^-1)^T.
  const double sc2 = std::pow(options.rotation_noise_deg * kDegToRad, 2);
  const Matrix3d Sigma = pre.covariance.block<3, 3>(0, 0) + 2.0 * sc2 * Matrix3d::Identity();
  m.sqrt_information = Matrix3d(Eigen::LLT<Matrix3d>(Sigma.inverse()).matrixU()) / options.rotation_sigma_scale;
  m.t_i_ns = pre.t_i_ns;
  m.t_j_ns = pre.t_j_ns;
  m.dt_s = pre.dt_s;
  m.omega_i_radps = pre.omega_i_radps;
  m.omega_j_radps = pre.omega_j_radps;
  return m;
}

IntervalSet build_intervals(const std::vector<ImuSample>& imu, const std::vector<StampedPose>& poses,
                            const Step1State& lin, const SolverOptions& options, bool with_accel_terms, size_t stride,
                            size_t chains) {
  const int64_t period = median_imu_period_ns(imu);
  const int64_t max_step = static_cast<int64_t>(options.max_gap_periods * static_cast<double>(period));
  const int64_t off_ns = to_ns(lin.time_offset_s);
  const bool intrinsics = with_accel_terms && options.any_gyro_intrinsics();
  ImuNoise noise = options.imu_noise;
  if (with_accel_terms) noise.accel_noise_density_mps2_sqrthz = options.accel_weight_noise_density_mps2_sqrthz;
  // Intervals are independent: chunks of camera intervals preintegrate in parallel into their
  // slots of one pre-sized set, which is then compacted in order (identical for any thread count,
  // and no second copy of the ~1.3 KB-per-interval data). Rotation-only sets keep no
  // preintegrations: their rows carry what they need (1 h at 30 Hz: 157 MB less per set).
  stride = std::max<size_t>(1, stride);
  const size_t n = poses.size() < stride + 1 ? 0 : poses.size() - stride;
  const std::vector<char> phase = chain_phases(stride, chains);
  const int threads = useful_threads(options.num_threads, n);
  IntervalSet out;
  out.rotation.resize(n);
  if (with_accel_terms) out.preintegrated.resize(n);
  std::vector<char> kept(n, 0);
  std::vector<size_t> dropped_gap(static_cast<size_t>(threads), 0), dropped_span(static_cast<size_t>(threads), 0);
  parallel_chunks(n, threads, [&](size_t c, size_t begin, size_t end) {
    size_t hint = 0;
    for (size_t i = begin; i < end; ++i) {
      if (!phase[i % stride]) continue;
      const size_t j = i + stride;
      // The offset at each end: time_offset_s + clock_drift (s - t_ref) (calib/rotation_residual.hpp).
      const double tau_i_s = 1e-9 * static_cast<double>(poses[i].t_ns - options.time_reference_ns);
      const double tau_j_s = 1e-9 * static_cast<double>(poses[j].t_ns - options.time_reference_ns);
      const int64_t t_i = poses[i].t_ns + off_ns + to_ns(1e-6 * lin.clock_drift_ppm * tau_i_s);
      const int64_t t_j = poses[j].t_ns + off_ns + to_ns(1e-6 * lin.clock_drift_ppm * tau_j_s);
      if (t_i < imu.front().t_ns || t_j > imu.back().t_ns) {
        ++dropped_span[c];
        continue;
      }
      Preintegrated rotation_only;
      Preintegrated& pre = with_accel_terms ? out.preintegrated[i] : rotation_only;
      pre = preintegrate(imu, t_i, t_j, lin.gyro_bias_radps, Vector3d::Zero(), noise, max_step, &hint,
                         with_accel_terms ? CovarianceMode::full : CovarianceMode::rotation, !with_accel_terms,
                         kDefaultCovarianceStepS, lin.gyro_correction, intrinsics);
      if (!pre.valid) {
        ++dropped_gap[c];
        continue;
      }
      out.rotation[i] = rotation_row(pre, poses[i], poses[j], lin, options);
      kept[i] = 1;
    }
  });
  size_t w = 0;
  out.pose_i.reserve(n);
  out.pose_j.reserve(n);
  for (size_t i = 0; i < n; ++i) {
    if (!kept[i]) continue;
    if (w != i) {
      out.rotation[w] = out.rotation[i];
      if (with_accel_terms) out.preintegrated[w] = out.preintegrated[i];
    }
    out.pose_i.push_back(i);
    out.pose_j.push_back(i + stride);
    ++w;
  }
  out.rotation.resize(w);
  if (with_accel_terms) out.preintegrated.resize(w);
  for (int c = 0; c < threads; ++c) {
    out.dropped_gap += dropped_gap[static_cast<size_t>(c)];
    out.dropped_span += dropped_span[static_cast<size_t>(c)];
  }
  set_gyro_rates(out, lin.q_imu_cam);
  return out;
}

RotationInit initial_rotation(const IntervalSet& intervals, const std::vector<StampedPose>& poses,
                              const SolverOptions& options) {
  // Rotation vectors of matching windows satisfy phi_imu = R_imu_cam phi_cam; maximise
  // tr(R^T B) with B = sum phi_imu phi_cam^T (Kabsch): R = U diag(1, 1, det(U V^T)) V^T.
  // A window i -> j composes the IMU rotations of intervals i, i+1, ..., j-1 (dR_ij = prod dR_k).
  RotationInit out;
  const int64_t window_ns = to_ns(options.init_window_s);
  Matrix3d B = Matrix3d::Zero();
  const std::vector<size_t>& pose_i = intervals.pose_i;
  for (size_t k = 0; k < pose_i.size();) {
    const size_t i = pose_i[k];
    Matrix3d dR = Matrix3d::Identity();
    size_t m = k;
    // Chained intervals from pose i until the window spans window_ns.
    while (m < pose_i.size() && pose_i[m] == i + (m - k) && poses[pose_i[m]].t_ns - poses[i].t_ns < window_ns)
      dR = dR * intervals.rotation[m++].dR;
    const size_t j = i + (m - k);
    const bool complete = m > k && poses[j].t_ns - poses[i].t_ns >= window_ns;
    if (!complete) {  // chain broken by a missing interval, or the recording ended: restart after it
      k = m > k ? m : k + 1;
      continue;
    }
    const Vector3d phi_cam = lie::log_q(poses[i].q_world_cam.conjugate() * poses[j].q_world_cam);
    if (phi_cam.norm() > options.min_rotation_init_deg * kDegToRad && phi_cam.norm() < 150 * kDegToRad) {
      B += lie::log(dR) * phi_cam.transpose();
      ++out.windows_used;
    }
    k = m;
  }
  Eigen::JacobiSVD<Matrix3d> svd(B, Eigen::ComputeFullU | Eigen::ComputeFullV);
  out.singular_values = svd.singularValues();
  out.axis_conditioning = out.singular_values(0) > 0 ? out.singular_values(1) / out.singular_values(0) : 0.0;
  Matrix3d D = Matrix3d::Identity();
  D(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1.0 : 1.0;
  out.q_imu_cam = Quaterniond(svd.matrixU() * D * svd.matrixV().transpose()).normalized();
  return out;
}

Vector3d initial_gyro_bias(const IntervalSet& intervals, const Quaterniond& q_imu_cam) {
  // e(b) ~ e0 - J b with e0 = Log(dR^T M) at b = b_lin: least squares sum J^T J b = sum J^T e0.
  const Matrix3d R_imu_cam = q_imu_cam.toRotationMatrix();
  Matrix3d H = Matrix3d::Zero();
  Vector3d g = Vector3d::Zero();
  for (const RotationInterval& m : intervals.rotation) {
    const Vector3d e0 = lie::log(m.dR.transpose() * R_imu_cam * m.R_cam_i_cam_j * R_imu_cam.transpose());
    if (e0.norm() > 5 * kDegToRad) continue;  // grossly wrong interval: skip for the init
    H += m.d_dR_d_bg.transpose() * m.d_dR_d_bg;
    g += m.d_dR_d_bg.transpose() * e0;
  }
  if (H.determinant() <= 0) return Vector3d::Zero();
  return intervals.rotation.empty() ? Vector3d::Zero()
                                    : Vector3d(intervals.rotation.front().gyro_bias_lin_radps + H.ldlt().solve(g));
}

std::vector<Vector3d> rotation_residuals(const IntervalSet& intervals, const Step1State& s, int num_threads) {
  const std::vector<RotationInterval>& rot = intervals.rotation;
  std::vector<Vector3d> out(rot.size());
  parallel_chunks(rot.size(), useful_threads(num_threads, rot.size()), [&](size_t, size_t begin, size_t end) {
    for (size_t k = begin; k < end; ++k)
      out[k] = rotation_residual(rot[k], s.q_imu_cam, s.gyro_bias_radps, s.time_offset_s, s.clock_drift_ppm);
  });
  return out;
}

double robust_variance_factor(const std::vector<double>& sq, int dof) {
  if (sq.empty()) return 1.0;
  std::vector<double> v = sq;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  const double k = 2.0 / (9.0 * dof);
  const double chi2_median = dof * std::pow(1.0 - k, 3);
  return std::max(v[v.size() / 2] / chi2_median, 1e-300);
}

ceres::LossFunction* make_loss(const SolverOptions& o, int dof) {
  // loss_scale is set for 3-component residuals; a k-component residual's norm grows as sqrt(k)
  // under the same per-component noise, so its threshold scales by sqrt(k / 3).
  const double a = o.loss_scale * std::sqrt(dof / 3.0);
  switch (o.loss) {
    case RobustLoss::huber: return new ceres::HuberLoss(a);
    case RobustLoss::cauchy: return new ceres::CauchyLoss(a);
    default: return nullptr;
  }
}

void add_rotation_block(ceres::Problem& problem, CostStorage& storage, const RotationNormalEquations& sums, double* q,
                        double* bg, double* off, double* drift, ceres::Manifold* manifold,
                        const SolverOptions& options) {
  if (sums.gyro_correction())  // T_g's block: the caller sets which entries move
    problem.AddResidualBlock(storage.make<CompressedCost<kRotationDimGyroMatrix>>(&sums.normal_equations_tg(),
                                                                                  std::vector<int>{4, 3, 1, 1, 9}),
                             nullptr, q, bg, off, drift, const_cast<double*>(sums.gyro_correction()));
  else
    problem.AddResidualBlock(
        storage.make<CompressedCost<kRotationDim>>(&sums.normal_equations(), std::vector<int>{4, 3, 1, 1}), nullptr, q,
        bg, off, drift);
  problem.SetManifold(q, manifold);
  if (options.fix_rotation) problem.SetParameterBlockConstant(q);
  if (options.fix_gyro_bias) problem.SetParameterBlockConstant(bg);
  if (options.fix_time_offset) problem.SetParameterBlockConstant(off);
  if (!options.estimate_clock_drift) problem.SetParameterBlockConstant(drift);
  HoldBlocks hb;
  hb.q_imu_cam = q;
  hb.gyro_bias = bg;
  hb.time_offset = off;
  add_hold_prior(problem, storage, options.hold, hb);
}

std::unique_ptr<RotationProblem> make_rotation_problem(const std::vector<RotationInterval>& intervals, double* q,
                                                       double* bg, double* off, double* drift,
                                                       ceres::Manifold* manifold, const SolverOptions& options) {
  auto p = std::make_unique<RotationProblem>();
  p->sums = std::make_unique<RotationNormalEquations>(intervals, q, bg, off, drift,
                                                      p->costs.keep(make_loss(options, 3)), options.num_threads);
  p->problem = std::make_unique<ceres::Problem>(CostStorage::problem_options(p->sums.get()));
  add_rotation_block(*p->problem, p->costs, *p->sums, q, bg, off, drift, manifold, options);
  return p;
}

std::map<std::string, double> rotation_score_correlation_times(const std::vector<RotationInterval>& intervals,
                                                               const Step1State& x, double loss_scale,
                                                               bool with_drift) {
  ScoreSeries series;
  series.names = {"rotation.x",  "rotation.y",  "rotation.z",    "gyro_bias.x",
                  "gyro_bias.y", "gyro_bias.z", "time_offset_s", "clock_drift_ppm"};
  series.scores.reserve(intervals.size());
  for (const RotationInterval& m : intervals) {
    const RotationLinearisation l =
        linearise_rotation(m, x.q_imu_cam, x.gyro_bias_radps, x.time_offset_s, x.clock_drift_ppm);
    series.add(l.jacobian, l.residual, loss_scale);
  }
  std::map<std::string, double> tau = series.correlation_times();
  if (!with_drift) tau.erase("clock_drift_ppm");
  return tau;
}

std::vector<GlobalBlock> step1_global_blocks(double* q, double* bg, double* off, double* drift,
                                             const SolverOptions& options) {
  std::vector<GlobalBlock> g;
  if (!options.fix_rotation) g.push_back({q, {"rotation.x", "rotation.y", "rotation.z"}});
  if (!options.fix_gyro_bias) g.push_back({bg, {"gyro_bias.x", "gyro_bias.y", "gyro_bias.z"}});
  if (!options.fix_time_offset) g.push_back({off, {"time_offset_s"}});
  if (options.estimate_clock_drift) g.push_back({drift, {"clock_drift_ppm"}});
  return g;
}

}  // namespace camimu
