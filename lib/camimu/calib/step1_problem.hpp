// The Ceres side of step 1 (calib/step1.hpp): the robust loss, the rotation block and problem,
// and the global blocks for the information matrix. Used by the step-1 and step-2 solvers.
#pragma once
#include <ceres/solver.h>

#include <memory>
#include <vector>

#include "camimu/calib/cost_storage.hpp"
#include "camimu/calib/hold_prior.hpp"
#include "camimu/calib/information.hpp"
#include "camimu/calib/rotation_normal_equations.hpp"
#include "camimu/calib/rotation_residual.hpp"
#include "camimu/calib/solver_options.hpp"
#include "camimu/calib/step1.hpp"

namespace camimu {

// Robust loss for a residual with `dof` components (nullptr when disabled).
ceres::LossFunction* make_loss(const SolverOptions& options, int dof);

// Adds the rotation residuals summed by `sums` (part of the problem's evaluation callback) as one
// compressed block, the hold prior (cost functions in `storage`), the manifold and fixed blocks.
void add_rotation_block(ceres::Problem& problem, CostStorage& storage, const RotationNormalEquations& sums,
                        double* q_xyzw, double* gyro_bias, double* time_offset, double* clock_drift,
                        ceres::Manifold* quaternion_manifold, const SolverOptions& options);

// A rotation-only problem over `intervals` (robust loss per interval from `options`); the
// intervals, blocks and manifold must outlive it.
struct RotationProblem {
  CostStorage costs;
  std::unique_ptr<RotationNormalEquations> sums;
  std::unique_ptr<ceres::Problem> problem;
};
std::unique_ptr<RotationProblem> make_rotation_problem(const std::vector<RotationInterval>& intervals, double* q_xyzw,
                                                       double* gyro_bias, double* time_offset, double* clock_drift,
                                                       ceres::Manifold* quaternion_manifold,
                                                       const SolverOptions& options);

// The step-1 global blocks that are not fixed, with their tangent names.
std::vector<GlobalBlock> step1_global_blocks(double* q_xyzw, double* gyro_bias, double* time_offset,
                                             double* clock_drift, const SolverOptions& options);

}  // namespace camimu
