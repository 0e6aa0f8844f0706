#include "camimu/analysis/observability.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include <ceres/sphere_manifold.h>

#include "camimu/analysis/held_prior.hpp"
#include "camimu/analysis/single_axis.hpp"
#include "camimu/core/log.hpp"
#include "camimu/core/units.hpp"

namespace camimu {
namespace {


// Smallest change of each parameter that matters, in its tangent unit.
double resolution(const std::string& name) {
  if (name.rfind("rotation", 0) == 0) return 1e-3;          // rad (0.06 deg)
  if (name.rfind("gyro_bias", 0) == 0) return 1e-3;         // rad/s
  if (name == "time_offset_s") return 1e-3;                 // s
  if (name.rfind("translation_m", 0) == 0) return 2e-3;     // m
  if (name.rfind("gravity", 0) == 0) return 1e-3;           // rad of direction (unit sphere tangent)
  if (name == "log_scale") return 1e-3;                     // 0.1 %
  if (name.rfind("accel_bias", 0) == 0) return 2e-2;        // m/s^2
  return 1.0;
}

std::string group_of(const std::string& name) { return name.substr(0, name.find('.')); }

}  // namespace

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
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(Hn);
  z.lam = eig.eigenvalues();
  z.V = eig.eigenvectors();
  z.lam_max = std::max(z.lam.maxCoeff(), 1e-300);
  z.inv_lam.resize(n);
  for (Eigen::Index k = 0; k < n; ++k) z.inv_lam(k) = z.lam(k) > 1e-12 * z.lam_max ? 1.0 / z.lam(k) : 0.0;
  z.pinv = z.V * z.inv_lam.asDiagonal() * z.V.transpose();
  return z;
}
}  // namespace

double time_offset_excitation_snr(const RateSeries& rates, double density) {
  const size_t n = rates.gyro_radps.size();
  if (n < 3 || density <= 0) return 0.0;
  std::vector<double> dts;
  for (size_t k = 1; k < n; ++k) dts.push_back(rates.t_s[k] - rates.t_s[k - 1]);
  std::nth_element(dts.begin(), dts.begin() + dts.size() / 2, dts.end());
  const double dt = std::max(dts[dts.size() / 2], 1e-6);
  double sum = 0;
  for (size_t k = 1; k < n; ++k) sum += (rates.gyro_radps[k] - rates.gyro_radps[k - 1]).squaredNorm();
  const double rms = std::sqrt(sum / static_cast<double>(n - 1));
  return rms / (std::sqrt(6.0) * density / std::sqrt(dt));
}

