#include "camimu/analysis/observability.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include <fmt/format.h>

#include "camimu/analysis/held_prior.hpp"
#include "camimu/analysis/observability_policy.hpp"
#include "camimu/core/errors.hpp"
#include "camimu/core/log.hpp"
#include "camimu/core/symmetric_eigen.hpp"
#include "camimu/core/units.hpp"

namespace camimu {

double parameter_resolution(const std::string& name) {
  switch (parameter_group(name)) {
    case ParameterGroup::rotation: return 1e-3;     // rad (0.06 deg)
    case ParameterGroup::gyro_bias: return 1e-3;    // rad/s
    case ParameterGroup::time_offset: return 1e-3;  // s
    case ParameterGroup::translation: return 2e-3;  // m
    case ParameterGroup::gravity: return 1e-3;      // rad of direction (unit sphere tangent)
    case ParameterGroup::scale: return 1e-3;        // 0.1 % (log scale)
    case ParameterGroup::accel_bias:
      return 2e-2;  // m/s^2
    // Accelerometer scale correction (1): 0.1 %, as the trajectory scale, which it moves one to
    // one when isotropic (free scale).
    case ParameterGroup::accel_scale: return 1e-3;
    // The other intrinsics' entries (dimensionless): 0.1 %, as the scale (0.06 deg of misalignment).
    case ParameterGroup::imu_matrix: return 1e-3;
    // Clock drift (dimensionless): 1 ppm, below the best oscillators' tolerance (TCXO 0.5-2.5
    // ppm; quartz 20-100 ppm), so a drift of any oscillator class is resolved when determined.
    case ParameterGroup::clock_drift: return 1.0;  // ppm
    case ParameterGroup::other: break;
  }
  return 1.0;
}

namespace {

struct Normalised {
  Eigen::VectorXd d, lam, inv_lam;
  Eigen::MatrixXd V, pinv;  // eigenvectors and pseudo-inverse of D H D
  double lam_max = 1;
};

// Column-normalise: Hn = D H D with D = diag(H)^-1/2 (0 for parameters without information),
// eigen-decompose, pseudo-invert with a relative cutoff.
Normalised normalise(const Eigen::MatrixXd& H) {
  Normalised z;
  const Eigen::Index n = H.rows();
  z.d.resize(n);
  const double max_diag = H.diagonal().maxCoeff();
  for (Eigen::Index i = 0; i < n; ++i) {
    const double h = H(i, i);
    z.d(i) = (h > 1e-14 * std::max(1.0, max_diag)) ? 1.0 / std::sqrt(h) : 0.0;
  }
  const Eigen::MatrixXd Hn = z.d.asDiagonal() * H * z.d.asDiagonal();
  const SymmetricEigen eig = symmetric_eigen(Hn);
  z.lam = eig.values;
  z.V = eig.vectors;
  z.lam_max = std::max(z.lam.maxCoeff(), 1e-300);
  z.inv_lam.resize(n);
  for (Eigen::Index k = 0; k < n; ++k) z.inv_lam(k) = z.lam(k) > 1e-12 * z.lam_max ? 1.0 / z.lam(k) : 0.0;
  z.pinv = z.V * z.inv_lam.asDiagonal() * z.V.transpose();
  return z;
}
}  // namespace

double time_offset_excitation_snr(const RateSeries& rates, double density) {
  if (rates.gyro_radps.size() < 3 || density <= 0) return 0.0;
  std::vector<double> dts;
  for (size_t k = 1; k < rates.t_s.size(); ++k) dts.push_back(rates.t_s[k] - rates.t_s[k - 1]);
  std::nth_element(dts.begin(), dts.begin() + dts.size() / 2, dts.end());
  const double pose_dt = std::max(dts[dts.size() / 2], 1e-6);
  // Faster pose sources are judged over blocks of m = ceil(kExcitationBlockS / dt) consecutive
  // intervals (their mean rates averaged): between consecutive intervals the rate changes by
  // |w_dot| dt while the noise of their means grows as 1 / sqrt(dt), so at high pose rates the
  // statistic fell with dt^1.5 for the same motion (300 Hz poses: 0.02x their 20 Hz value). The
  // thresholds (3 and 10) were set and measured on 20 Hz cameras (EuRoC, simulated) and hold for
  // 30 Hz phones and 120 Hz TUM-VI mocap; blocks of 50 ms keep them for every pose rate and
  // leave pose rates of 20 Hz and below exactly as before.
  constexpr double kExcitationBlockS = 0.05;
  const size_t m = std::max<size_t>(1, static_cast<size_t>(std::ceil(kExcitationBlockS / pose_dt - 1e-9)));
  std::vector<Eigen::Vector3d> w;
  for (size_t k = 0; k + m <= rates.gyro_radps.size(); k += m) {
    Eigen::Vector3d s = Eigen::Vector3d::Zero();
    for (size_t i = k; i < k + m; ++i) s += rates.gyro_radps[i];
    w.push_back(s / static_cast<double>(m));
  }
  const size_t n = w.size();
  if (n < 3) return 0.0;
  const double dt = pose_dt * static_cast<double>(m);
  double sum = 0;
  for (size_t k = 1; k < n; ++k) sum += (w[k] - w[k - 1]).squaredNorm();
  const double rms = std::sqrt(sum / static_cast<double>(n - 1));
  return rms / (std::sqrt(6.0) * density / std::sqrt(dt));
}

ParameterVerdicts analyse_information(const Information& info, const Information& predicted,
                                      const ObservabilityThresholds& th) {
  ParameterVerdicts out;
  const Eigen::Index n = info.H.rows();
  CAMIMU_CHECK(info.H.cols() == n && static_cast<Eigen::Index>(info.names.size()) == n,
               "H is not square over its names");
  if (n == 0) return out;
  out.variance_factor = variance_factor(info);
  const bool use_predicted = predicted.H.rows() == n;
  const Normalised measured_z = normalise(info.H);
  out.covariance = out.variance_factor * measured_z.d.asDiagonal() * measured_z.pinv * measured_z.d.asDiagonal();

  // Verdicts on the predicted information (structure of the motion), sigma criterion on its
  // covariance with the same variance factor.
  const Normalised z = use_predicted ? normalise(predicted.H) : measured_z;
  const Eigen::VectorXd& d = z.d;
  const Eigen::VectorXd& lam = z.lam;
  const Eigen::MatrixXd& V = z.V;
  const double lam_max = z.lam_max;
  const Eigen::MatrixXd& Hn_pinv = z.pinv;
  const Eigen::MatrixXd cov_pred = out.variance_factor * d.asDiagonal() * Hn_pinv * d.asDiagonal();

  for (Eigen::Index i = 0; i < n; ++i) {
    ParameterObservability p;
    p.name = info.names[static_cast<size_t>(i)];
    // Survival fraction: 1 / (Hn^-1)_ii; a component in a null direction has an unbounded
    // (Hn^-1)_ii: detect it through the eigenvectors below the cutoff instead.
    double null_weight = 0;
    for (Eigen::Index k = 0; k < n; ++k)
      if (lam(k) <= 1e-12 * lam_max) null_weight += V(i, k) * V(i, k);
    double score = 0;
    if (d(i) > 0 && null_weight < 1e-6 && Hn_pinv(i, i) > 0) score = std::min(1.0, 1.0 / Hn_pinv(i, i));
    const double sigma = std::sqrt(std::max(0.0, cov_pred(i, i)));
    const double res = parameter_resolution(p.name);
    p.score = score;
    if (score < th.unobservable || sigma > 100 * res) {
      p.verdict = Verdict::unobservable;
      if (d(i) == 0) p.note = "the data carry no information on it";
      else if (score < th.unobservable) p.note = "confounded with other parameters";
      else p.note = fmt::format("1-sigma {:.6g} is far above the {:.6g} that matters", sigma, res);
    } else if (score < th.weak || sigma > 10 * res) {
      p.verdict = Verdict::weak;
      if (score < th.weak) p.note = "strongly correlated with other parameters";
      else p.note = fmt::format("1-sigma {:.6g} is large against the {:.6g} that matters", sigma, res);
    } else {
      p.verdict = Verdict::observable;
    }
    out.per_dimension.push_back(p);
  }

  // Weakest directions in parameter names.
  for (Eigen::Index k = 0; k < std::min<Eigen::Index>(n, 3); ++k) {
    WeakDirection w;
    w.relative_eigenvalue = lam(k) / lam_max;
    std::vector<std::pair<double, std::string>> parts;
    for (Eigen::Index i = 0; i < n; ++i) parts.emplace_back(V(i, k), info.names[static_cast<size_t>(i)]);
    std::sort(parts.begin(), parts.end(),
              [](const auto& a, const auto& b) { return std::abs(a.first) > std::abs(b.first); });
    for (size_t m = 0; m < parts.size() && m < 3; ++m) {
      if (m > 0 && std::abs(parts[m].first) < 0.2) break;
      w.description += fmt::format("{}{:.2f} {}", m ? (parts[m].first * parts[0].first < 0 ? " - " : " + ") : "",
                                   std::abs(parts[m].first), parts[m].second);
    }
    out.weakest.push_back(w);
  }
  return out;
}

void excitation(const std::vector<ImuSample>& imu, const Eigen::Vector3d& bg, ObservabilityReport& out) {
  if (imu.size() < 3) return;
  Eigen::Vector3d sum_w2 = Eigen::Vector3d::Zero(), sum_a2 = Eigen::Vector3d::Zero(), rot = Eigen::Vector3d::Zero();
  size_t n_a = 0;
  for (size_t k = 1; k < imu.size(); ++k) {
    const double dt = 1e-9 * static_cast<double>(imu[k].t_ns - imu[k - 1].t_ns);
    if (dt <= 0) continue;
    const Eigen::Vector3d w = imu[k].gyro_radps - bg;
    sum_w2 += w.cwiseAbs2();
    rot += w.cwiseAbs() * dt;
    // Angular acceleration over a 5-sample baseline (noise at 200 Hz would dominate 1 sample).
    if (k >= 5) {
      const double dt5 = 1e-9 * static_cast<double>(imu[k].t_ns - imu[k - 5].t_ns);
      sum_a2 += ((imu[k].gyro_radps - imu[k - 5].gyro_radps) / dt5).cwiseAbs2();
      ++n_a;
    }
  }
  out.angular_rate_rms_radps = (sum_w2 / static_cast<double>(imu.size() - 1)).cwiseSqrt();
  if (n_a) out.angular_accel_rms_radps2 = (sum_a2 / static_cast<double>(n_a)).cwiseSqrt();
  out.rotation_excitation_deg = rot * kRadToDeg;
}

namespace {

// Held directions are what calib/add_hold_prior holds, so they are shaped for how it holds them:
// it is stiff (1e3 per resolution) and is added per block set, once for {rotation, gyro bias,
// time offset} (with the rotation costs) and once for {translation, accelerometer bias} (step 2),
// each time restricted to that set's columns. A direction with components in both sets is
// therefore held as two separate directions, and a small component becomes a stiff prior of its
// own: the yaw-only lever-arm direction carried a 1e-4 rotation component (noise in the predicted
// information), which pinned R_imu_cam's yaw to its closed-form start with ~6 % of the data's
// information there (the held yaw came out at 6 % of the start's error: 0.32-0.74 deg on the
// yaw-only preset, independent of the lever-arm prior).
//
// Holding any vector w with w.v != 0 removes the null direction v from the solve, so each
// direction is restricted to its dominant block set (the other set's part is estimated instead),
// and components below 1 % are dropped (moving the held coordinate by 100 resolutions moves them
// by less than one). Directions mostly outside both sets (gravity, scale: add_hold_prior has no
// blocks for them) are left as they are.
bool in_first_hold_set(const std::string& name) {
  const ParameterGroup g = parameter_group(name);
  return g == ParameterGroup::rotation || g == ParameterGroup::gyro_bias || g == ParameterGroup::time_offset;
}
bool in_second_hold_set(const std::string& name) {
  const ParameterGroup g = parameter_group(name);
  return g == ParameterGroup::translation || g == ParameterGroup::accel_bias;
}

Eigen::VectorXd shape_held_direction(Eigen::VectorXd v, const std::vector<std::string>& names) {
  double first = 0, second = 0;
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    const std::string& n = names[static_cast<size_t>(i)];
    if (in_first_hold_set(n)) first += v(i) * v(i);
    if (in_second_hold_set(n)) second += v(i) * v(i);
  }
  const double total = v.squaredNorm();
  if (total <= 0 || std::max(first, second) < 0.01 * total) return v;
  const bool keep_first = first >= second;
  constexpr double kNegligible = 0.01;
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    const std::string& n = names[static_cast<size_t>(i)];
    const bool kept_set = keep_first ? in_first_hold_set(n) : in_second_hold_set(n);
    if (!kept_set || std::abs(v(i)) < kNegligible * std::sqrt(total)) v(i) = 0.0;
  }
  return v / v.norm();
}

