// Uncertainty of a held solve: what the estimated parameters owe to the held directions' priors.
//
// When the motion leaves directions undetermined, the pipeline solves again with those
// directions held at a prior (calib/hold_prior.hpp). Every other parameter is then determined
// only GIVEN the held values: e.g. on a turntable (one axis, no sideways acceleration) the
// rotation about the axis is held, and the lever arm's direction turns with it; with yaw-only
// hand-held motion, by contrast, the yaw does not move with the held lever arm (1e-5 deg/mm).
// The held solve's own information
// treats the held directions as known exactly; here they are known to a prior 1-sigma instead.
//
// Coordinates (resolution-scaled z = S^-1 x, S = diag(resolution), as in HoldSpec): the held
// coordinates h = V z (V: k x n, orthonormal rows) and the rest o = U z (U: an orthonormal basis
// of the complement), so z = U^T o + V^T h and, with H_z = S H S of the data alone,
//   H_oo = U H_z U^T,   H_oh = U H_z V^T.
// The held solve minimises over o at fixed h, so
//   o*(h) moves as  d o / d h = -H_oo^-1 H_oh     (the sensitivity),
//   d z / d h = V^T - U^T H_oo^-1 H_oh          (n x k),
// and with h ~ N(h_prior, Sigma_h) independent of the data (a prior, not a measurement):
//   Cov_z = f U^T H_oo^-1 U + (dz/dh) Sigma_h (dz/dh)^T,   Cov_x = S Cov_z S,
// f the variance factor, Sigma_h = V S^-1 diag(sigma_prior^2) S^-1 V^T the per-parameter prior
// projected onto the held coordinates. The data's own information along h (H_hh) does not enter:
// along an unobservable direction it is noise (docs/observability.md), which is why it was held.
#pragma once
#include <Eigen/Core>
#include <string>
#include <vector>

#include "camimu/calib/hold_information.hpp"
#include "camimu/calib/hold_spec.hpp"
#include "camimu/calib/information.hpp"
#include "camimu/calib/step1_state.hpp"
#include "camimu/analysis/calibration_result.hpp"
#include "camimu/analysis/observability_options.hpp"
#include "camimu/calib/solver_options.hpp"

namespace camimu {

// Defaults of the held-direction priors (1-sigma), used for every field `configured` leaves unset.
// Rationale (docs/observability.md):
//   translation 0.05 m without a configured extrinsic (camera-IMU lever arms of hand-held rigs
//     and robots are a few cm to ~10 cm: EuRoC's is 7 cm), 0.01 m when extrinsic.initial_T_imu_cam
//     gives one (a measured or CAD value; set it lower for a trusted CAD value);
//   time offset 0.02 s (unsynchronised camera/IMU offsets: exposure, transport, a few to 20 ms);
//   accelerometer bias 0.2 m/s^2 (~20 mg, consumer MEMS turn-on bias);
//   gyro bias 0.01 rad/s (~0.6 deg/s, consumer MEMS turn-on bias);
//   rotation 10 deg without a configured extrinsic (the closed-form value along an undetermined
//     axis is arbitrary), 1 deg with one.
HeldPriorSigmas resolve_held_prior_sigmas(const HeldPriorSigmas& configured, bool has_initial_extrinsic);

// Prior 1-sigma per tangent dimension (rad, rad/s, s, m, m/s^2; gravity 0.1 rad, log scale 0.1),
// from fully resolved sigmas.
Eigen::VectorXd prior_sigma_per_dimension(const std::vector<std::string>& names, const HeldPriorSigmas& sigmas);

// info - hold: H, the whitened sum of squares and the residual count of the data alone.
Information without_hold(const Information& info, const Information& hold);

struct HeldPropagation {
  Eigen::MatrixXd covariance;   // n x n, tangent units (Cov_x above)
  Eigen::MatrixXd sensitivity;  // n x k: d x / d h_k, tangent unit per scaled unit of held coordinate k
  Eigen::VectorXd held_sigma;   // k: prior 1-sigma of each held coordinate, scaled units
};

// Cov_x and dx/dh above, from the data-only information H over spec.names (variance factor f).
HeldPropagation propagate_held_prior(const Eigen::MatrixXd& H, double variance_factor, const HoldSpec& spec,
                                     const Eigen::VectorXd& prior_sigma);

// One entry per (estimated parameter, held direction) whose shift per prior sigma is at least
// `min_fraction` of the parameter's resolution; parameters flagged in `skip` (the held ones) are
// left out. Display units as in calibration.yaml (rotation and gravity direction in deg).
std::vector<HeldDependence> held_dependences(const HeldPropagation& prop, const HoldSpec& spec,
                                             const std::vector<bool>& skip, double min_fraction);

// "0.71 translation_m.x - 0.70 translation_m.z": the held direction k in parameter names.
std::string held_direction_description(const HoldSpec& spec, Eigen::Index k);

}  // namespace camimu
