// Which reading of the input files fits? Each plausible misreading is undone on the data as read
// and judged by the data itself (docs/formats.md, "Which reading fits"):
//   trajectory: the quaternion's order (x-first, w-first), its direction (R_world_cam,
//     R_cam_world) and, with --estimate full, the position's meaning (camera centre, or the
//     translation of T_cam_world);
//   IMU: gyro and accelerometer columns swapped, gyro in deg/s vs rad/s, and a time unit off by
//     10^3 in either file; accelerometer g vs m/s^2 from the median |a| against gravity.
// Rotation readings are judged by how well gyro and camera rotations agree after a quick step 1
// (closed-form rotation and gyro bias at the offset found by re-aligning that reading:
// analysis/rotation_agreement.hpp, the same test calibrate accepts by). Position readings are
// judged by a full calibration (free scale) for the readings the rotation test cannot separate:
// by the significance of the scale, i.e. how much of the accelerometer the motion explains;
// screened first over 5 s, so that only a reading that clearly stands out gets the full solve.
// The rotation fits and the solves run on the configured threads (solver.num_threads).
// Nothing here changes what calibrate does: it reports the best reading and exits 3.
#pragma once
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "camimu/core/types.hpp"
#include "camimu/pipeline/config.hpp"

namespace camimu {

struct Reading {
  std::string what;  // "quaternion w-first, R_cam_world, position = camera centre"
  bool as_configured = false;
  // The rotation test: median residual / median rotation (analysis/rotation_agreement.hpp).
  double rotation_residual_ratio = HUGE_VAL;
  double rotation_excess_ratio = HUGE_VAL;
  bool rotation_agrees = false;
  double time_offset_s = 0;
  // The step-2 test (position readings only), a full calibration with free scale: how strongly
  // the trajectory's motion explains the accelerometer, scale / sigma(scale). A misread rotation
  // or position turns the motion against the specific force and the scale collapses toward 0
  // (measured: correct readings 95 (phone D1), 696 (EuRoC MH_01), 748 (TUM-VI room1); the
  // rotation-equivalent misreadings 9.6-15, or no scale at all). The rms residual is shown too,
  // but a collapsed scale makes it small, so it does not rank.
  std::optional<double> scale_significance;
  std::optional<double> position_rms_m;
  std::optional<double> scale;            // that solve's scale: metric = scale x trajectory units
  std::string position_note;              // when step 2 could not run on this reading
  std::vector<std::string> config_lines;  // the YAML that selects this reading
  std::vector<std::string> flags;         // the command-line flags for it ("--flag value" each)
};

struct ReadingReport {
  std::vector<Reading> ranked;     // best first
  std::vector<std::string> notes;  // evidence outside the ranking (accelerometer units)
  // With the scale fixed, when the positions fit only at a scale far from 1: the finding and the fix
  // (notes holds it too, as "scale: " + scale_advice); "" otherwise.
  std::string scale_advice;
  bool configured_is_best = true;  // false: another reading fits clearly better
};

// `imu` and `trajectory` as read with `config`'s formats. fit_positions: also compare the
// position meanings by free-scale calibrations (the slow part: a 5 s screen of each tied
// reading, then 60 s solves of the one that stands out, or of all when none does).
ReadingReport rank_readings(const ImuSeries& imu, const Trajectory& trajectory, const CalibrateConfig& config,
                            bool fit_positions);

// For a trajectory read with a column map (format generic), where the quaternion order is the
// user's: the reading rotation-equivalent to the one given (the other order with the other
// direction) and the other position meaning, each judged by a free-scale solve against the
// reading as given. Returns the alternative when its scale significance is kClearlyBetter (3)
// times the given one's, else nothing. Three solves over the first 60 s of poses.
std::optional<Reading> better_equivalent_reading(const ImuSeries& imu, const Trajectory& trajectory,
                                                 const CalibrateConfig& config);

// The accelerometer's units judged from the median |a| against gravity: "" when they fit, else
// the finding and the setting that fixes it ("... looks like g: set imu.accel_unit: g
// (--accel-unit g)").
std::string accelerometer_unit_advice(const std::vector<ImuSample>& imu, const CalibrateConfig& config);

// With the scale fixed: whether the positions fit the accelerometer only at a scale far from 1 (a
// free-scale solve over the first 60 s of poses): "" when they fit as metres, else the scale found
// and the fix (--scale free, or metres in the file). Positions in millimetres read as metres
// otherwise show only as unobservable parameters.
std::string scale_unit_advice(const ImuSeries& imu, const Trajectory& trajectory, const CalibrateConfig& config);

// The unit a trajectory's positions look like from the scale that makes them metric (metric =
// scale x units): " (millimetres?)" within 5 % of 0.001, " (centimetres?)" within 5 % of 0.01,
// else "". The band and its reasons: scale_units in readings.cpp.
std::string position_unit_guess(double scale);

// With the scale free: a run warning when the estimated scale (scale / sigma at least 10, as for
// scale_unit_advice) is one a unit explains, e.g. "positions not in metres (millimetres?) ...";
// "" otherwise.
std::string free_scale_unit_note(double scale, std::optional<double> sigma_scale);

// One sentence for calibrate's refusal: the best reading and the settings for it, or that none
// fits (the files may not belong together).
std::string reading_advice(const ReadingReport& report);

}  // namespace camimu