// A held solve's information includes the hold prior's stiffness: the data's alone is that
// minus the hold's (calib/hold_prior.hpp), for `measured` and, when over the same names,
// `predicted_in` (`predicted` is left as it is otherwise).
void remove_hold_information(const HoldSpec& held, const Step1State& state, const CalibrationResult& r,
                             const Information& measured, const Information& predicted_in, Information& info,
                             Information& predicted) {
  const Eigen::Vector3d* p = r.p_imu_cam_m ? &*r.p_imu_cam_m : nullptr;
  const Eigen::Vector3d* ba = r.accel_bias_mps2 ? &*r.accel_bias_mps2 : nullptr;
  info = without_hold(measured, hold_information(held, state, p, ba, measured.names));
  if (predicted_in.names == measured.names)
    predicted = without_hold(predicted_in, hold_information(held, state, p, ba, predicted_in.names));
}

// Sigmas per group from the covariance: a vector parameter's sigma only when every component is
// determined (not unobservable); scalar groups take their worst component.
void fill_sigmas(const ParameterVerdicts& pv, CalibrationResult& r) {
  std::map<ParameterGroup, std::vector<size_t>> groups;
  for (size_t i = 0; i < pv.per_dimension.size(); ++i) groups[parameter_group(pv.per_dimension[i].name)].push_back(i);
  auto sig3 = [&](ParameterGroup g, double unit) -> std::optional<Eigen::Vector3d> {
    auto it = groups.find(g);
    if (it == groups.end() || it->second.size() != 3) return std::nullopt;
    Eigen::Vector3d s;
    for (int k = 0; k < 3; ++k) {
      const size_t i = it->second[static_cast<size_t>(k)];
      if (pv.per_dimension[i].verdict == Verdict::unobservable) return std::nullopt;
      s(k) = std::sqrt(pv.covariance(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(i))) * unit;
    }
    return s;
  };
  auto sig1 = [&](ParameterGroup g, double unit) -> std::optional<double> {
    auto it = groups.find(g);
    if (it == groups.end()) return std::nullopt;
    double worst = 0;
    for (size_t i : it->second) {
      if (pv.per_dimension[i].verdict == Verdict::unobservable) return std::nullopt;
      worst = std::max(worst, std::sqrt(pv.covariance(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(i))));
    }
    return worst * unit;
  };
  r.sigma.rotation_deg = sig3(ParameterGroup::rotation, kRadToDeg);
  r.sigma.gyro_bias_radps = sig3(ParameterGroup::gyro_bias, 1.0);
  r.sigma.time_offset_s = sig1(ParameterGroup::time_offset, 1.0);
  r.sigma.clock_drift_ppm = sig1(ParameterGroup::clock_drift, 1.0);
  r.sigma.translation_m = sig3(ParameterGroup::translation, 1.0);
  r.sigma.accel_bias_mps2 = sig3(ParameterGroup::accel_bias, 1.0);
  r.sigma.gravity_direction_deg = sig1(ParameterGroup::gravity, kRadToDeg);
  if (auto s = sig1(ParameterGroup::scale, 1.0)) r.sigma.scale = *s * r.scale;
  // Accelerometer scale: per estimated axis (accel_scale.x/y/z), 0 on the held axes; none when
  // any estimated axis is unobservable.
  r.sigma.accel_scale.reset();
  if (auto it = groups.find(ParameterGroup::accel_scale); it != groups.end()) {
    Eigen::Vector3d sa = Eigen::Vector3d::Zero();
    bool determined = true;
    for (size_t i : it->second) {
      const std::string& name = pv.per_dimension[i].name;
      const int axis = name.back() - 'x';
      const double sigma = std::sqrt(pv.covariance(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(i)));
      if (pv.per_dimension[i].verdict == Verdict::unobservable) determined = false;
      else if (name == "accel_scale.all") sa.setConstant(sigma);  // one common factor
      else if (axis >= 0 && axis <= 2) sa(axis) = sigma;
    }
    if (determined) r.sigma.accel_scale = sa;
  }
  // The other intrinsics per estimated entry (accel_misalignment.yx|zx|zy, gyro_matrix.<row><col>),
  // 0 where held; none when any estimated entry is unobservable.
  r.sigma.accel_misalignment.reset();
  r.sigma.gyro_correction.reset();
  if (auto it = groups.find(ParameterGroup::imu_matrix); it != groups.end()) {
    Eigen::Vector3d sm = Eigen::Vector3d::Zero();
    Eigen::Matrix3d st = Eigen::Matrix3d::Zero();
    bool determined = true, any_m = false, any_t = false;
    for (size_t i : it->second) {
      const std::string& name = pv.per_dimension[i].name;
      const double sigma = std::sqrt(pv.covariance(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(i)));
      if (pv.per_dimension[i].verdict == Verdict::unobservable) determined = false;
      const std::string entry = name.substr(name.find('.') + 1);
      if (name.rfind("gyro_matrix.", 0) == 0 && entry.size() == 2) {
        st(entry[0] - 'x', entry[1] - 'x') = sigma;
        any_t = true;
      } else {
        sm(entry == "yx" ? 0 : entry == "zx" ? 1 : 2) = sigma;
        any_m = true;
      }
    }
    if (determined && any_m) r.sigma.accel_misalignment = sm;
    if (determined && any_t) r.sigma.gyro_correction = st;
  }
}