ParameterVerdicts analyse_information(const Information& info, const Information& predicted,
                                      const ObservabilityThresholds& th) {
  ParameterVerdicts out;
  const Eigen::Index n = info.H.rows();
  if (n == 0) return out;
  const int dof = info.num_residuals - info.num_parameters;
  out.variance_factor = dof > 0 ? std::max(1.0, info.weighted_sum_sq / dof) : 1.0;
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
    const double res = resolution(p.name);
    p.score = score;
    std::ostringstream note;
    if (score < th.unobservable || sigma > 100 * res) {
      p.verdict = "unobservable";
      if (d(i) == 0) note << "the data carry no information on it";
      else if (score < th.unobservable) note << "confounded with other parameters";
      else note << "1-sigma " << sigma << " is far above the " << res << " that matters";
    } else if (score < th.weak || sigma > 10 * res) {
      p.verdict = "weak";
      if (score < th.weak) note << "strongly correlated with other parameters";
      else note << "1-sigma " << sigma << " is large against the " << res << " that matters";
    } else {
      p.verdict = "observable";
    }
    p.note = note.str();
    out.per_dimension.push_back(p);
  }

  // Weakest directions in parameter names.
  for (Eigen::Index k = 0; k < std::min<Eigen::Index>(n, 3); ++k) {
    WeakDirection w;
    w.relative_eigenvalue = lam(k) / lam_max;
    std::vector<std::pair<double, std::string>> parts;
    for (Eigen::Index i = 0; i < n; ++i) parts.emplace_back(V(i, k), info.names[static_cast<size_t>(i)]);
    std::sort(parts.begin(), parts.end(), [](const auto& a, const auto& b) { return std::abs(a.first) > std::abs(b.first); });
    std::ostringstream s;
    s.precision(2);
    for (size_t m = 0; m < parts.size() && m < 3; ++m) {
      if (m > 0 && std::abs(parts[m].first) < 0.2) break;
      s << (m ? (parts[m].first * parts[0].first < 0 ? " - " : " + ") : "") << std::fixed << std::abs(parts[m].first)
        << " " << parts[m].second;
    }
    w.description = s.str();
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
  return name.rfind("rotation", 0) == 0 || name.rfind("gyro_bias", 0) == 0 || name == "time_offset_s";
}
bool in_second_hold_set(const std::string& name) {
  return name.rfind("translation_m", 0) == 0 || name.rfind("accel_bias_mps2", 0) == 0;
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

std::string short_number(double v) {
  std::ostringstream o;
  o.precision(2);
  o << v;
  return o.str();
}

// "0.071 deg per mm": held translations read per mm, everything else per its own unit.
std::string rate_text(const HeldDependence& d) {
  if (d.held_unit == "m") return short_number(std::abs(d.per_held_unit) * 1e-3) + " " + d.parameter_unit + " per mm";
  if (d.held_unit == "s") return short_number(std::abs(d.per_held_unit) * 1e-3) + " " + d.parameter_unit + " per ms";
  if (d.held_unit == "prior_sigma") return short_number(d.shift_per_prior_sigma) + " " + d.parameter_unit + " per prior sigma";
  return short_number(std::abs(d.per_held_unit)) + " " + d.parameter_unit + " per " + d.held_unit;
}

std::string prior_text(const HeldDependence& d) {
  if (d.held_unit == "prior_sigma") return "its prior 1-sigma";
  return "its prior 1-sigma " + short_number(d.held_prior_sigma) + " " + d.held_unit;
}

// The components of the symmetry's direction (analysis/single_axis.hpp) become unobservable:
// rotation.* along the camera-frame axis (the rotation tangent is the right perturbation
// R_imu_cam Exp(d), and Exp(theta n_b) R_imu_cam = R_imu_cam Exp(theta R_cam_imu n_b)), and
// gravity.* along the tangent of -n x g, translation_m.* along n_b x p. Components below 10 % of
// their direction are left.
// The component of the camera-frame axis on a rotation tangent dimension (0 for other names).
double rotation_axis_component(const std::string& name, const Eigen::Vector3d& axis_cam) {
  if (name == "rotation.x") return axis_cam.x();
  if (name == "rotation.y") return axis_cam.y();
  if (name == "rotation.z") return axis_cam.z();
  return 0.0;
}

void mark_axis_symmetry(const SingleAxisCheck& axis, const Eigen::Vector3d& gravity_world,
                        const std::optional<Eigen::Vector3d>& p_imu_cam_m, ParameterVerdicts& pv) {
  std::ostringstream why;
  why.precision(2);
  why << "all rotation is about one axis and the IMU does not accelerate across it (off-axis rate "
      << axis.off_axis_rate_snr << "x, cross-axis acceleration " << axis.cross_axis_accel_snr.value_or(0)
      << "x the noise): R_imu_cam, gravity and the lever arm about the axis are an exact symmetry of the cost";
  // Gravity tangent coordinates of the ambient change -n x u (u = g / |g|).
  Eigen::Vector2d g_tangent = Eigen::Vector2d::Zero();
  const Eigen::Vector3d u = gravity_world.normalized();
  const Eigen::Vector3d dg = -axis.axis_world.cross(u);
  if (dg.norm() > 0.1) {
    ceres::SphereManifold<3> sphere;
    Eigen::Matrix<double, 3, 2, Eigen::RowMajor> J;
    sphere.PlusJacobian(u.data(), J.data());
    g_tangent = (J.transpose() * J).ldlt().solve(J.transpose() * dg);
    g_tangent.normalize();
  }
  // The lever arm turns with the rotation (p -> Exp(theta n_b) p): its direction about the axis
  // is free too once it is off the axis by more than its 2 mm resolution.
  Eigen::Vector3d dp = Eigen::Vector3d::Zero();
  if (p_imu_cam_m && axis.axis_imu.cross(*p_imu_cam_m).norm() > 2e-3) dp = axis.axis_imu.cross(*p_imu_cam_m).normalized();
  for (auto& p : pv.per_dimension) {
    double c = rotation_axis_component(p.name, axis.axis_cam);
    if (p.name == "translation_m.x") c = dp.x();
    if (p.name == "translation_m.y") c = dp.y();
    if (p.name == "translation_m.z") c = dp.z();
    if (p.name == "gravity.tangent_a") c = g_tangent.x();
    if (p.name == "gravity.tangent_b") c = g_tangent.y();
    if (std::abs(c) < 0.1 || p.verdict == "unobservable") continue;  // an unobservable one keeps its reason
    p.verdict = "unobservable";
    p.note = why.str();
  }
}

// Held solve (config.solver.hold set): the sigmas become the held-prior propagation of
// analysis/held_prior.hpp; a parameter that moves by at least its resolution per prior sigma of
// a held direction gets a note (and `weak` when its propagated sigma exceeds 10 resolutions), and
// one warning per held direction says what depends on it and how to fix it.
void apply_held_prior(const Information& data, const HoldSpec& spec, const HeldPriorSigmas& sigmas,
                      ParameterVerdicts& pv, CalibrationResult& r) {
  const HeldPropagation prop =
      propagate_held_prior(data.H, pv.variance_factor, spec, prior_sigma_per_dimension(spec.names, sigmas));
  pv.covariance = prop.covariance;
  for (Eigen::Index k = 0; k < prop.sensitivity.cols(); ++k) {
    std::ostringstream dbg;
    dbg << "held direction " << k << " (" << held_direction_description(spec, k) << "), prior sigma "
        << prop.held_sigma(k) << " resolutions; d parameter / d held [tangent unit per resolution]: "
        << prop.sensitivity.col(k).transpose();
    log::debug(dbg.str());
  }
  std::vector<bool> skip(spec.names.size());
  for (size_t i = 0; i < skip.size(); ++i)
    skip[i] = pv.per_dimension[i].verdict == "unobservable" ||
              spec.directions.col(static_cast<Eigen::Index>(i)).cwiseAbs().maxCoeff() > 0.5;
  // Listed from a tenth of the resolution per prior sigma; noted from one resolution.
  r.observability.held_prior_dependence = held_dependences(prop, spec, skip, 0.1);
  std::map<std::string, std::vector<const HeldDependence*>> strong;  // per held direction
  std::map<std::string, Eigen::Index> index;
  for (size_t i = 0; i < spec.names.size(); ++i) index[spec.names[i]] = static_cast<Eigen::Index>(i);
  for (const HeldDependence& d : r.observability.held_prior_dependence) {
    const Eigen::Index i = index[d.parameter];
    const double shift_tangent = d.shift_per_prior_sigma / (d.parameter_unit == "deg" ? kRadToDeg : 1.0);
    if (shift_tangent < spec.resolution(i)) continue;
    ParameterObservability& p = pv.per_dimension[static_cast<size_t>(i)];
    const std::string note = "determined only given the held " + d.held + " prior: moves " + rate_text(d) + " of it (" +
                             prior_text(d) + " is included in its sigma)";
    p.note = p.note.empty() ? note : note + "; " + p.note;
    if (p.verdict == "observable" && std::sqrt(std::max(0.0, prop.covariance(i, i))) > 10 * spec.resolution(i))
      p.verdict = "weak";
    strong[d.held].push_back(&d);
  }
  for (const auto& [held, deps] : strong) {
    bool rotation = false;
    std::string list;
    for (const HeldDependence* d : deps) {
      rotation = rotation || d->parameter.rfind("rotation", 0) == 0;
      list += (list.empty() ? "" : ", ") + d->parameter + " (" + rate_text(*d) + ")";
    }
    const bool lever_arm = held.find("translation_m") != std::string::npos;
    std::string w;
    if (rotation && lever_arm)
      w = "R_imu_cam about the single rotation axis is determined only given the held lever-arm prior (" + held +
          "): " + list + "; the rotation sigma includes " + prior_text(*deps.front()) +
          ". To determine it, rotate about a second axis, or give the lever arm from CAD or a measurement "
          "(extrinsic.initial_T_imu_cam; its uncertainty in observability.held_prior_sigma.translation_m).";
    else
      w = list + (deps.size() == 1 ? " is" : " are") + " determined only given the held " + held + " prior (" +
          prior_text(*deps.front()) + ", included in the sigmas). Record motion that determines " + held +
          ", or configure a better prior (initial value and observability.held_prior_sigma).";
    r.warnings.push_back(w);
  }
}

}  // namespace

