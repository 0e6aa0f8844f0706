// Holding unobservable directions at their prior (or initial) values.
//
// When the motion leaves directions of the parameter space undetermined (observability analysis),
// the solve is repeated with a stiff prior along exactly those directions, so the estimate along
// them stays at the stated prior instead of drifting with noise, while every other direction is
// still estimated. With the tangent difference of each held block from its hold value,
//   d = [Log(q_hold^-1 q); b_g - b_g_hold; t - t_hold; p - p_hold; b_a - b_a_hold],
// (resolution-scaled, d_s = S^-1 d), the residual is  r = w V d_s  for unit direction rows V.
// Jacobians: d(Log(q_hold^-1 q Exp(e)))/de = J_r^-1(d_q) (lifted to ambient with 4 P(q)^T),
// identity for the Euclidean blocks.
#pragma once
#include <ceres/cost_function.h>
#include <ceres/problem.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "camimu/calib/cost_storage.hpp"
#include "camimu/calib/hold_spec.hpp"

namespace camimu {

// Adds the hold residual for the parts of `spec` that touch the given blocks (no-op when empty).
// The cost function lives in `storage`.
void add_hold_prior(ceres::Problem& problem, CostStorage& storage, const HoldSpec& spec, const HoldBlocks& blocks,
                    double weight = 1e3);

}  // namespace camimu