// The unobservable directions to hold: eigenvectors of the resolution-scaled information
// S H S (S = diag(resolution)) of P whose 1-sigma sqrt(f / lambda) exceeds 100 resolutions, the
// time-offset axis when unobservable, and the single-axis rotation; each shaped for the hold and
// orthonormalised. Sets hold.names, hold.resolution and hold.directions.
void fill_hold_directions(const Information& P, const ParameterVerdicts& pv, const SingleAxisCheck& axis,
                          HoldSpec& hold) {
  const Eigen::Index n = P.H.rows();
  Eigen::VectorXd res(n);
  for (Eigen::Index i = 0; i < n; ++i) res(i) = parameter_resolution(P.names[static_cast<size_t>(i)]);
  const Eigen::MatrixXd Hs = res.asDiagonal() * P.H * res.asDiagonal();
  const SymmetricEigen eig = symmetric_eigen(Hs);
  const double lam_max = std::max(eig.values.maxCoeff(), 1e-300);
  std::vector<Eigen::VectorXd> dirs;
  for (Eigen::Index k = 0; k < n; ++k) {
    const double lam = eig.values(k);
    // sigma along the direction, in resolution units: sqrt(f / lambda) > 100.
    if (lam < 1e-12 * lam_max || pv.variance_factor / std::max(lam, 1e-300) > 1e4)
      dirs.push_back(eig.vectors.col(k));
  }
  for (size_t i = 0; i < pv.per_dimension.size(); ++i)
    if (pv.per_dimension[i].name == "time_offset_s" && pv.per_dimension[i].verdict == Verdict::unobservable) {
      Eigen::VectorXd e = Eigen::VectorXd::Zero(n);
      e(static_cast<Eigen::Index>(i)) = 1.0;
      dirs.push_back(e);
    }
  if (axis.symmetric) {  // rotation about the axis, at its initial value
    Eigen::VectorXd e = Eigen::VectorXd::Zero(n);
    for (Eigen::Index i = 0; i < n; ++i) e(i) = rotation_axis_component(P.names[static_cast<size_t>(i)], axis.axis_cam);
    if (e.norm() > 0.5) dirs.push_back(e / e.norm());
  }
  // Shape each for the hold (shape_held_direction), orthonormalise (modified Gram-Schmidt,
  // which keeps vectors inside one block set there), dropping dependent rows.
  std::vector<Eigen::VectorXd> basis;
  for (Eigen::VectorXd v : dirs) {
    const Eigen::VectorXd raw = v;
    v = shape_held_direction(v, P.names);
    const double dropped = std::sqrt(std::max(0.0, 1.0 - std::pow(raw.dot(v) / raw.norm(), 2)));
    if (dropped > 1e-9)
      log::debug("held direction shaped for the hold: dropped " + std::to_string(dropped) + " of its norm");
    for (const auto& b : basis) v -= b.dot(v) * b;
    if (v.norm() > 1e-6) basis.push_back(shape_held_direction(v.normalized(), P.names));
  }
  hold.names = P.names;
  hold.resolution = res;
  hold.directions.resize(static_cast<Eigen::Index>(basis.size()), n);
  for (size_t k = 0; k < basis.size(); ++k) hold.directions.row(static_cast<Eigen::Index>(k)) = basis[k].transpose();
}

}  // namespace