void apply_uncertainty_and_observability(const Information& measured, const Information& predicted_in,
                                         const std::vector<ImuSample>& imu,
                                         const std::vector<StampedPose>& poses, const Step1State& state,
                                         const SolverOptions& solver, const ObservabilityThresholds& thresholds,
                                         bool estimate_full, CalibrationResult& r, HoldSpec* hold) {
  ObservabilityReport& o = r.observability;
  o.analysed = true;
  o.thresholds_weak = thresholds.weak;
  o.thresholds_unobservable = thresholds.unobservable;
  o.thresholds_single_axis_snr = thresholds.single_axis_snr;
  excitation(imu, state.gyro_bias_radps, o);
  // A held solve's information includes the hold prior's stiffness: analyse the data alone.
  const HoldSpec& held = solver.hold;
  const bool held_solve = !held.empty() && held.names == measured.names;
  Information info = measured, predicted = predicted_in;
  if (held_solve) {
    const Eigen::Vector3d* p = r.p_imu_cam_m ? &*r.p_imu_cam_m : nullptr;
    const Eigen::Vector3d* ba = r.accel_bias_mps2 ? &*r.accel_bias_mps2 : nullptr;
    info = without_hold(measured, hold_information(held, state, p, ba, measured.names));
    if (predicted_in.names == measured.names)
      predicted = without_hold(predicted_in, hold_information(held, state, p, ba, predicted_in.names));
  }
  ParameterVerdicts pv = analyse_information(info, predicted, thresholds);
  // The time offset also needs angular acceleration above the gyro noise.
  const double snr = time_offset_excitation_snr(r.rates, solver.imu_noise.gyro_noise_density_radps_sqrthz);
  o.time_offset_excitation_snr = snr;
  for (auto& p : pv.per_dimension) {
    if (p.name != "time_offset_s") continue;
    std::ostringstream note;
    note.precision(3);
    if (snr < 3.0) {
      p.verdict = "unobservable";
      note << "the angular rate barely changes (excitation " << snr << "x the gyro noise; needs > 10)";
      p.note = note.str();
    } else if (snr < 10.0 && p.verdict == "observable") {
      p.verdict = "weak";
      note << "little angular acceleration (excitation " << snr << "x the gyro noise)";
      p.note = note.str();
    }
  }
  // Single-axis rotation without acceleration across the axis: R_imu_cam about the axis and
  // gravity about it are not determined, whatever the local information says.
  SingleAxisCheck axis;  // symmetric stays false unless checked
  if (estimate_full && r.gravity_world_mps2) {
    axis = check_single_axis(r.rates, imu, poses, state, solver.imu_noise.gyro_noise_density_radps_sqrthz,
                             solver.imu_noise.accel_noise_density_mps2_sqrthz,
                             std::max(1.0, solver.rotation_sigma_scale) * solver.rotation_noise_deg / kRadToDeg,
                             thresholds.single_axis_snr);
    o.single_axis_analysed = axis.analysed;
    o.rotation_axis_imu = axis.axis_imu;
    o.off_axis_rate_snr = axis.off_axis_rate_snr;
    o.cross_axis_accel_snr = axis.cross_axis_accel_snr;
    log::debug("single-axis check: axis_imu " + short_number(axis.axis_imu.x()) + " " + short_number(axis.axis_imu.y()) +
               " " + short_number(axis.axis_imu.z()) + ", off-axis rate snr " + short_number(axis.off_axis_rate_snr) +
               ", cross-axis accel snr " + (axis.cross_axis_accel_snr ? short_number(*axis.cross_axis_accel_snr) : "not computed"));
    if (axis.symmetric) mark_axis_symmetry(axis, *r.gravity_world_mps2, r.p_imu_cam_m, pv);
  }
  if (held_solve) apply_held_prior(info, held, thresholds.held_prior_sigma, pv, r);
  o.weakest_directions = pv.weakest;
  r.sigma.variance_factor = pv.variance_factor;

  // Group verdicts: a vector parameter takes its worst component's verdict; sigma only when
  // every component is determined.
  std::map<std::string, std::vector<size_t>> groups;
  for (size_t i = 0; i < pv.per_dimension.size(); ++i) groups[group_of(pv.per_dimension[i].name)].push_back(i);
  auto sig3 = [&](const std::string& g, double unit) -> std::optional<Eigen::Vector3d> {
    auto it = groups.find(g);
    if (it == groups.end() || it->second.size() != 3) return std::nullopt;
    Eigen::Vector3d s;
    for (int k = 0; k < 3; ++k) {
      const size_t i = it->second[static_cast<size_t>(k)];
      if (pv.per_dimension[i].verdict == "unobservable") return std::nullopt;
      s(k) = std::sqrt(pv.covariance(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(i))) * unit;
    }
    return s;
  };
  auto sig1 = [&](const std::string& g, double unit) -> std::optional<double> {
    auto it = groups.find(g);
    if (it == groups.end()) return std::nullopt;
    double worst = 0;
    for (size_t i : it->second) {
      if (pv.per_dimension[i].verdict == "unobservable") return std::nullopt;
      worst = std::max(worst, std::sqrt(pv.covariance(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(i))));
    }
    return worst * unit;
  };
  r.sigma.rotation_deg = sig3("rotation", kRadToDeg);
  r.sigma.gyro_bias_radps = sig3("gyro_bias", 1.0);
  r.sigma.time_offset_s = sig1("time_offset_s", 1.0);
  r.sigma.translation_m = sig3("translation_m", 1.0);
  r.sigma.accel_bias_mps2 = sig3("accel_bias_mps2", 1.0);
  r.sigma.gravity_direction_deg = sig1("gravity", kRadToDeg);
  if (auto s = sig1("log_scale", 1.0)) r.sigma.scale = *s * r.scale;

  // Parameters in the report: each estimated dimension, plus the fixed / not-estimated ones.
  o.parameters = pv.per_dimension;
  const SolverOptions& so = solver;
  auto add_state = [&](const std::string& name, const std::string& verdict, const std::string& note) {
    ParameterObservability p;
    p.name = name;
    p.verdict = verdict;
    p.note = note;
    o.parameters.push_back(p);
  };
  if (so.fix_rotation) add_state("rotation", "fixed", "held at the configured value");
  if (so.fix_gyro_bias) add_state("gyro_bias", "fixed", "held at the configured value");
  if (so.fix_time_offset) add_state("time_offset_s", "fixed", "held at the configured value");
  if (!estimate_full) {
    add_state("translation_m", "not_estimated", "rotation-only run");
  } else {
    if (so.fix_translation) add_state("translation_m", "fixed", "held at the configured value");
    if (!so.free_scale) add_state("scale", "fixed", "scale: fixed (metric trajectory)");
  }

  bool degenerate = false;
  std::map<std::string, bool> advised;
  for (const auto& p : pv.per_dimension) {
    if (p.verdict != "unobservable") continue;
    degenerate = true;
    const std::string g = group_of(p.name);
    if (advised[g]) continue;
    advised[g] = true;
    if (g == "rotation" && axis.symmetric)
      o.advice.push_back("R_imu_cam about the rotation axis (IMU frame [" + short_number(axis.axis_imu.x()) + ", " +
                         short_number(axis.axis_imu.y()) + ", " + short_number(axis.axis_imu.z()) +
                         "]) is not determined: all rotation is about that one axis and the IMU does not accelerate "
                         "across it. Rotate about a second axis, or move the sensor sideways while it rotates.");
    else if (g == "gravity" && axis.symmetric)
      o.advice.push_back("gravity about the rotation axis is not determined (single-axis rotation without sideways "
                         "acceleration): rotate about a second axis, or move the sensor sideways while it rotates.");
    else if (g == "rotation")
      o.advice.push_back("R_imu_cam is not determined: rotate the sensor about at least two different axes.");
    else if (g == "time_offset_s")
      o.advice.push_back("time_offset_s is not determined: vary the angular rate (accelerate and decelerate the "
                         "rotation, e.g. shake about several axes); a constant rate cannot reveal a time shift.");
    else if (g == "gyro_bias")
      o.advice.push_back("the gyro bias is not determined: record rotation about all axes with varying rate.");
    else if (g == "translation_m")
      o.advice.push_back("p_imu_cam (" + p.name + ") is not determined: rotate about at least two non-parallel axes "
                         "(a yaw-only or planar motion leaves the translation along the rotation axis free).");
    else if (g == "accel_bias_mps2")
      o.advice.push_back("the accelerometer bias (" + p.name + ") is not determined: tilt the sensor (roll and pitch) "
                         "so gravity is seen along different IMU axes; or fix it with accel_bias.fixed: true.");
    else if (g == "gravity")
      o.advice.push_back("gravity is not determined: tilt the sensor about two horizontal axes.");
    else if (g == "log_scale")
      o.advice.push_back("the trajectory scale is not determined: accelerate the camera (change speed/direction).");
  }
  if (degenerate) r.status = "degenerate";

  if (hold && degenerate) {
    const Information& P = predicted.H.rows() == info.H.rows() ? predicted : info;
    const Eigen::Index n = P.H.rows();
    Eigen::VectorXd res(n);
    for (Eigen::Index i = 0; i < n; ++i) res(i) = resolution(P.names[static_cast<size_t>(i)]);
    const Eigen::MatrixXd Hs = res.asDiagonal() * P.H * res.asDiagonal();
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(Hs);
    const double lam_max = std::max(eig.eigenvalues().maxCoeff(), 1e-300);
    std::vector<Eigen::VectorXd> dirs;
    for (Eigen::Index k = 0; k < n; ++k) {
      const double lam = eig.eigenvalues()(k);
      // sigma along the direction, in resolution units: sqrt(f / lambda) > 100.
      if (lam < 1e-12 * lam_max || pv.variance_factor / std::max(lam, 1e-300) > 1e4) dirs.push_back(eig.eigenvectors().col(k));
    }
    for (size_t i = 0; i < pv.per_dimension.size(); ++i)
      if (pv.per_dimension[i].name == "time_offset_s" && pv.per_dimension[i].verdict == "unobservable") {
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
      if (dropped > 1e-9) log::debug("held direction shaped for the hold: dropped " + std::to_string(dropped) + " of its norm");
      for (const auto& b : basis) v -= b.dot(v) * b;
      if (v.norm() > 1e-6) basis.push_back(shape_held_direction(v.normalized(), P.names));
    }
    hold->names = P.names;
    hold->resolution = res;
    hold->directions.resize(static_cast<Eigen::Index>(basis.size()), n);
    for (size_t k = 0; k < basis.size(); ++k) hold->directions.row(static_cast<Eigen::Index>(k)) = basis[k].transpose();
  }
}

}  // namespace camimu
