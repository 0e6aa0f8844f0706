// Coarse time alignment of the camera trajectory against the gyro, before any extrinsic is known.
//
// Angular-rate norms do not depend on R_imu_cam, so they can be compared directly:
//   camera:  c_k = |Log(R_k^T R_{k+1})| / (t_{k+1} - t_k), for each pair of consecutive poses;
//   gyro:    g_k(d) = |mean of gyro over [t_k + d, t_{k+1} + d]| (a box filter that matches the
//            camera's finite difference), from a cumulative integral of the gyro.
// With t_imu = t_cam + offset, the score of a candidate offset d is the zero-mean normalised
// cross-correlation (Pearson) of c_k against g_k(d) over the pairs inside the IMU span.
// The search: first the whole overlap (every shift leaving a third of the shorter stream in
// common; binned rates, FFT cross-correlation, exact scores near the best distinct peaks, which the
// rotation misfit settles; sync/rotation_misfit.hpp), unless search_window_s restricts it; its
// shift's whole seconds are reported as clock_offset_s. Then, around that shift (or the stamps'
// own alignment), a coarse grid over +-1 s (or +-search_window_s) at k grid steps (k = max(4,
// camera interval / (4 grid steps)), so at least 4 points fall inside the correlation lobe), the
// grid step over +-2 coarse steps around the coarse peak, and a parabola through the best fine
// value and its two neighbours. docs/time_alignment.md.
// Cost: linear in the IMU samples plus pairs x (window / coarse step); the whole-span search adds
// O(n log n) in the number of bins (about a camera period, at most 0.1 s) and the misfit of at
// most five candidates, O(poses log IMU samples) each. The gyro integral is resampled at about the
// IMU period (or at grid_step_s when that is finer), one 3-vector per node.
#pragma once
#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "camimu/core/types.hpp"

namespace camimu {

struct TimeAlignmentOptions {
  // > 0: search only +- this around the stamps' own alignment (or around the clock-base shift of
  // streams that do not overlap); 0: every shift that leaves a third of the shorter stream in common.
  double search_window_s = 0.0;
  double grid_step_s = 0.0;  // fine search step; 0: the median IMU period
  bool detect_clock_offset = true;
  int num_threads = 1;  // for the gyro orientation; the pipeline sets solver.num_threads (not an option of its own)
};

// A distinct peak of the whole-span search (time_alignment.cpp, settle_whole_span).
struct OffsetCandidate {
  double total_offset_s = 0.0;   // t_imu = t_cam + total_offset_s (coarse: within 2 bins)
  double correlation = 0.0;      // exact rate-norm correlation at it
  double rotation_misfit = NAN;  // sync/rotation_misfit.hpp; NaN when not evaluated
  bool chosen = false;
};

struct TimeAlignment {
  std::string search;                                   // "whole_overlap" or "window"
  std::vector<OffsetCandidate> candidates;              // whole-span peaks, best correlation first
  std::array<double, 2> searched_range_s = {NAN, NAN};  // of total shifts, whole-span search
  double search_window_s = 0.0;                         // the local passes' +- window
  // Half width of the chosen peak's lobe on the coarse curve (down to half its height): how far
  // the coarse offset can be from the step-1 cost's minimum.
  double peak_half_width_s = 0.0;
  // A restricted window's miss: the whole-overlap shift whose rotations agree (misfit below 1/2)
  // when it lies outside the window; NaN otherwise. A refusal then names the offset as its cause.
  double agreeing_shift_outside_window_s = NAN;
  double clock_offset_s = 0.0;    // whole seconds, non-zero only for different clock bases
  double time_offset_s = 0.0;     // fine offset: t_imu = t_cam + clock_offset_s + time_offset_s
  double peak_correlation = 0.0;  // Pearson correlation at the best fine-grid offset, in [-1, 1]
  // Best coarse-grid value outside the main peak's lobe (the coarse points around the peak down
  // to where the curve first drops below half the peak); -1 when every point is inside the lobe.
  double second_peak_correlation = 0.0;
  bool weak_peak = false;  // peak below 0.5 or second peak above 0.9 x peak
  // For plots: the coarse grid over the window with the fine grid around the peak merged in,
  // ascending, relative to clock_offset_s; correlation floored at -1 (also where too few pairs
  // overlap). Its maximum is peak_correlation.
  std::vector<double> curve_offsets_s;
  std::vector<double> curve_correlation;
  std::vector<std::string> warnings;
};

TimeAlignment align_time(const std::vector<ImuSample>& imu, const std::vector<StampedPose>& poses,
                         const TimeAlignmentOptions& options);

}  // namespace camimu
