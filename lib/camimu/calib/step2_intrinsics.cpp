#include "camimu/calib/step2_intrinsics.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "camimu/calib/composed_intervals.hpp"
#include "camimu/core/log.hpp"
#include "camimu/core/parallel.hpp"
#include "camimu/core/symmetric_eigen.hpp"
#include "camimu/imu/preintegration.hpp"
#include "camimu/lie/so3.hpp"

namespace camimu {

namespace {

// Resolution of t_a and the observable bounds of analysis/observability.hpp (the defaults there:
// sigma <= 10 resolutions, normalised score >= 1e-2).
constexpr double kAccelScaleResolution = 1e-3;
constexpr double kObservableResolutions = 10.0;
constexpr double kWeakScore = 1e-2;
// The accelerometer's gravity reading (gravity_reading_mps2 below) is taken as off when it differs
// from G by more than 2 %. Measured (tools/any_rig, every shared recording): EuRoC ADIS16448
// (MH_01, V1_01, V1_02, V2_01 with ground truth, VIO and keyframe poses) -0.49 to -0.83 %, TUM-VI
// BMI160 -0.25 / -0.41 %, the simulations +0.37 / +0.38 % (their bias), the phones D1 / D5
// -4.21 / -4.10 %; the held-back phones' median |a| is 2.3-4.6 % low. 2 % is above twice the
// largest calibrated deviation and below the smallest phone deficit.
constexpr double kGravityReadingBound = 0.02;

struct Marginal {
  double sigma = 0, score = 0;
};

// 1-sigma and normalised score of coordinate i of H (pseudo-inverse of the Jacobi-scaled H,
// eigenvalues below 1e-12 of the largest dropped, as an undetermined direction).
Marginal marginal(const Eigen::MatrixXd& H, double f, Eigen::Index i) {
  const Eigen::Index n = H.rows();
  Eigen::VectorXd d(n);
  for (Eigen::Index k = 0; k < n; ++k) d(k) = H(k, k) > 0 ? 1.0 / std::sqrt(H(k, k)) : 0.0;
  const Eigen::MatrixXd S = d.asDiagonal() * H * d.asDiagonal();
  const SymmetricEigen eig = symmetric_eigen(S);
  const Eigen::VectorXd& lambda = eig.values;
  const double lmax = lambda.maxCoeff();
  double inv_ii = 0;  // (S^+)_ii
  for (Eigen::Index k = 0; k < n; ++k) {
    if (!(lambda(k) > 1e-12 * lmax)) {
      if (std::abs(eig.vectors(i, k)) > 1e-6) return {1e300, 0.0};  // i along a null direction
      continue;
    }
    inv_ii += eig.vectors(i, k) * eig.vectors(i, k) / lambda(k);
  }
  if (!(H(i, i) > 0)) return {1e300, 0.0};
  Marginal m;
  m.sigma = std::sqrt(f * inv_ii) * d(i);
  m.score = 1.0 / inv_ii;  // 1 / (H_ii (H^-1)_ii) = 1 / (S^-1)_ii
  return m;
}

// -H^+ g (Jacobi-scaled pseudo-inverse as marginal()): the Gauss-Newton step.
Eigen::VectorXd gauss_newton_step(const Eigen::MatrixXd& H, const Eigen::VectorXd& g) {
  const Eigen::Index n = H.rows();
  Eigen::VectorXd d(n);
  for (Eigen::Index k = 0; k < n; ++k) d(k) = H(k, k) > 0 ? 1.0 / std::sqrt(H(k, k)) : 0.0;
  const SymmetricEigen eig = symmetric_eigen(d.asDiagonal() * H * d.asDiagonal());
  const Eigen::VectorXd& lambda = eig.values;
  const Eigen::VectorXd Vtg = eig.vectors.transpose() * d.cwiseProduct(g);
  Eigen::VectorXd y = Eigen::VectorXd::Zero(n);
  for (Eigen::Index k = 0; k < n; ++k)
    if (lambda(k) > 1e-12 * lambda.maxCoeff()) y(k) = Vtg(k) / lambda(k);
  return -d.cwiseProduct(eig.vectors * y);
}

bool determined(const Marginal& m) {
  return m.sigma <= kObservableResolutions * kAccelScaleResolution && m.score >= kWeakScore;
}

// The accelerometer's reading of gravity over the step-2 rows: the world-frame mean of the raw
// specific force, |sum_k R_world_imu,k dv_raw,k| / sum_k dt_k, dv_raw = dv - J^a_v b_a,lin (the
// samples as read: preintegration.hpp integrates a - b_a,lin, and J^a_v = -sum R dt). The motion
// averages out of it (to the net velocity change over the duration), unlike a median of |a|,
// which motion lifts; a bias enters along its projection on gravity, the part a motion with
// little attitude change cannot tell from a scale. Overlapping rows count every sample alike.
double gravity_reading_mps2(const Step2Solve& s) {
  const Eigen::Matrix3d R_imu_cam = Eigen::Quaterniond(s.q[3], s.q[0], s.q[1], s.q[2]).normalized().toRotationMatrix();
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  double T = 0;
  for (const TranslationInterval& m : s.iv) {
    sum += m.R_world_cam_i * R_imu_cam.transpose() * (m.dv - m.d_dv_d_ba * m.accel_bias_lin_mps2);
    T += m.dt_s;
  }
  return T > 0 ? sum.norm() / T : 0.0;
}

// The step-2 information with t_a free on every axis (s.options is left unchanged), its variance
// factor f and the columns of t_a and b_a in it (-1 where absent).
struct FreeScaleInformation {
  Information info;
  double f = 1.0;
  std::array<Eigen::Index, 3> col = {-1, -1, -1}, bias = {-1, -1, -1};
};

FreeScaleInformation free_scale_information(Step2Solve& s) {
  const SolverOptions saved = s.options;
  s.options.estimate_accel_scale = {true, true, true};
  s.options.accel_scale_isotropic = false;
  const std::vector<GlobalBlock> global = step2_global_blocks(s);
  FreeScaleInformation r;
  r.info = information_of(s, global, s.iv, s.v, nullptr);
  s.options = saved;

  const Information& info = r.info;
  r.f = variance_factor(info);
  for (size_t k = 0; k < info.names.size(); ++k)
    for (size_t a = 0; a < 3; ++a) {
      if (info.names[k] == std::string("accel_scale.") + "xyz"[a]) r.col[a] = static_cast<Eigen::Index>(k);
      if (info.names[k] == std::string("accel_bias_mps2.") + "xyz"[a]) r.bias[a] = static_cast<Eigen::Index>(k);
    }
  return r;
}

// Common factor: the three t_a columns summed into one (J T, T the map t -> t (1, 1, 1)), last.
Eigen::MatrixXd common_factor_map(Eigen::Index n, const std::array<Eigen::Index, 3>& col) {
  Eigen::MatrixXd T = Eigen::MatrixXd::Zero(n, n - 2);
  Eigen::Index j = 0;
  for (Eigen::Index k = 0; k < n; ++k)
    if (k != col[0] && k != col[1] && k != col[2]) T(k, j++) = 1.0;
  for (size_t a = 0; a < 3; ++a) T(col[a], n - 3) = 1.0;
  return T;
}

// Whether the step dz takes the accelerometer bias (now ba, at columns `bias` of dz) beyond 3
// prior sigmas on some axis; `why` then says where it would go.
bool bias_conflict(const Eigen::VectorXd& dz, const Eigen::Vector3d& ba, const std::array<Eigen::Index, 3>& bias,
                   double sigma_b, std::string& why) {
  if (!(sigma_b > 0) || bias[0] < 0) return false;
  Eigen::Vector3d b;
  for (size_t a = 0; a < 3; ++a) b(static_cast<Eigen::Index>(a)) = ba(static_cast<Eigen::Index>(a)) + dz(bias[a]);
  if (b.cwiseAbs().maxCoeff() <= 3.0 * sigma_b) return false;
  why = fmt::format("its accelerometer bias would be [{:.3f}, {:.3f}, {:.3f}] m/s^2, beyond 3 x the {:.2g} m/s^2 prior",
                    b.x(), b.y(), b.z(), sigma_b);
  return true;
}

// Material: the step moves t_a from 1 (its value here) by more than the observable bound and
// by more than 3 sigma on some axis; below that the IMU is taken as calibrated (identity), so
// the other estimates stay those of the model without intrinsics.
bool material(double dt, double sigma) {
  return std::abs(dt) > std::max(3.0 * sigma, kObservableResolutions * kAccelScaleResolution);
}

// The common factor's error passes one to one into a free trajectory scale, and through it into
// the lever arm; with a metric trajectory it goes into the lever arm and the bias. Held at 1 while
// it was 2-5 % off (a weak score, or a step below 3 sigma), it left the scale or the lever arm
// beyond 4 sigma with status ok in 28 of 48 phone-like simulations with a free scale
// (tools/any_rig/promise_audit.py --seed 2: accelerometers 2-5 % low, motion weaker than
// configs/sim_full.yaml's; lever arm up to 20 sigma) and in 8 of 48 metric ones (--seed 5 --hard
// --metric: up to 30 sigma). So the common factor is judged by its marginal sigma alone (a weak
// score says that other parameters share its direction; the marginal already carries what they
// share), and with a free scale its step is material beyond 1 % whatever its significance:
// estimated, a factor that is not off costs sigma, not truth. With a metric trajectory a step must
// still pass 3 sigma: the bundled VIO sample's common step is 1.6 % at 2.5 sigma, from the
// estimator's errors, not the IMU's. Per axis the rules above stand: MH_01's ground truth with a
// free scale would step x by 1.6 % at 11 sigma (model errors of a calibrated IMU) and move the
// scale by -0.67 % (3.3 sigma). The shared phones D1 / D5 stay held (their bias would leave the
// prior). Measured after the rule: docs/acceptance.md, "The promise audit".
bool common_determined(const Marginal& m) { return m.sigma <= kObservableResolutions * kAccelScaleResolution; }
bool common_material(double dt, double sigma, bool free_scale) {
  return free_scale ? std::abs(dt) > kObservableResolutions * kAccelScaleResolution : material(dt, sigma);
}

// Consider parameters, over an information H whose first m columns are estimated and whose
// others are held: S_j = -H_ee^+ H_e,j is the estimates' Gauss-Newton step for a unit gradient
// along held column j, and w_i = sqrt(sum_j (S_ij delta_j)^2) what holding them, each at its
// plausible error delta_j, may cost estimate i. A held column nothing couples to (S_j = 0) costs
// nothing, even where the motion leaves it undetermined (delta_j 1e300).
Eigen::VectorXd consider_widths(const Eigen::MatrixXd& H, Eigen::Index m, const Eigen::VectorXd& delta) {
  Eigen::VectorXd sum_sq = Eigen::VectorXd::Zero(m);
  for (Eigen::Index j = 0; j < delta.size(); ++j) {
    const Eigen::VectorXd S = gauss_newton_step(H.topLeftCorner(m, m), H.col(m + j).head(m));
    for (Eigen::Index a = 0; a < m; ++a)
      if (S(a) != 0) sum_sq(a) += S(a) * S(a) * delta(j) * delta(j);
  }
  return sum_sq.cwiseSqrt();
}

// The consider-parameter widening of a held common factor (step2_intrinsics.hpp). H_common is
// T^T H T (common_factor_map: the other columns first, in order, the common factor last); by name.
std::map<std::string, double> held_sensitivity(const Eigen::MatrixXd& H_common, const Information& info,
                                               const std::array<Eigen::Index, 3>& col, double delta) {
  const Eigen::VectorXd w = consider_widths(H_common, H_common.rows() - 1, Eigen::VectorXd::Constant(1, delta));
  std::map<std::string, double> out;
  Eigen::Index i = 0;
  for (Eigen::Index k = 0; k < info.H.rows(); ++k)
    if (k != col[0] && k != col[1] && k != col[2]) out[info.names[static_cast<size_t>(k)]] = w(i++);
  return out;
}

// One factor for all axes, estimated, holds the axes' departures from it at 0; what that may cost
// joins the sigmas as a held factor's does. In the coordinates t_a = t (1, 1, 1) + a_1 (1, -1, 0)
// + a_2 (1, 1, -2) (T maps them to the information's columns: the others first, in order, then t,
// a_1, a_2), H' = T^T H T; per departure S_j = -H'_ee^+ H'_e,j over the estimated columns e (the
// others and t), delta_j = max(|a_j of the per-axis step|, sigma_j), sigma_j its marginal (f H'^+);
// w_i = sqrt(sum_j (S_ij delta_j)^2). The common factor is chosen where one axis is weak; the
// departures then pass into it and through it into a free scale: promise_audit.py --seed 60,
// recording 14 (axes 0.963, 0.953, 0.974, per-axis step right to 0.2 %, z weakly scored) put the
// factor at 0.954 and the free scale 0.93 % off at 4.4 sigma, status ok.
std::map<std::string, double> held_departures_sensitivity(const Information& info, double f,
                                                          const std::array<Eigen::Index, 3>& col,
                                                          const Eigen::VectorXd& dz_axes) {
  const Eigen::Index n = info.H.rows(), m = n - 2;
  const Eigen::Vector3d basis[3] = {{1, 1, 1}, {1, -1, 0}, {1, 1, -2}};
  Eigen::MatrixXd T = Eigen::MatrixXd::Zero(n, n);
  std::vector<std::string> names;
  for (Eigen::Index k = 0; k < n; ++k)
    if (k != col[0] && k != col[1] && k != col[2]) {
      T(k, static_cast<Eigen::Index>(names.size())) = 1.0;
      names.push_back(info.names[static_cast<size_t>(k)]);
    }
  names.push_back("accel_scale.all");
  for (Eigen::Index b = 0; b < 3; ++b)
    for (size_t a = 0; a < 3; ++a) T(col[a], n - 3 + b) = basis[b](static_cast<Eigen::Index>(a));
  const Eigen::MatrixXd H = T.transpose() * info.H * T;
  const Eigen::Vector3d d(dz_axes(col[0]), dz_axes(col[1]), dz_axes(col[2]));
  Eigen::VectorXd delta(2);
  for (Eigen::Index b = 1; b < 3; ++b)
    delta(b - 1) = std::max(std::abs(d.dot(basis[b]) / basis[b].squaredNorm()), marginal(H, f, m + b - 1).sigma);
  const Eigen::VectorXd w = consider_widths(H, m, delta);
  std::map<std::string, double> out;
  for (Eigen::Index i = 0; i < m; ++i) out[names[static_cast<size_t>(i)]] = w(i);
  return out;
}

// A factor held at 1 carries what holding it may cost (held_sensitivity above, delta =
// max(|step|, sigma, |reading / |g| - 1|)) when
//  - the accelerometer reads gravity more than 2 % off: its scale error, or a bias along gravity
//    that this motion cannot tell from it, passes into a free scale or the lever arm;
//  - the trajectory scale is free, whatever the reading and whatever the reason it was held: a
//    bias can hide part of the deficit (promise_audit.py --seed 34, recording 18: 3.6 % low, read
//    1.7 % low, the scale 3.5 % low at 5.7 sigma, status ok; --gyro --seed 70, recording 17, taken
//    as calibrated with a reading 1.7 % low and a truth 2.7 % low: lever arm 64 mm off at 4.3 sigma);
//  - its step is material (beyond 1 % and 3 sigma) but it was held because the bias would leave its
//    prior (--metric --seed 4, recording 19: step 4.2 % at 30 sigma, reading 1.5 % low, lever arm
//    42 mm off at 19 sigma).
// Otherwise (a metric trajectory, a reading within 2 %, no material step) delta is the reading's
// deficit alone: the calibrated IMUs' VIO and keyframe poses, held as undetermined, step the
// factor by their estimator's errors, and carrying the step made three shared cases degenerate
// (tools/any_rig/cases.py), but the reading measures how far the factor (or a bias along gravity,
// which it cannot tell from it) is off. With weak motion a common factor and the lever arm's
// component along gravity fit alike (both turn with the rotation): --hard --metric --seed 95,
// recording 37, 2.6-4.6 % low, read 1.7 % low, taken as calibrated: lever arm 50 mm off at
// 4.5 sigma, status ok; 1.4 sigma with it. Seeds 91-120 of that mix: lever-arm misses beyond 3 sigma
// 8 -> 2 of about 1 200 `ok`s, none beyond 4 (2 before), no refusal more. On the 26 shared cases it
// widens lever-arm sigmas by at most 2.4x on the real ones (TUM-VI room1, read 0.25 % low) and to
// about 2 mm along gravity on the simulations (read 0.37 % high from their bias; 0.2 mm before);
// the bias along gravity, which the factor moves alike, most: MH_01's ground truth 0.003 -> 0.057 m/s^2.
// The deficit is in the first delta too because the step cannot be trusted where the motion does
// not separate the factor from the bias (--gyro --glitches --seed 23,
// recording 35: step to 1.0044 against a true 0.966; without it the free scale came out 3.6 % low
// at 4.5 sigma). On the phones D1 / D5 (readings about 5 % low) it takes the scale's sigma from
// 1.3 % to 5.5 % and 1.2 % to 5.0 %: the data cannot tell their deficit from a bias.
void note_gravity_reading(AccelScaleChoice& c, const Eigen::MatrixXd& H_common, const Information& info,
                          const std::array<Eigen::Index, 3>& col, double common_step, double reading, double G,
                          bool free_scale) {
  const double deficit = reading > 0 ? std::abs(reading / G - 1.0) : 0.0;
  const bool off = deficit > kGravityReadingBound;
  const bool step_counts = free_scale || off || material(common_step, c.sigma_common);
  if (step_counts || deficit > 0)  // else (metric, within 2 %) the reading alone
    c.held_sensitivity = held_sensitivity(
        H_common, info, col, step_counts ? std::max({std::abs(common_step), c.sigma_common, deficit}) : deficit);
  if (!off) return;
  c.gravity_reading_off = true;
  c.note += fmt::format(
      "; the accelerometer reads gravity {:.1f} % {} ({:.4g} m/s^2 against {:.4g}): a scale error of that size "
      "passes into {}",
      100.0 * std::abs(reading / G - 1.0), reading < G ? "low" : "high", reading, G,
      free_scale ? "a free trajectory scale" : "the lever arm and the accelerometer bias");
}

}  // namespace

AccelScaleChoice choose_accel_scale(Step2Solve& s) {
  const FreeScaleInformation fs = free_scale_information(s);
  const Information& info = fs.info;
  const double f = fs.f;
  const Eigen::Index n = info.H.rows();
  const std::array<Eigen::Index, 3>& col = fs.col;
  const Eigen::MatrixXd T = common_factor_map(n, col);
  const Eigen::MatrixXd H_common = T.transpose() * info.H * T;

  AccelScaleChoice c;
  bool every_axis = true;
  for (size_t a = 0; a < 3; ++a) {
    const Marginal m = marginal(info.H, f, col[a]);
    c.sigma_per_axis[a] = m.sigma;
    every_axis = every_axis && determined(m);
  }
  const Marginal common = marginal(H_common, f, n - 3);
  c.sigma_common = common.sigma;

  // Where each model would go (one Gauss-Newton step from here: the translation rows are linear
  // in t_a and b_a): a model whose bias lands beyond 3 prior sigmas on some axis fits the
  // accelerometer with an offset the prior calls implausible, i.e. the motion does not separate
  // that model's scale from the bias; it is not used.
  const double sigma_b = s.options.accel_bias_prior_sigma_mps2;
  std::string why_axes, why_common;
  const Eigen::VectorXd dz_axes = gauss_newton_step(info.H, info.gradient);
  const bool axes_conflict = every_axis && bias_conflict(dz_axes, s.ba, fs.bias, sigma_b, why_axes);
  const Eigen::VectorXd dz_common = T * gauss_newton_step(H_common, T.transpose() * info.gradient);
  const bool free_scale = s.options.free_scale;  // the common factor's rules (above)
  const bool common_known = common_determined(common);
  const bool common_conflict = common_known && bias_conflict(dz_common, s.ba, fs.bias, sigma_b, why_common);
  bool axes_material = false;
  for (size_t a = 0; a < 3; ++a) axes_material = axes_material || material(dz_axes(col[a]), c.sigma_per_axis[a]);
  const double reading = gravity_reading_mps2(s);
  const std::string sig = fmt::format(
      "gravity reading {:.4g} m/s^2; predicted 1-sigma per axis {:.2g} %, {:.2g} %, {:.2g} %; common factor {:.2g} %; "
      "accel_matrix diagonal per axis {:.4f} {:.4f} {:.4f}, common {:.4f}",
      reading, 100.0 * c.sigma_per_axis[0], 100.0 * c.sigma_per_axis[1], 100.0 * c.sigma_per_axis[2],
      100.0 * c.sigma_common, 1.0 / (1.0 + dz_axes(col[0])), 1.0 / (1.0 + dz_axes(col[1])),
      1.0 / (1.0 + dz_axes(col[2])), 1.0 / (1.0 + dz_common(col[0])));
  if (every_axis && !axes_conflict && axes_material) {
    c.axes = {true, true, true};
    c.reason = AccelScaleReason::per_axis;
    c.note = "auto: accelerometer scale estimated per axis (" + sig + ", each determined to 1 %)";
  } else if (common_known && !common_conflict && common_material(dz_common(col[0]), c.sigma_common, free_scale)) {
    c.axes = {true, true, true};
    c.isotropic = true;
    c.reason = AccelScaleReason::common_factor;
    c.note = "auto: one accelerometer scale factor for all axes (" + sig +
             "): the motion determines the common factor to 1 % but not every axis";
    c.held_sensitivity = held_departures_sensitivity(info, f, col, dz_axes);
  } else {
    c.note = "auto: accelerometer scale held at 1 (" + sig + "): ";
    if (!common_known) {
      c.reason = AccelScaleReason::held_undetermined;
      c.note += "the motion does not determine it to 1 %";
    } else if (!common_conflict && !(every_axis && !axes_conflict && axes_material)) {
      c.reason = AccelScaleReason::held_calibrated;
      c.note += "within 1 % (or 3 sigma) of identity, taken as calibrated";
    } else {
      c.reason = AccelScaleReason::held_inseparable;
      c.note += fmt::format("a common factor (accel_matrix {:.4f} I) fits, but ", 1.0 / (1.0 + dz_common(col[0]))) +
                why_common + ": the motion does not separate the scale from the bias";
    }
    if (axes_conflict) c.note += "; per axis, " + why_axes;
    note_gravity_reading(c, H_common, info, col, dz_common(col[0]), reading, s.G, free_scale);
  }
  return c;
}

namespace {

// A window's gyro-matrix Jacobians from its bias Jacobians (imu/preintegration.hpp): a change D
// of T_g moves each step's rate by D u (u = w - b_g), a bias change d by -T_g,lin d, and the
// recursions are linear in what they inject, so with u at its window mean u_bar,
//   d_dX_d_tg = -d_dX_d_bg T_g,lin^-1 W(u_bar),  W(u) = [u_x I, u_y I, u_z I],
//   u_bar = T_g,lin^-1 Log(dR) / dt.
// First order in the rate's change over the window: for the held scale's cost, not for a solve.
std::shared_ptr<const IntrinsicsJacobians> gyro_jacobians_from_bias(const Preintegrated& p, const Eigen::Matrix3d& tg_lin,
                                                                    const Eigen::Matrix3d& tg_inv) {
  auto out = std::make_shared<IntrinsicsJacobians>();
  out->gyro_correction_lin = tg_lin;
  const Eigen::Vector3d u = p.dt_s > 0 ? Eigen::Vector3d(tg_inv * lie::log(p.dR) / p.dt_s) : Eigen::Vector3d::Zero();
  Eigen::Matrix<double, 3, 9> W;
  W << u.x() * Eigen::Matrix3d::Identity(), u.y() * Eigen::Matrix3d::Identity(), u.z() * Eigen::Matrix3d::Identity();
  const Eigen::Matrix<double, 3, 9> M = -tg_inv * W;
  out->d_dR_d_tg = p.d_dR_d_bg * M;
  out->d_dv_d_tg = p.d_dv_d_bg * M;
  out->d_dp_d_tg = p.d_dp_d_bg * M;
  return out;
}

}  // namespace

// The held gyro scale's cost (step2_intrinsics.hpp), as the held accelerometer factor's above:
// the information at the solution with the gyro matrix's diagonal free, H, g = J^T r; per axis k
// S_k = -H_xx^+ H_xk and delta_k = max(|(-H^+ g)_k|, sigma_k); w_i = sqrt(sum_k (S_ik delta_k)^2).
std::map<std::string, double> held_gyro_scale_sensitivity(Step2Solve& s) {
  std::map<std::string, double> out;
  if (!s.options.joint_refinement || s.options.any_gyro_intrinsics()) return out;
  SolverOptions options = s.options;
  options.estimate_gyro_matrix = {true, false, false, false, true, false, false, false, true};
  Step2Solve t(s.imu, s.poses, s.step1, options);
  snapshot_solution(s, t);
  t.options = options;
  t.stride = s.stride;
  t.chains = s.chains;
  t.robust = true;
  // The consecutive windows get gyro-matrix Jacobians for the time being (no second
  // preintegration), rows over several poses compose them exactly (imu/preintegration.hpp
  // compose()), and the solve's own rows s.iv carry them (same rows, chains and weights). The
  // last use of s's rows: s.strided is freed first (1 h at 1 kHz / 30 Hz: the peak stays below
  // 1 GiB), s.iv and s.consecutive are given back without the Jacobians.
  std::vector<Preintegrated>& pre = s.consecutive.preintegrated;
  const Eigen::Matrix3d tg_lin = s.lin.gyro_correction, tg_inv = tg_lin.inverse();
  parallel_chunks(pre.size(), useful_threads(options.num_threads, pre.size()), [&](size_t, size_t b, size_t e) {
    for (size_t k = b; k < e; ++k) pre[k].intrinsics = gyro_jacobians_from_bias(pre[k], tg_lin, tg_inv);
  });
  std::swap(t.consecutive.rotation, s.consecutive.rotation);  // lent, given back below
  for (size_t k = 0; k < pre.size() && k < t.consecutive.rotation.size(); ++k)
    t.consecutive.rotation[k].intrinsics = pre[k].intrinsics;
  t.set().pose_i = s.set().pose_i;
  t.set().pose_j = s.set().pose_j;
  bool same_rows = true;
  if (s.stride > 1) {
    s.strided = IntervalSet{};
    const IntervalSet rows = compose_intervals(s.consecutive, s.stride, s.chains, options.num_threads);
    same_rows = rows.pose_i == t.set().pose_i && rows.pose_j == t.set().pose_j && rows.preintegrated.size() == s.iv.size();
    for (size_t k = 0; same_rows && k < s.iv.size(); ++k) s.iv[k].intrinsics = rows.preintegrated[k].intrinsics;
  } else {
    same_rows = pre.size() == s.iv.size();
    for (size_t k = 0; same_rows && k < s.iv.size(); ++k) s.iv[k].intrinsics = pre[k].intrinsics;
  }
  for (Preintegrated& p : pre) p.intrinsics.reset();
  Information info;
  if (same_rows) info = information_of(t, step2_global_blocks(t), s.iv, t.v, nullptr);
  else log::debug("held gyro scale: the composed rows differ from step 2's; no cost computed");
  for (TranslationInterval& m : s.iv) m.intrinsics.reset();
  for (RotationInterval& m : t.consecutive.rotation) m.intrinsics.reset();
  std::swap(t.consecutive.rotation, s.consecutive.rotation);
  const Eigen::Index n = info.H.rows();
  const double f = variance_factor(info);
  std::vector<Eigen::Index> col, rest;
  for (Eigen::Index k = 0; k < n; ++k)
    (info.names[static_cast<size_t>(k)].rfind("gyro_matrix.", 0) == 0 ? col : rest).push_back(k);
  if (col.size() != 3) return out;
  const Eigen::VectorXd dz = gauss_newton_step(info.H, info.gradient);
  const Eigen::Index m = static_cast<Eigen::Index>(rest.size());
  Eigen::VectorXd delta(3);
  for (Eigen::Index k = 0; k < 3; ++k) {
    delta(k) = std::max(std::abs(dz(col[k])), marginal(info.H, f, col[k]).sigma);
    log::debug(fmt::format("held gyro scale {}: step {:.4g}, delta {:.4g}", info.names[static_cast<size_t>(col[k])],
                           dz(col[k]), delta(k)));
  }
  std::vector<Eigen::Index> order = rest;  // the estimates first, the three held columns last
  order.insert(order.end(), col.begin(), col.end());
  const Eigen::VectorXd w = consider_widths(info.H(order, order), m, delta);
  for (Eigen::Index a = 0; a < m; ++a) out[info.names[static_cast<size_t>(rest[a])]] = w(a);
  return out;
}

void apply_accel_scale_choice(const AccelScaleChoice& c, Step2Solve& s, Step2Result& out) {
  s.options.estimate_accel_scale = c.axes;
  s.options.accel_scale_isotropic = c.isotropic;
  if (!s.options.any_accel_scale()) s.options.accel_bias_prior_sigma_mps2 = 0.0;
  out.accel_scale_decision = c.note;
  out.accel_scale_reason = c.reason;
  out.accel_gravity_reading_off = c.gravity_reading_off;
  out.accel_scale_held_sensitivity = c.held_sensitivity;
  log::info("imu intrinsics " + c.note);  // the pipeline warns when held or common (calibrate.cpp)
}

}  // namespace camimu
