// Coarse time alignment of the camera trajectory against the gyro, before any extrinsic is known.
//
// Angular-rate norms do not depend on R_imu_cam, so they can be compared directly:
//   camera:  c_k = |Log(R_k^T R_{k+1})| / (t_{k+1} - t_k), at the midpoint stamp of each pair;
//   gyro:    g(t) = |mean of gyro over the same window length centred at t| (a box filter that
//            matches the camera's finite difference), from a cumulative integral of the gyro.
// With t_imu = t_cam + offset, the score of a candidate offset d is the zero-mean normalised
// cross-correlation (Pearson) of c_k against g(t_k + d) over the pairs inside the IMU span.
// The best grid offset is refined by a parabola through the peak and its two neighbours.
// When the streams do not overlap (different clock bases), the whole span is searched first and
// the whole-second part of the shift is reported separately as clock_offset_s.
#pragma once
#include <cstdint>
#include <vector>

#include "camimu/core/types.hpp"

namespace camimu {

struct TimeAlignmentOptions {
  double search_window_s = 1.0;  // +- around 0 (or around the clock-base shift)
  double grid_step_s = 0.0;      // 0: the median IMU period
  bool detect_clock_offset = true;
};

struct TimeAlignment {
  double clock_offset_s = 0.0;   // whole seconds, non-zero only for different clock bases
  double time_offset_s = 0.0;    // fine offset: t_imu = t_cam + clock_offset_s + time_offset_s
  double peak_correlation = 0.0; // Pearson correlation at the peak, in [-1, 1]
  double second_peak_correlation = 0.0;  // best value outside the main peak's lobe
  bool weak_peak = false;        // peak below 0.5 or not clearly above the second peak
  std::vector<double> curve_offsets_s;   // the searched grid (fine search), for plots
  std::vector<double> curve_correlation;
  std::vector<std::string> warnings;
};

TimeAlignment align_time(const std::vector<ImuSample>& imu, const std::vector<StampedPose>& poses,
                         const TimeAlignmentOptions& options);

}  // namespace camimu