void apply_uncertainty_and_observability(const Information& measured, const Information& predicted_in,
                                         const std::vector<ImuSample>& imu, const std::vector<StampedPose>& poses,
                                         const Step1State& state, const SolverOptions& solver,
                                         const ObservabilityThresholds& thresholds, bool estimate_full,
                                         CalibrationResult& r, HoldSpec* hold) {
  ObservabilityReport& o = r.observability;
  o.analysed = true;
  o.thresholds_weak = thresholds.weak;
  o.thresholds_unobservable = thresholds.unobservable;
  o.thresholds_single_axis_snr = thresholds.single_axis_snr;
  excitation(imu, state.gyro_bias_radps, o);
  const HoldSpec& held = solver.hold;
  const bool held_solve = !held.empty() && held.names == measured.names;
  Information info = measured, predicted = predicted_in;
  if (held_solve) remove_hold_information(held, state, r, measured, predicted_in, info, predicted);
  // Math (this file), then the policy's overrides (observability_policy.hpp).
  ParameterVerdicts pv = analyse_information(info, predicted, thresholds);
  const double snr = time_offset_excitation_snr(r.rates, solver.imu_noise.gyro_noise_density_radps_sqrthz);
  o.time_offset_excitation_snr = snr;
  mark_time_offset_excitation(snr, pv);
  SingleAxisCheck axis;  // symmetric stays false unless checked
  if (estimate_full && r.gravity_world_mps2)
    axis = apply_single_axis_check(imu, poses, state, solver, thresholds, r, pv);
  if (held_solve) apply_held_prior(info, held, thresholds.held_prior_sigma, pv, r);
  o.weakest_directions = pv.weakest;
  r.sigma.variance_factor = pv.variance_factor;
  fill_sigmas(pv, r);

  // Parameters in the report: each estimated dimension, plus the fixed / not-estimated ones.
  o.parameters = pv.per_dimension;
  add_fixed_parameters(solver, estimate_full, o);
  const bool degenerate = advise_unobservable(pv, axis, o);
  if (degenerate) r.status = Status::degenerate;
  if (hold && degenerate) fill_hold_directions(predicted.H.rows() == info.H.rows() ? predicted : info, pv, axis, *hold);
}

}  // namespace camimu
