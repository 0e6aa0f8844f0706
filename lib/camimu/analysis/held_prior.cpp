#include "camimu/analysis/held_prior.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>

#include <fmt/format.h>

#include "camimu/core/symmetric_eigen.hpp"
#include "camimu/core/units.hpp"

namespace camimu {
namespace {

// Display unit of a parameter group (calibration.yaml's): value_display = value_tangent * per_tangent.
struct DisplayUnit {
  std::string unit;
  double per_tangent = 1.0;
};
DisplayUnit display_unit(ParameterGroup group) {
  switch (group) {
    case ParameterGroup::rotation:
    case ParameterGroup::gravity: return {"deg", kRadToDeg};
    case ParameterGroup::translation: return {"m", 1.0};
    case ParameterGroup::time_offset: return {"s", 1.0};
    case ParameterGroup::gyro_bias: return {"rad/s", 1.0};
    case ParameterGroup::accel_bias: return {"m/s^2", 1.0};
    case ParameterGroup::clock_drift: return {"ppm", 1.0};
    case ParameterGroup::scale:
    case ParameterGroup::accel_scale:
    case ParameterGroup::imu_matrix:
    case ParameterGroup::other: break;
  }
  return {"1", 1.0};
}

// The group a held direction lies in (none when it mixes groups): components above 1 %.
std::optional<ParameterGroup> direction_group(const HoldSpec& spec, Eigen::Index k) {
  std::optional<ParameterGroup> g;
  for (Eigen::Index i = 0; i < spec.directions.cols(); ++i) {
    if (std::abs(spec.directions(k, i)) <= 0.01) continue;
    const ParameterGroup gi = parameter_group(spec.names[static_cast<size_t>(i)]);
    if (g && gi != *g) return std::nullopt;
    g = gi;
  }
  return g;
}

}  // namespace

HeldPriorSigmas resolve_held_prior_sigmas(const HeldPriorSigmas& c, bool has_initial_extrinsic) {
  HeldPriorSigmas s;
  s.translation_m = c.translation_m.value_or(has_initial_extrinsic ? 0.01 : 0.05);
  s.time_offset_s = c.time_offset_s.value_or(0.02);
  s.accel_bias_mps2 = c.accel_bias_mps2.value_or(0.2);
  s.gyro_bias_radps = c.gyro_bias_radps.value_or(0.01);
  s.rotation_deg = c.rotation_deg.value_or(has_initial_extrinsic ? 1.0 : 10.0);
  return s;
}

Eigen::VectorXd prior_sigma_per_dimension(const std::vector<std::string>& names, const HeldPriorSigmas& sigmas) {
  const HeldPriorSigmas s = resolve_held_prior_sigmas(sigmas, false);  // no-op when resolved
  Eigen::VectorXd out(static_cast<Eigen::Index>(names.size()));
  for (size_t i = 0; i < names.size(); ++i) {
    const ParameterGroup g = parameter_group(names[i]);
    double v = 0.1;  // gravity direction [rad], log scale
    if (g == ParameterGroup::rotation) v = *s.rotation_deg / kRadToDeg;
    else if (g == ParameterGroup::gyro_bias) v = *s.gyro_bias_radps;
    else if (g == ParameterGroup::time_offset) v = *s.time_offset_s;
    else if (g == ParameterGroup::translation) v = *s.translation_m;
    else if (g == ParameterGroup::accel_bias) v = *s.accel_bias_mps2;
    out(static_cast<Eigen::Index>(i)) = v;
  }
  return out;
}

Information without_hold(const Information& info, const Information& hold) {
  Information out = info;
  if (hold.H.rows() != info.H.rows()) return out;
  out.H = info.H - hold.H;
  out.weighted_sum_sq = std::max(0.0, info.weighted_sum_sq - hold.weighted_sum_sq);
  out.num_residuals = info.num_residuals - hold.num_residuals;
  return out;
}

HeldPropagation propagate_held_prior(const Eigen::MatrixXd& H, double f, const HoldSpec& spec,
                                     const Eigen::VectorXd& prior_sigma) {
  HeldPropagation out;
  const Eigen::Index n = H.rows(), k = spec.directions.rows();
  const Eigen::VectorXd& s = spec.resolution;
  const Eigen::MatrixXd& V = spec.directions;
  // U: orthonormal complement of V's rows, the unit eigenvectors of I - V^T V (eigenvalues:
  // k zeros, then n - k ones, ascending).
  const SymmetricEigen proj = symmetric_eigen(Eigen::MatrixXd::Identity(n, n) - V.transpose() * V);
  const Eigen::MatrixXd U = proj.vectors.rightCols(n - k).transpose();
  const Eigen::MatrixXd Hz = s.asDiagonal() * H * s.asDiagonal();
  const Eigen::MatrixXd Hoo_inv = scaled_pseudo_inverse(U * Hz * U.transpose());
  const Eigen::MatrixXd Hoh = U * Hz * V.transpose();
  const Eigen::MatrixXd dz_dh = V.transpose() - U.transpose() * (Hoo_inv * Hoh);  // n x k
  const Eigen::VectorXd prior_scaled = prior_sigma.cwiseQuotient(s);
  const Eigen::MatrixXd Sigma_h = V * prior_scaled.cwiseAbs2().asDiagonal() * V.transpose();  // k x k
  const Eigen::MatrixXd cov_z = f * U.transpose() * Hoo_inv * U + dz_dh * Sigma_h * dz_dh.transpose();
  out.covariance = s.asDiagonal() * cov_z * s.asDiagonal();
  out.sensitivity = s.asDiagonal() * dz_dh;
  out.held_sigma = Sigma_h.diagonal().cwiseMax(0.0).cwiseSqrt();
  return out;
}

std::string held_direction_description(const HoldSpec& spec, Eigen::Index k) {
  std::vector<std::pair<double, std::string>> parts;
  for (Eigen::Index i = 0; i < spec.directions.cols(); ++i)
    if (std::abs(spec.directions(k, i)) > 0.01)
      parts.emplace_back(spec.directions(k, i), spec.names[static_cast<size_t>(i)]);
  std::sort(parts.begin(), parts.end(),
            [](const auto& a, const auto& b) { return std::abs(a.first) > std::abs(b.first); });
  if (parts.size() == 1) return parts.front().second;
  std::string o;
  for (size_t m = 0; m < parts.size(); ++m)
    o += fmt::format("{}{:.2f} {}", m ? (parts[m].first * parts[0].first < 0 ? " - " : " + ") : "",
                     std::abs(parts[m].first), parts[m].second);
  return o;
}

std::vector<HeldDependence> held_dependences(const HeldPropagation& prop, const HoldSpec& spec,
                                             const std::vector<bool>& skip, double min_fraction) {
  std::vector<HeldDependence> out;
  for (Eigen::Index k = 0; k < spec.directions.rows(); ++k) {
    const std::optional<ParameterGroup> hg = direction_group(spec, k);
    // Held coordinate in its own unit: z-units times the group's resolution (all components share
    // it); a direction mixing groups is expressed per prior sigma instead.
    double held_res = 0;
    for (Eigen::Index i = 0; i < spec.directions.cols() && hg; ++i)
      if (parameter_group(spec.names[static_cast<size_t>(i)]) == *hg) held_res = spec.resolution(i);
    const DisplayUnit hu = display_unit(hg.value_or(ParameterGroup::other));
    bool has_translation = false;  // a component held_direction_description names
    for (Eigen::Index i = 0; i < spec.directions.cols(); ++i)
      has_translation =
          has_translation || (std::abs(spec.directions(k, i)) > 0.01 &&
                              parameter_group(spec.names[static_cast<size_t>(i)]) == ParameterGroup::translation);
    for (Eigen::Index i = 0; i < prop.sensitivity.rows(); ++i) {
      if (skip[static_cast<size_t>(i)]) continue;
      const double shift_tangent = std::abs(prop.sensitivity(i, k)) * prop.held_sigma(k);
      if (!(shift_tangent >= min_fraction * spec.resolution(i))) continue;
      HeldDependence d;
      d.parameter = spec.names[static_cast<size_t>(i)];
      d.held = held_direction_description(spec, k);
      d.held_lever_arm = has_translation;
      const DisplayUnit pu = display_unit(parameter_group(d.parameter));
      d.parameter_unit = pu.unit;
      d.shift_per_prior_sigma = shift_tangent * pu.per_tangent;
      if (!hg || held_res <= 0) {
        d.held_unit = "prior_sigma";
        d.held_prior_sigma = 1.0;
        d.per_held_unit = prop.sensitivity(i, k) * prop.held_sigma(k) * pu.per_tangent;
      } else {
        d.held_unit = hu.unit;
        d.held_prior_sigma = prop.held_sigma(k) * held_res * hu.per_tangent;
        d.per_held_unit = prop.sensitivity(i, k) * pu.per_tangent / (held_res * hu.per_tangent);
      }
      out.push_back(d);
    }
  }
  return out;
}

}  // namespace camimu
