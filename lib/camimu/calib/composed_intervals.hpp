// Rows over several poses composed from the consecutive intervals' preintegrations
// (imu/preintegration.hpp compose()), instead of integrating the IMU samples again: a row
// i -> i + stride is the product of the consecutive intervals i, i + 1, ..., i + stride - 1. On
// EuRoC's 200 Hz IMU and 20 Hz poses that is 10 times fewer steps than preintegrate() per row.
#pragma once
#include <cstddef>

#include "camimu/calib/step1.hpp"

namespace camimu {

// The accel-term rows of `consecutive` (built with accel terms, stride 1) over `stride` poses,
// starting at the poses of `chains` evenly spread phases (i mod stride), as build_intervals()
// chooses them. A row is left out when one of its consecutive intervals is missing (a gap or
// outside the IMU span). Only preintegrated, pose_i and pose_j are filled (no rotation rows).
IntervalSet compose_intervals(const IntervalSet& consecutive, size_t stride, size_t chains, int num_threads);

// Step 2's rows over `stride` poses as build_intervals(imu, poses, lin, options, true, stride,
// chains) gives them, composed from `consecutive` (built at the same lin with accel terms): the
// preintegrations above, each with its rotation row (rotation_row) and offset-coupling rates.
// Composition is exact for dR, dv, dp and their bias Jacobians; the covariance composes the
// consecutive intervals' (independent noise), where integrating again would merge the noise over
// coarser steps across the row. On 1 h at 1 kHz / 30 Hz with 13-pose rows on 4 chains this
// replaces four passes over the 3.6 M samples (3.5 s) by 1.2 M compositions.
IntervalSet compose_rows(const IntervalSet& consecutive, const std::vector<StampedPose>& poses, const Step1State& lin,
                         const SolverOptions& options, size_t stride, size_t chains);

}  // namespace camimu
