#include "camimu/analysis/observability_policy.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include <fmt/format.h>

#include "camimu/analysis/held_prior.hpp"
#include "camimu/calib/sphere_tangent.hpp"
#include "camimu/core/log.hpp"
#include "camimu/core/units.hpp"

namespace camimu {

std::string short_number(double v) { return fmt::format("{:.2g}", v); }

double rotation_axis_component(const std::string& name, const Eigen::Vector3d& axis_cam) {
  if (name == "rotation.x") return axis_cam.x();
  if (name == "rotation.y") return axis_cam.y();
  if (name == "rotation.z") return axis_cam.z();
  return 0.0;
}

namespace {

// "0.071 deg per mm": held translations read per mm, everything else per its own unit.
std::string rate_text(const HeldDependence& d) {
  if (d.held_unit == "m") return short_number(std::abs(d.per_held_unit) * 1e-3) + " " + d.parameter_unit + " per mm";
  if (d.held_unit == "s") return short_number(std::abs(d.per_held_unit) * 1e-3) + " " + d.parameter_unit + " per ms";
  if (d.held_unit == "prior_sigma")
    return short_number(d.shift_per_prior_sigma) + " " + d.parameter_unit + " per prior sigma";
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
void mark_axis_symmetry(const SingleAxisCheck& axis, const Eigen::Vector3d& gravity_world,
                        const std::optional<Eigen::Vector3d>& p_imu_cam_m, ParameterVerdicts& pv) {
  const std::string why = fmt::format(
      "all rotation is about one axis and the IMU does not accelerate across it (off-axis rate {:.2g}x, cross-axis "
      "acceleration {:.2g}x the noise): R_imu_cam, gravity and the lever arm about the axis are an exact symmetry of "
      "the cost",
      axis.off_axis_rate_snr, axis.cross_axis_accel_snr.value_or(0));
  // Gravity tangent coordinates of the ambient change -n x u (u = g / |g|).
  Eigen::Vector2d g_tangent = Eigen::Vector2d::Zero();
  const Eigen::Vector3d u = gravity_world.normalized();
  const Eigen::Vector3d dg = -axis.axis_world.cross(u);
  if (dg.norm() > 0.1) {
    const Eigen::Matrix<double, 3, 2, Eigen::RowMajor> J = sphere_plus_jacobian(u);
    g_tangent = (J.transpose() * J).ldlt().solve(J.transpose() * dg);
    g_tangent.normalize();
  }
  // The lever arm turns with the rotation (p -> Exp(theta n_b) p): its direction about the axis
  // is free too once it is off the axis by more than its 2 mm resolution.
  Eigen::Vector3d dp = Eigen::Vector3d::Zero();
  if (p_imu_cam_m && axis.axis_imu.cross(*p_imu_cam_m).norm() > 2e-3)
    dp = axis.axis_imu.cross(*p_imu_cam_m).normalized();
  for (auto& p : pv.per_dimension) {
    double c = rotation_axis_component(p.name, axis.axis_cam);
    if (p.name == "translation_m.x") c = dp.x();
    if (p.name == "translation_m.y") c = dp.y();
    if (p.name == "translation_m.z") c = dp.z();
    if (p.name == "gravity.tangent_a") c = g_tangent.x();
    if (p.name == "gravity.tangent_b") c = g_tangent.y();
    if (std::abs(c) < 0.1 || p.verdict == Verdict::unobservable) continue;  // an unobservable one keeps its reason
    p.verdict = Verdict::unobservable;
    p.note = why;
  }
}

}  // namespace

void mark_time_offset_excitation(double snr, ParameterVerdicts& pv) {
  for (auto& p : pv.per_dimension) {
    if (p.name != "time_offset_s") continue;
    if (snr < 3.0) {
      p.verdict = Verdict::unobservable;
      p.note = fmt::format("the angular rate barely changes (excitation {:.3g}x the gyro noise; needs > 10)", snr);
    } else if (snr < 10.0 && p.verdict == Verdict::observable) {
      p.verdict = Verdict::weak;
      p.note = fmt::format("little angular acceleration (excitation {:.3g}x the gyro noise)", snr);
    }
  }
}

SingleAxisCheck apply_single_axis_check(const std::vector<ImuSample>& imu, const std::vector<StampedPose>& poses,
                                        const Step1State& state, const SolverOptions& solver,
                                        const ObservabilityThresholds& thresholds, CalibrationResult& r,
                                        ParameterVerdicts& pv) {
  ObservabilityReport& o = r.observability;
  const SingleAxisCheck axis = check_single_axis(
      r.rates, imu, poses, state, solver.imu_noise.gyro_noise_density_radps_sqrthz,
      solver.imu_noise.accel_noise_density_mps2_sqrthz,
      std::max(1.0, solver.rotation_sigma_scale) * solver.rotation_noise_deg / kRadToDeg, thresholds.single_axis_snr);
  o.single_axis_analysed = axis.analysed;
  o.rotation_axis_imu = axis.axis_imu;
  o.off_axis_rate_snr = axis.off_axis_rate_snr;
  o.cross_axis_accel_snr = axis.cross_axis_accel_snr;
  log::debug("single-axis check: axis_imu " + short_number(axis.axis_imu.x()) + " " + short_number(axis.axis_imu.y()) +
             " " + short_number(axis.axis_imu.z()) + ", off-axis rate snr " + short_number(axis.off_axis_rate_snr) +
             ", cross-axis accel snr " +
             (axis.cross_axis_accel_snr ? short_number(*axis.cross_axis_accel_snr) : "not computed"));
  if (axis.symmetric) mark_axis_symmetry(axis, *r.gravity_world_mps2, r.p_imu_cam_m, pv);
  return axis;
}

void apply_held_prior(const Information& data, const HoldSpec& spec, const HeldPriorSigmas& sigmas,
                      ParameterVerdicts& pv, CalibrationResult& r) {
  const HeldPropagation prop =
      propagate_held_prior(data.H, pv.variance_factor, spec, prior_sigma_per_dimension(spec.names, sigmas));
  pv.covariance = prop.covariance;
  for (Eigen::Index k = 0; k < prop.sensitivity.cols(); ++k) {
    std::ostringstream dbg;
    dbg << "held direction " << k << " (" << held_direction_description(spec, k) << "), prior sigma "
        << prop.held_sigma(k)
        << " resolutions; d parameter / d held [tangent unit per resolution]: " << prop.sensitivity.col(k).transpose();
    log::debug(dbg.str());
  }
  std::vector<bool> skip(spec.names.size());
  for (size_t i = 0; i < skip.size(); ++i)
    skip[i] = pv.per_dimension[i].verdict == Verdict::unobservable ||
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
    if (p.verdict == Verdict::observable && std::sqrt(std::max(0.0, prop.covariance(i, i))) > 10 * spec.resolution(i))
      p.verdict = Verdict::weak;
    strong[d.held].push_back(&d);
  }
  for (const auto& [held, deps] : strong) {
    bool rotation = false;
    std::string list;
    for (const HeldDependence* d : deps) {
      rotation = rotation || parameter_group(d->parameter) == ParameterGroup::rotation;
      list += (list.empty() ? "" : ", ") + d->parameter + " (" + rate_text(*d) + ")";
    }
    const bool lever_arm = deps.front()->held_lever_arm;  // one held direction per entry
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

void add_fixed_parameters(const SolverOptions& so, bool estimate_full, ObservabilityReport& o) {
  auto add_state = [&](const std::string& name, Verdict verdict, const std::string& note) {
    ParameterObservability p;
    p.name = name;
    p.verdict = verdict;
    p.note = note;
    o.parameters.push_back(p);
  };
  if (so.fix_rotation) add_state("rotation", Verdict::fixed, "held at the configured value");
  if (so.fix_gyro_bias) add_state("gyro_bias", Verdict::fixed, "held at the configured value");
  if (so.fix_time_offset) add_state("time_offset_s", Verdict::fixed, "held at the configured value");
  if (!estimate_full) {
    add_state("translation_m", Verdict::not_estimated, "rotation-only run");
  } else {
    if (so.fix_translation) add_state("translation_m", Verdict::fixed, "held at the configured value");
    if (!so.free_scale) add_state("scale", Verdict::fixed, "scale: fixed (metric trajectory)");
  }
}

bool advise_unobservable(const ParameterVerdicts& pv, const SingleAxisCheck& axis, ObservabilityReport& o) {
  bool degenerate = false;
  std::map<ParameterGroup, bool> advised;
  for (const auto& p : pv.per_dimension) {
    if (p.verdict != Verdict::unobservable) continue;
    degenerate = true;
    const ParameterGroup g = parameter_group(p.name);
    if (advised[g]) continue;
    advised[g] = true;
    if (g == ParameterGroup::rotation && axis.symmetric)
      o.advice.push_back("R_imu_cam about the rotation axis (IMU frame [" + short_number(axis.axis_imu.x()) + ", " +
                         short_number(axis.axis_imu.y()) + ", " + short_number(axis.axis_imu.z()) +
                         "]) is not determined: all rotation is about that one axis and the IMU does not accelerate "
                         "across it. Rotate about a second axis, or move the sensor sideways while it rotates.");
    else if (g == ParameterGroup::gravity && axis.symmetric)
      o.advice.push_back(
          "gravity about the rotation axis is not determined (single-axis rotation without sideways "
          "acceleration): rotate about a second axis, or move the sensor sideways while it rotates.");
    else if (g == ParameterGroup::rotation)
      o.advice.push_back("R_imu_cam is not determined: rotate the sensor about at least two different axes.");
    else if (g == ParameterGroup::time_offset)
      o.advice.push_back(
          "time_offset_s is not determined: vary the angular rate (accelerate and decelerate the "
          "rotation, e.g. shake about several axes); a constant rate cannot reveal a time shift.");
    else if (g == ParameterGroup::gyro_bias)
      o.advice.push_back("the gyro bias is not determined: record rotation about all axes with varying rate.");
    else if (g == ParameterGroup::translation)
      o.advice.push_back("p_imu_cam (" + p.name +
                         ") is not determined: rotate about at least two non-parallel axes "
                         "(a yaw-only or planar motion leaves the translation along the rotation axis free).");
    else if (g == ParameterGroup::accel_bias)
      o.advice.push_back("the accelerometer bias (" + p.name +
                         ") is not determined: tilt the sensor (roll and pitch) "
                         "so gravity is seen along different IMU axes; or fix it with accel_bias.fixed: true.");
    else if (g == ParameterGroup::gravity)
      o.advice.push_back("gravity is not determined: tilt the sensor about two horizontal axes.");
    else if (g == ParameterGroup::scale)
      o.advice.push_back("the trajectory scale is not determined: accelerate the camera (change speed/direction).");
    else if (g == ParameterGroup::clock_drift)
      o.advice.push_back(
          "the clock drift is not determined: record longer with a varying angular rate throughout, or hold it "
          "(--clock-drift fixed or auto).");
    else if (g == ParameterGroup::accel_scale)
      o.advice.push_back("the accelerometer scale (" + p.name +
                         ") is not determined: tilt the sensor so gravity is seen along every IMU axis, or use "
                         "--imu-intrinsics auto (estimates only what the motion determines) or none.");
    else if (g == ParameterGroup::imu_matrix)
      o.advice.push_back("the IMU intrinsics entry " + p.name +
                         " is not determined: rotate fast about every axis and turn the sensor so that gravity "
                         "falls along each of its axes, or use --imu-intrinsics auto or none.");
  }
  return degenerate;
}

}  // namespace camimu
