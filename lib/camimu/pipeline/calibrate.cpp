#include "camimu/pipeline/calibrate.hpp"

#include <Eigen/SVD>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <future>
#include <map>
#include <tuple>
#include <utility>

#include <fmt/format.h>

#include "camimu/analysis/final_sigma_verdict.hpp"
#include "camimu/analysis/gyro_only_check.hpp"
#include "camimu/pipeline/intrinsics_diagnosis.hpp"
#include "camimu/analysis/held_prior.hpp"
#include "camimu/analysis/observability.hpp"
#include "camimu/core/residual_stats.hpp"
#include "camimu/analysis/rotation_agreement.hpp"
#include "camimu/analysis/sigma_widening.hpp"
#include "camimu/calib/step1.hpp"
#include "camimu/io/topic_readers.hpp"
#include "camimu/calib/step2.hpp"
#include "camimu/calib/step2_fit.hpp"
#include "camimu/core/errors.hpp"
#include "camimu/core/log.hpp"
#include "camimu/core/parallel.hpp"
#include "camimu/core/sha256.hpp"
#include "camimu/core/units.hpp"
#include "camimu/io/imu_csv.hpp"
#include "camimu/io/imu_streams.hpp"
#include "camimu/io/trajectory_reader.hpp"
#include "camimu/lie/so3.hpp"
#include "camimu/pipeline/aligned_outputs.hpp"
#include "camimu/calib/clock_drift_hold.hpp"
#include "camimu/pipeline/calibrate_options.hpp"
#include "camimu/pipeline/clock_drift.hpp"
#include "camimu/pipeline/readings.hpp"
#include "camimu/sync/pose_noise.hpp"
#include "camimu/sync/time_alignment.hpp"

namespace camimu {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

template <typename Stamped>
InputSummary summarise(const std::vector<Stamped>& v, const std::string& path, const std::string& format) {
  InputSummary s;
  s.path = path;
  s.format = format;
  s.count = v.size();
  if (v.size() >= 2) {
    s.first_ns = v.front().t_ns;
    s.last_ns = v.back().t_ns;
    s.duration_s = 1e-9 * static_cast<double>(s.last_ns - s.first_ns);
    s.rate_hz = s.duration_s > 0 ? static_cast<double>(v.size() - 1) / s.duration_s : 0;
  }
  return s;
}

// The echo of the effective options (calibration.yaml `options`): the option tables' rows that
// name an echo (pipeline/calibrate_options.hpp), and the settings only the config has.
void echo_options(const CalibrateConfig& c, CalibrationResult& r) {
  for (const NumberOption& o : kNumberOptions)
    if (o.echo) r.options[o.echo] = o.value(c).value_or(NAN);
  for (const ChoiceOption& o : kChoiceOptions)
    if (o.echo) r.options[o.echo] = o.value(c);
  const SolverOptions& s = c.solver;
  r.options["accel_weight_noise_density_mps2_sqrthz"] = s.accel_weight_noise_density_mps2_sqrthz;
  r.options["loss_scale"] = s.loss_scale;
  r.options["fixed"] = std::string(s.fix_rotation ? "rotation " : "") + (s.fix_gyro_bias ? "gyro_bias " : "") +
                       (s.fix_time_offset ? "time_offset " : "") + (s.fix_translation ? "translation " : "") +
                       (s.fix_accel_bias ? "accel_bias " : "") + (s.fix_gravity ? "gravity " : "");
  r.options["joint_refinement"] = s.joint_refinement;
  r.options["step2_interval_s"] = s.step2_interval_s < 0 ? OptionValue("auto") : OptionValue(s.step2_interval_s);
}

// Residuals (raw, per interval, from calib) as the result's summary: before (after the linear
// initialisation) and after (at the solution), with the rows beyond the loss's scale; unit_factor
// takes them to `unit`.
ResidualSummary residual_summary(const std::vector<Eigen::Vector3d>& before, const std::vector<Eigen::Vector3d>& after,
                                 size_t outliers, const char* unit, double unit_factor = 1.0) {
  ResidualSummary s;
  s.unit = unit;
  s.before = norm_statistics(before, unit_factor);
  s.after = norm_statistics(after, unit_factor);
  s.rms_axis_before = axis_rms(before, unit_factor);
  s.rms_axis_after = axis_rms(after, unit_factor);
  s.outliers = outliers;
  return s;
}

// Plot series: per camera interval, the mean gyro (dR's rotation vector / dt, bias-corrected)
// against the camera's mean rate rotated into the IMU frame, both on the aligned IMU clock; and the
// norms at the raw stamps (no offset applied) to show the alignment.
void fill_rate_series(const std::vector<ImuSample>& imu, const std::vector<StampedPose>& poses,
                      const IntervalSet& intervals, const Step1State& x, CalibrationResult& r) {
  const Eigen::Matrix3d R_imu_cam = x.q_imu_cam.normalized().toRotationMatrix();
  const int64_t t0 = imu.front().t_ns;
  size_t hint = 0;
  for (size_t k = 0; k < intervals.rotation.size(); ++k) {
    const RotationInterval& m = intervals.rotation[k];
    const double dt = m.dt_s;
    if (dt <= 0) continue;
    r.rates.t_s.push_back(1e-9 * static_cast<double>((m.t_i_ns + m.t_j_ns) / 2 - t0));
    const Eigen::Vector3d gyro =
        lie::log(m.dR * lie::exp(m.d_dR_d_bg * (x.gyro_bias_radps - m.gyro_bias_lin_radps))) / dt;
    r.rates.gyro_radps.push_back(gyro);
    r.rates.camera_radps.push_back(R_imu_cam * lie::log(m.R_cam_i_cam_j) / dt);
    r.rates.camera_norm_unaligned_radps.push_back(lie::log(m.R_cam_i_cam_j).norm() / dt);
    // Gyro at the raw stamps: mean over [s_i, s_j] without the time offset.
    const int64_t a = poses[intervals.pose_i[k]].t_ns, b = poses[intervals.pose_j[k]].t_ns;
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    int n = 0;
    for (size_t i = find_sample(imu, a, hint); i < imu.size() && imu[i].t_ns <= b; ++i, ++n) mean += imu[i].gyro_radps;
    hint = find_sample(imu, a, hint);
    r.rates.gyro_norm_at_raw_stamps_radps.push_back(n ? (mean / n - x.gyro_bias_radps).norm() : 0.0);
  }
}

// fn(k, m) for every pair with from[k] == to[m] (interval start poses); both lists ascend, so one
// merge pass.
template <typename Fn>
void for_matching_poses(const std::vector<size_t>& from, const std::vector<size_t>& to, const Fn& fn) {
  size_t m = 0;
  for (size_t k = 0; k < from.size(); ++k) {
    while (m < to.size() && to[m] < from[k]) ++m;
    if (m == to.size()) return;
    if (to[m] == from[k]) fn(k, m);
  }
}

// The held solve's verdicts, except that what the first pass found unobservable (and held) stays
// unobservable, with the first pass's note, and its group's sigma null; advice is the union.
void keep_unobservable(const ObservabilityReport& first, CalibrationResult& h) {
  std::vector<ParameterGroup> groups;
  for (auto& p : h.observability.parameters) {
    auto it = std::find_if(first.parameters.begin(), first.parameters.end(),
                           [&](const ParameterObservability& q) { return q.name == p.name; });
    if (it != first.parameters.end() && it->verdict == Verdict::unobservable) p = *it;
    if (p.verdict == Verdict::unobservable) groups.push_back(parameter_group(p.name));
  }
  CalibrationResult::Sigma& s = h.sigma;
  for (const ParameterGroup g : groups) {
    switch (g) {
      case ParameterGroup::rotation: s.rotation_deg.reset(); break;
      case ParameterGroup::gyro_bias: s.gyro_bias_radps.reset(); break;
      case ParameterGroup::time_offset: s.time_offset_s.reset(); break;
      case ParameterGroup::translation: s.translation_m.reset(); break;
      case ParameterGroup::accel_bias: s.accel_bias_mps2.reset(); break;
      case ParameterGroup::gravity: s.gravity_direction_deg.reset(); break;
      case ParameterGroup::scale: s.scale.reset(); break;
      case ParameterGroup::clock_drift: s.clock_drift_ppm.reset(); break;
      case ParameterGroup::accel_scale:
      case ParameterGroup::imu_matrix:
      case ParameterGroup::other: break;
    }
  }
  std::vector<std::string> advice = first.advice;
  for (const auto& a : h.observability.advice)
    if (std::find(advice.begin(), advice.end(), a) == advice.end()) advice.push_back(a);
  h.observability.advice = std::move(advice);
}

// ---- the stages of calibrate_data: inputs -> align -> solve -> analyse -> (held pass) -> verdict ----

// One pass over the data up to the verdict: the result so far and what later stages need.
struct Pass {
  CalibrationResult r;
  std::vector<StampedPose> poses;  // without glitch poses, on the IMU's clock base
  double coarse_offset_s = 0;
  Step1Result s1;
  std::optional<Step2Result> s2;
  Step1State final1;
  HoldSpec hold;  // the unobservable directions found (only when the config holds none yet)
  const IntervalSet& final_intervals() const { return s2 ? s2->intervals : s1.intervals; }
};

// Input summaries, their readers' warnings and the echo of the options.
void describe_inputs(const ImuSeries& imu, const Trajectory& trajectory, const CalibrateConfig& config,
                     CalibrationResult& r) {
  r.estimate = config.estimate_full ? Estimate::full : Estimate::rotation_only;
  r.scale_mode = config.solver.free_scale ? ScaleMode::free : ScaleMode::fixed;
  r.imu = summarise(imu.samples, imu.path, config.gyro_path.empty() ? config.imu_format_name : "split");
  r.imu.streams = imu.streams;
  r.imu.topic = imu.source;
  r.trajectory = summarise(trajectory.poses, trajectory.path, config.trajectory_format_name);
  r.trajectory.topic = trajectory.source;
  // A recording's topic: the format is the container's, not the (unused) text layout's.
  if (!imu.source.topic.empty()) r.imu.format = imu.source.container;
  if (!trajectory.source.topic.empty()) r.trajectory.format = trajectory.source.container;
  r.trajectory.pose_rotation =
      config.trajectory_format.rotation == PoseRotation::R_world_cam ? "R_world_cam" : "R_cam_world";
  r.trajectory.pose_position = config.trajectory_format.position == PosePosition::p_world_cam
                                   ? "p_world_cam (camera centre)"
                                   : "p_cam_world (translation of T_cam_world)";
  const PoseFrame frame = config.trajectory_format.frame;
  r.trajectory.pose_frame = frame == PoseFrame::camera ? "camera" : frame == PoseFrame::body ? "body" : "marker";
  for (const auto& w : imu.warnings) r.warnings.push_back(imu.path + ": " + w);
  for (const auto& w : trajectory.warnings) r.warnings.push_back(trajectory.path + ": " + w);
  echo_options(config, r);
}

// Glitch poses out, pose noise, coarse time alignment and the clock-base shift.
void align_inputs(const ImuSeries& imu, const Trajectory& trajectory, const CalibrateConfig& config, Pass& p) {
  CalibrationResult& r = p.r;
  log::progress("align: pose glitches, pose noise and the coarse time offset");
  // Glitch poses (relocalisation, tracking loss) out first: the coarse alignment and the offset
  // scan must not see them (sync/pose_noise.hpp).
  const auto t0 = Clock::now();
  PoseGlitches glitches = remove_pose_glitches(trajectory.poses);
  r.alignment.rejected_poses = glitches.removed.size();
  r.alignment.rejected_pose_t_s = glitches.removed_t_s;
  if (!glitches.removed.empty()) {
    r.warnings.push_back(trajectory.path + ": " + std::to_string(glitches.removed.size()) +
                         " pose(s) jump away from their neighbours (first at " +
                         fmt::format("{:.6g}", glitches.removed_t_s.front()) +
                         " s after the first pose) and were left out as glitches");
    log::info("pose glitches: " + std::to_string(glitches.removed.size()) + " removed (rotation limit " +
              fmt::format("{:.6g}", glitches.rotation_threshold_rad * kRadToDeg) + " deg, position limit " +
              fmt::format("{:.6g}", glitches.position_threshold) + " trajectory units)");
  }
  const PoseNoise pose_noise = estimate_pose_noise(glitches.kept);
  r.alignment.pose_rotation_noise_deg = pose_noise.rotation_noise_rad * kRadToDeg;
  r.alignment.pose_position_noise = pose_noise.position_noise;
  log::info("pose noise from the trajectory: rotation " + fmt::format("{:.6g}", r.alignment.pose_rotation_noise_deg) +
            " deg, position " + fmt::format("{:.6g}", pose_noise.position_noise) + " units per axis");

  // Align in time (coarse), then shift the camera stamps by any whole-second clock base.
  TimeAlignmentOptions alignment = config.alignment;
  alignment.num_threads = config.solver.num_threads;
  const TimeAlignment ta = align_time(imu.samples, glitches.kept, alignment);
  r.clock_offset_s = ta.clock_offset_s;
  r.alignment.coarse_time_offset_s = ta.time_offset_s;
  r.alignment.peak_correlation = ta.peak_correlation;
  r.alignment.second_peak_correlation = ta.second_peak_correlation;
  r.alignment.weak_peak = ta.weak_peak;
  r.alignment.search_window_s = ta.search_window_s;
  r.alignment.search = ta.search;
  r.alignment.searched_range_s = ta.searched_range_s;
  r.alignment.peak_half_width_s = ta.peak_half_width_s;
  r.alignment.agreeing_shift_outside_window_s = ta.agreeing_shift_outside_window_s;
  for (const OffsetCandidate& c : ta.candidates)
    r.alignment.candidates.push_back({c.total_offset_s, c.correlation, c.rotation_misfit, c.chosen});
  r.alignment.curve_offsets_s = ta.curve_offsets_s;
  r.alignment.curve_correlation = ta.curve_correlation;
  for (const auto& w : ta.warnings) r.warnings.push_back(w);
  p.poses = std::move(glitches.kept);
  const int64_t clock_ns = static_cast<int64_t>(std::llround(ta.clock_offset_s * 1e9));
  for (auto& pose : p.poses) pose.t_ns += clock_ns;
  r.solver.stage_times_s.emplace_back("align", seconds_since(t0));
  log::info("time alignment: coarse offset " + fmt::format("{:.6g}", ta.time_offset_s) + " s (correlation " +
            fmt::format("{:.6g}", ta.peak_correlation) + ")" +
            (ta.clock_offset_s != 0 ? ", clock base shift " + fmt::format("{:.6g}", ta.clock_offset_s) + " s" : ""));

  p.coarse_offset_s = ta.time_offset_s;
}

// Step 1, with its give-up after the first round; true when the rotations already disagree
// there (step 2 and the rest of the pass are then skipped).
bool run_step1(const ImuSeries& imu, const CalibrateConfig& config, SolverOptions& step1_options, Pass& p) {
  CalibrationResult& r = p.r;
  const std::vector<StampedPose>& poses = p.poses;
  log::progress("step 1: rotation, gyro bias and time offset");
  const auto t0 = Clock::now();
  step1_options = config.solver;
  set_clock_drift_options(imu.samples, poses, p.coarse_offset_s, config, step1_options);
  r.time_reference_s = 1e-9 * static_cast<double>(step1_options.time_reference_ns) - r.clock_offset_s;
  step1_options.pose_rotation_noise_estimate_deg = r.alignment.pose_rotation_noise_deg;
  step1_options.time_offset_scan_max_half_width_s = r.alignment.search_window_s;
  step1_options.time_offset_scan_min_half_width_s = r.alignment.peak_half_width_s;
  // Rotations that already disagree far beyond the acceptance limit at step 1's first round
  // refuse the run whatever the further rounds and step 2 do: the verdict is then judged there,
  // and the rest of step 1, the drift windows and step 2 (together 2-7 s on a misread TUM-VI
  // room, several times the good run) are skipped. Twice the limit: correct inputs give 0-6 %
  // (the 26 shared cases at most 4.1 % at the end), the misreadings 44-4500 %
  // (docs/acceptance.md; after the first round on TUM-VI room1: w-first 41 %, inverted poses 41 %,
  // swapped gyro and accelerometer 193 %, deg/s 4194 %). Between the two the joint solve decides as
  // before. One evaluation of the test (milliseconds) on every run with step 2.
  bool rotations_disagree = false;
  const Step1GiveUp give_up = [&](const Step1State& x, const IntervalSet& set) {
    const RotationAgreement a = rotation_agreement(set, poses, x, r.alignment.pose_rotation_noise_deg / kRadToDeg,
                                                   config.solver.imu_noise.gyro_noise_density_radps_sqrthz);
    rotations_disagree = a.windows > 0 && a.excess_ratio > 2 * kMaxRotationExcessRatio;
    if (rotations_disagree)
      log::info("step 1 stopped after its first round, step 2 skipped: the rotations disagree by " +
                fmt::format("{:.6g}", 100 * a.excess_ratio) + " % beyond noise (limit " +
                fmt::format("{:.6g}", 100 * kMaxRotationExcessRatio) + " %)");
    return rotations_disagree;
  };
  // Step 1 keeps its own information even under a joint step 2: the gyro-only rotation and
  // offset, with their sigmas, are what the final solve is checked against (self-consistency).
  p.s1 = solve_step1(imu.samples, poses, p.coarse_offset_s, step1_options,
                     config.estimate_full && config.solver.joint_refinement,
                     config.estimate_full ? give_up : Step1GiveUp());
  r.alignment.scan_time_offset_s = p.s1.offset_scan.time_offset_s;
  r.alignment.scan_half_width_s = p.s1.offset_scan.half_width_s;
  r.alignment.scan_step_s = p.s1.offset_scan.step_s;
  r.solver.stage_times_s.emplace_back("step1", seconds_since(t0));
  return rotations_disagree;
}

// The offset over windows along the recording (pipeline/clock_drift.hpp), fitted beside step 2.
struct DriftWindows {
  CalibrationResult windows;  // what fit_clock_drift fills (its windows, line and warnings)
  Step1Drift before_hold;     // step 1's drift before any hold
  size_t warnings_at = 0;     // where their warnings go in the run's
  std::future<void> beside;
};

// The offset over windows, then whether the drift stays estimated (true: step 2 estimates it).
// Under a joint step 2 the windows are fitted beside it, at step 1's state before any hold, into
// a result of their own (MH_01: 5 ms off the critical path; the hour with a 50 ppm drift: 0.2 s).
// Where the decision depends on them (auto, a drift step 1 determines, pipeline/clock_drift.hpp),
// step 2 estimates the drift meanwhile, and a step the windows find holds it and runs step 2
// again: the outcome of deciding first, at a second solve only then.
bool start_drift_windows(const ImuSeries& imu, const CalibrateConfig& config, Pass& p, DriftWindows& w) {
  CalibrationResult& r = p.r;
  Step1Result& s1 = p.s1;
  const std::vector<StampedPose>& poses = p.poses;
  if (!config.estimate_full) {
    const auto t0 = Clock::now();
    fit_clock_drift(imu.samples, poses, s1.intervals, s1.state, step1_sigma(s1, "time_offset_s"), config, r);
    const bool estimated = decide_clock_drift(config, s1, r);
    r.solver.stage_times_s.emplace_back("drift", seconds_since(t0));
    return estimated;
  }
  w.before_hold = step1_drift(s1);
  w.warnings_at = r.warnings.size();
  w.windows.clock_offset_s = r.clock_offset_s;
  w.windows.time_reference_s = r.time_reference_s;
  w.beside =
      std::async(std::launch::async,
                 carry([&imu, &poses, &s1, &config, &w, state = s1.state, sigma = w.before_hold.offset_sigma_s] {
                   fit_clock_drift(imu.samples, poses, s1.intervals, state, sigma, config, w.windows);
                 }));
  return decide_clock_drift_before_windows(config, w.before_hold, s1, r);
}

// Step 2's fit against the inputs' own noise (calib/step2_fit.hpp): the accelerometer's density
// from the data, or the configured one when that is larger (an IMU low-passed inside the chip
// shows less than its density); a configured value below the data's is a datasheet's, and a
// vibrating platform carries more (the bundled V1_01 sample with 0.002 configured: 9.3 against
// 6.2 over composites of 6 rows, the data's 0.030 giving 0.57; MH_01's ground truth 5.8 against
// 5.7). The trajectory's white position noise, made metric.
Step2Fit fit_step2(const Step2Result& s2, double density_from_samples, const CalibrateConfig& config,
                   const CalibrationResult& r) {
  const auto t_fit = Clock::now();
  const bool density_given = config.accel_noise_density_given;
  const double estimated = std::max(density_from_samples, kMinAccelNoiseDensityMps2SqrtHz);
  const double configured = config.solver.imu_noise.accel_noise_density_mps2_sqrthz;
  const bool use_configured = density_given && configured >= estimated;
  const double density = use_configured ? configured : estimated;
  const Step2FitRows rows{s2.velocity_residuals_per_interval,
                          s2.position_residuals_per_interval,
                          s2.interval_R_world_imu_i,
                          s2.interval_dt_s,
                          s2.interval_pose_i,
                          s2.interval_pose_j,
                          s2.interval_displacement,
                          s2.state.scale};
  // Two time scales: the rows' own length, and composites of the balanced length (below it a
  // misfit hides in the positions' noise); the one further beyond (or nearer) its bound is kept.
  const double position_noise_m = s2.state.scale * r.alignment.pose_position_noise;
  Step2Fit fit =
      step2_fit(rows, density, position_noise_m, s2.pose_rotation_noise_rad, config.solver.gravity_norm_mps2);
  if (const size_t span = balanced_span(s2.interval_dt_s, density, position_noise_m); span > 1) {
    const Step2Fit balanced =
        step2_fit(rows, density, position_noise_m, s2.pose_rotation_noise_rad, config.solver.gravity_norm_mps2, span);
    log::debug("step 2 fit over the rows: ratio " + fmt::format("{:.6g}", fit.ratio) + " (bound " +
               fmt::format("{:.6g}", fit.bound) + "); over composites of " + std::to_string(span) + " rows: " +
               fmt::format("{:.6g}", balanced.ratio) + " (bound " + fmt::format("{:.6g}", balanced.bound) + ")");
    if (balanced.computed && balanced.ratio / balanced.bound > fit.ratio / fit.bound) fit = balanced;
  }
  // With the scale fixed, a scale the values ask for above 2 and beyond 3 sigma is a unit the
  // positions are not in (Step2Fit::scale_misfit; MH_01 x0.001: its motion hides in the drone's
  // vibration over every row, but the scale it asks for is ~840). One-sided: position noise the
  // white model leaves out (VIO's drift) dilutes the slope towards 0 (EuRoC VIO asks 0.34-0.77),
  // never above 1; a unit too large shows as the ratio itself (MH_01 x1000: 3094).
  if (!config.solver.free_scale && fit.computed && fit.scale_fit_sigma > 0)
    fit.scale_misfit = fit.scale_fit - s2.state.scale > 3 * fit.scale_fit_sigma && fit.scale_fit > 2 * s2.state.scale;
  fit.accel_noise_source = use_configured  ? "configured"
                           : density_given ? "estimated from the accelerometer (block means), above the configured " +
                                                 fmt::format("{:.6g}", configured)
                                           : "estimated from the accelerometer (block means)";
  log::debug("step 2 fit: ratio " + fmt::format("{:.6g}", fit.ratio) + " (bound " + fmt::format("{:.6g}", fit.bound) +
             "), scale asked " + fmt::format("{:.6g}", fit.scale_fit) + " +- " +
             fmt::format("{:.6g}", fit.scale_fit_sigma) + " in " + fmt::format("{:.6g}", seconds_since(t_fit)) + " s");
  return fit;
}

// Step 2 (the joint solve) beside the drift windows, which may hold the drift and run it again;
// its fit, and its outputs into the result.
void run_step2(const ImuSeries& imu, const CalibrateConfig& config, const SolverOptions& step1_options,
               bool drift_estimated, DriftWindows& w, Pass& p) {
  CalibrationResult& r = p.r;
  std::optional<Step2Result>& s2 = p.s2;
  log::progress(std::string("step 2: translation, velocity, gravity, accelerometer bias") +
                (config.solver.free_scale ? ", scale" : ""));
  const auto t0 = Clock::now();
  SolverOptions step2_options = config.solver;
  step2_options.time_reference_ns = step1_options.time_reference_ns;
  step2_options.estimate_clock_drift = drift_estimated;
  step2_options.pose_position_noise_estimate = r.alignment.pose_position_noise;
  step2_options.pose_rotation_noise_estimate_deg = r.alignment.pose_rotation_noise_deg;
  // The accelerometer's noise density from its samples (for the fit below) needs nothing of the
  // solve: it runs beside it (MH_01: 2 ms).
  std::future<double> density_from_samples =
      std::async(std::launch::async, carry([&imu] { return accel_noise_density_from_samples(imu.samples); }));
  s2 = solve_step2(imu.samples, p.poses, p.s1, step2_options);
  const auto t_wait = Clock::now();
  w.beside.get();
  if (!note_clock_drift_windows(config, w.before_hold, w.windows, w.warnings_at, r) && drift_estimated) {
    hold_clock_drift_at_zero(p.s1);
    step2_options.estimate_clock_drift = false;
    s2 = solve_step2(imu.samples, p.poses, p.s1, step2_options);
  }
  r.solver.stage_times_s.emplace_back("drift", seconds_since(t_wait));
  r.step2 = step2_info(*s2);
  r.step2.fit = fit_step2(*s2, density_from_samples.get(), config, r);
  r.solver.stage_times_s.emplace_back("step2", seconds_since(t0));
  for (const auto& warning : s2->warnings) r.warnings.push_back(warning);
  p.final1 = s2->step1;
  r.solver.iterations += s2->summary.iterations;
  // Step 2's joint solve is the final one: step 1 alone may not converge along directions only
  // the accelerometer determines (e.g. R_imu_cam about a yaw-only rotation axis).
  r.solver.converged = s2->summary.converged;
  r.solver.termination = s2->summary.termination;
  r.p_imu_cam_m = s2->state.p_imu_cam_m;
  r.accel_bias_mps2 = s2->state.accel_bias_mps2;
  r.gravity_world_mps2 = s2->state.gravity_world_mps2;
  r.scale = s2->state.scale;
  r.imu_intrinsics = step2_intrinsics(*s2);
  r.gravity_norm_linear_init_mps2 = s2->gravity_norm_linear_init_mps2;
  log::info("step 2: " + std::to_string(s2->summary.iterations) + " iterations, " + s2->summary.termination);
}

// Step 1, and step 2 when estimating everything.
void solve_steps(const ImuSeries& imu, const CalibrateConfig& config, Pass& p) {
  CalibrationResult& r = p.r;
  const Step1Result& s1 = p.s1;
  SolverOptions step1_options;
  const bool rotations_disagree = run_step1(imu, config, step1_options, p);
  DriftWindows windows;  // declared before the task that writes it, so it outlives it
  const bool drift_estimated = !rotations_disagree && start_drift_windows(imu, config, p, windows);
  for (const auto& w : s1.warnings) r.warnings.push_back(w);
  r.solver.iterations = s1.summary.iterations;
  r.solver.relinearisations = s1.summary.relinearisations;
  r.solver.converged = s1.summary.converged;
  r.solver.termination = s1.summary.termination;
  log::info("step 1: " + std::to_string(s1.summary.iterations) + " iterations, " + s1.summary.termination);
  p.final1 = s1.state;
  if (config.estimate_full && !rotations_disagree) run_step2(imu, config, step1_options, drift_estimated, windows, p);
  r.q_imu_cam = p.final1.q_imu_cam;
  r.gyro_bias_radps = p.final1.gyro_bias_radps;
  r.time_offset_s = p.final1.time_offset_s;
  r.clock_drift_ppm = p.final1.clock_drift_ppm;
}

// Rotation residuals before (step 1 from its linear initialisation) and after (the final solve), and
// a row per final interval with its outlier flag and the loss's threshold in degrees.
void rotation_residual_rows(const ImuSeries& imu, const CalibrateConfig& config, Pass& p) {
  CalibrationResult& r = p.r;
  const Step1Result& s1 = p.s1;
  const IntervalSet& final_intervals = p.final_intervals();
  const int threads = config.solver.num_threads;
  const std::vector<Eigen::Vector3d> before = rotation_residuals(s1.intervals, s1.initial, threads);
  const std::vector<Eigen::Vector3d> after = rotation_residuals(final_intervals, p.final1, threads);
  r.rotation_residuals = residual_summary(before, after, 0, "deg", kRadToDeg);
  const double t_first = 1e-9 * static_cast<double>(imu.samples.front().t_ns);
  for (size_t k = 0; k < final_intervals.rotation.size(); ++k) {
    IntervalResidual row;
    row.t_s = 1e-9 * static_cast<double>(final_intervals.rotation[k].t_i_ns) - t_first;
    row.rotation_after_deg = after[k] * kRadToDeg;
    const double whitened = (final_intervals.rotation[k].sqrt_information * after[k]).norm();
    row.outlier = whitened > config.solver.loss_scale;
    if (whitened > 0) row.rotation_threshold_deg = after[k].norm() * kRadToDeg * config.solver.loss_scale / whitened;
    if (row.outlier) ++r.rotation_residuals.outliers;
    r.interval_residuals.push_back(row);
  }
  // "before" rows: matched by pose index (step 1's intervals may miss or add an interval at the
  // ends of the IMU span against the final ones).
  for_matching_poses(s1.intervals.pose_i, final_intervals.pose_i,
                     [&](size_t k, size_t m) { r.interval_residuals[m].rotation_before_deg = before[k] * kRadToDeg; });
}

// Step 2's velocity and position residuals: their summaries, and the rows of the final intervals
// they start at.
void translation_residual_rows(const Step2Result& s2, const IntervalSet& final_intervals, CalibrationResult& r) {
  r.velocity_residuals =
      residual_summary(s2.velocity_residuals_before, s2.velocity_residuals_per_interval, s2.outlier_rows, "mps");
  r.position_residuals =
      residual_summary(s2.position_residuals_before, s2.position_residuals_per_interval, s2.outlier_rows, "m");
  for_matching_poses(s2.interval_pose_i, final_intervals.pose_i, [&](size_t k, size_t m) {
    r.interval_residuals[m].has_translation = true;
    r.interval_residuals[m].velocity_after_mps = s2.velocity_residuals_per_interval[k];
    r.interval_residuals[m].position_after_m = s2.position_residuals_per_interval[k];
  });
}

// Uncertainty and observability from the information at the final state; finds the directions to
// hold.
void uncertainty_and_observability(const ImuSeries& imu, const CalibrateConfig& config, Pass& p) {
  const Step1Result& s1 = p.s1;
  const std::optional<Step2Result>& s2 = p.s2;
  // Without the joint refinement, step 1 and step 2 are separate problems: their information
  // matrices stack block-diagonally (the step-2 one then conditions on the step-1 values).
  const bool separate = s2 && !config.solver.joint_refinement;
  const Information info = !s2        ? s1.information
                           : separate ? stack_information(s1.information, s2->information)
                                      : s2->information;
  const Information predicted = !s2        ? s1.predicted_information
                                : separate ? stack_information(s1.predicted_information, s2->predicted_information)
                                           : s2->predicted_information;
  // The analysis sees the rotation noise the residuals showed (variance component), not only the
  // configured one: the single-axis check compares against it.
  SolverOptions analysed = config.solver;
  analysed.rotation_sigma_scale = s2 ? s2->rotation_sigma_scale : s1.rotation_sigma_scale;
  // Without step 2 (skipped when the rotations disagree: the run is refused) the analysis is step
  // 1's, and no held pass follows.
  const bool step2_skipped = config.estimate_full && !s2;
  apply_uncertainty_and_observability(info, predicted, imu.samples, p.poses, p.final1, analysed, config.observability,
                                      config.estimate_full && !step2_skipped, p.r,
                                      config.solver.hold.empty() && !step2_skipped ? &p.hold : nullptr);
}

// The information's sigmas widened by the residuals' correlation times and step 2's model
// sensitivities, and the verdicts that follow them.
void widen_sigmas(Pass& p) {
  CalibrationResult& r = p.r;
  const std::optional<Step2Result>& s2 = p.s2;
  // Step 2's correlation times win where it has them (all of them after a joint refinement).
  std::map<std::string, double> tau = p.s1.correlation_time;
  if (s2)
    for (const auto& [name, t] : s2->correlation_time) tau[name] = t;
  const CalibrationResult::Sigma information_sigma = r.sigma;
  apply_correlation_times(tau, r);
  if (r.sigma.accel_scale) r.imu_intrinsics.accel_scale_correction_sigma = r.sigma.accel_scale;
  r.imu_intrinsics.accel_misalignment_sigma = r.sigma.accel_misalignment;
  r.imu_intrinsics.gyro_correction_sigma = r.sigma.gyro_correction;
  if (s2) {
    add_errors_in_variables_bias(s2->interval, r);
    add_length_sensitivity(s2->interval, r);
    add_held_accel_scale(r);
    add_held_gyro_scale(r);
  }
  // The verdicts follow the widened sigmas (analysis/final_sigma_verdict.hpp).
  judge_final_sigmas(information_sigma, r);
}

// Residual statistics, rate series, uncertainty and observability; finds the directions to hold.
void analyse(const ImuSeries& imu, const CalibrateConfig& config, Pass& p) {
  CalibrationResult& r = p.r;
  const std::optional<Step2Result>& s2 = p.s2;
  // Analyse: residual statistics, uncertainty, observability.
  log::progress("analyse: residuals, uncertainty and observability");
  const auto t0 = Clock::now();
  r.options["rotation_sigma_scale_estimated"] = s2 ? s2->rotation_sigma_scale : p.s1.rotation_sigma_scale;
  if (s2) r.options["translation_sigma_scale_estimated"] = s2->translation_sigma_scale;
  // The final solve's intervals (its linearisation point is within the first-order range of the
  // solution, which the residuals account for through their bias and offset Jacobians).
  const IntervalSet& final_intervals = p.final_intervals();
  // The counts of the final solve (the time offset it ends at decides which intervals the IMU covers).
  r.solver.intervals_used = final_intervals.rotation.size();
  r.solver.intervals_dropped_gap = final_intervals.dropped_gap;
  r.solver.intervals_dropped_span = final_intervals.dropped_span;
  rotation_residual_rows(imu, config, p);
  if (s2) translation_residual_rows(*s2, final_intervals, r);
  fill_rate_series(imu.samples, p.poses, final_intervals, p.final1, r);
  uncertainty_and_observability(imu, config, p);
  widen_sigmas(p);
  r.solver.stage_times_s.emplace_back("analyse", seconds_since(t0));
}

Pass run_pass(const ImuSeries& imu, const Trajectory& trajectory, const CalibrateConfig& config) {
  Pass p;
  describe_inputs(imu, trajectory, config, p.r);
  align_inputs(imu, trajectory, config, p);
  solve_steps(imu, config, p);
  analyse(imu, config, p);
  return p;
}

// The readings diagnosis for a step-2 misfit: the position meanings fitted, and with fixed scale
// the unit (pipeline/readings.hpp). found: a reading other than the configured one fits (or the
// unit is wrong), so the text is the cause; otherwise the text says none does.
struct MisfitReadingAdvice {
  std::string text;
  bool found = false;
};
MisfitReadingAdvice misfit_reading_advice(const ImuSeries& imu, const Trajectory& trajectory,
                                          const CalibrateConfig& config);

// run_pass, except that a negative free scale at step 2's linear start (NegativeScaleError) asks
// the readings diagnosis which reading of the positions fits (the translation of T_cam_world read
// as the camera centre gives a negative scale on the phones), and says so in the error.
Pass run_pass_or_name_the_reading(const ImuSeries& imu, const Trajectory& trajectory, const CalibrateConfig& config) {
  try {
    return run_pass(imu, trajectory, config);
  } catch (const NegativeScaleError& e) {
    if (!config.diagnose_readings) throw;
    throw NegativeScaleError(std::string(e.what()) + "; unless the positions are misread: " +
                             misfit_reading_advice(imu, trajectory, config).text);
  }
}

// Degenerate motion: solve again with the unobservable directions held at their priors (the
// configured initial values, else the closed-form/linear initialisation for rotation and gyro
// bias, and 0 for the time offset, translation and accelerometer bias). The values, sigmas and
// verdicts come from the held solve, analysed at its solution on the data alone with the held
// directions known to their prior sigma (analysis/held_prior.hpp); what this first pass found
// unobservable stays so.
// The configuration of the held pass: `first`'s unobservable directions (first.hold, whose hold
// values are set here) held at their priors.
CalibrateConfig held_config(const CalibrateConfig& config, Pass& first) {
  HoldSpec& hold = first.hold;
  const Step1Result& s1 = first.s1;
  const CalibrationResult& r = first.r;
  CalibrateConfig held = config;
  hold.q_imu_cam = config.solver.initial_q_imu_cam.value_or(s1.initial.q_imu_cam);
  hold.gyro_bias_radps = config.solver.initial_gyro_bias_radps.value_or(s1.initial.gyro_bias_radps);
  bool offset_held = false;
  for (const auto& p : r.observability.parameters)
    offset_held =
        offset_held || (parameter_group(p.name) == ParameterGroup::time_offset && p.verdict == Verdict::unobservable);
  hold.time_offset_s = config.solver.initial_time_offset_s.value_or(offset_held ? 0.0 : s1.initial.time_offset_s);
  if (offset_held) held.solver.initial_time_offset_s = hold.time_offset_s;
  // A drift this pass could not determine (time_offset.drift: estimate) is held at 0 there.
  for (const auto& p : r.observability.parameters)
    if (parameter_group(p.name) == ParameterGroup::clock_drift && p.verdict == Verdict::unobservable)
      held.clock_drift = DriftMode::fixed;
  hold.p_imu_cam_m = config.solver.initial_p_imu_cam_m.value_or(Eigen::Vector3d::Zero());
  hold.accel_bias_mps2 = config.solver.initial_accel_bias_mps2.value_or(Eigen::Vector3d::Zero());
  // A held rotation direction (single-axis symmetry) starts where it is held: step 1's own
  // closed form lands elsewhere on the symmetry's circle (it depends on the coarse offset), and
  // the stiff hold would drag the rotation, and gravity with it, across the circle.
  for (Eigen::Index k = 0; k < hold.directions.rows(); ++k) {
    double rotation_part = 0;
    for (Eigen::Index i = 0; i < hold.directions.cols(); ++i)
      if (parameter_group(hold.names[static_cast<size_t>(i)]) == ParameterGroup::rotation)
        rotation_part += std::pow(hold.directions(k, i), 2);
    if (rotation_part > 0.25) held.solver.initial_q_imu_cam = hold.q_imu_cam;
  }
  held.solver.hold = hold;
  held.observability.held_prior_sigma = resolve_held_prior_sigmas(
      config.observability.held_prior_sigma,
      config.solver.initial_q_imu_cam.has_value() || config.solver.initial_p_imu_cam_m.has_value());
  log::info("degenerate motion: solving again with " + std::to_string(hold.directions.rows()) +
            " unobservable direction(s) held at their priors");
  for (Eigen::Index k = 0; k < hold.directions.rows(); ++k) {
    std::string d;
    for (Eigen::Index i = 0; i < hold.directions.cols(); ++i)
      if (std::abs(hold.directions(k, i)) > 0.01)
        d += " " + fmt::format("{:.6g}", hold.directions(k, i)) + " " + hold.names[static_cast<size_t>(i)];
    log::debug("held direction " + std::to_string(k) + ":" + d);
  }
  return held;
}

// The held pass's result with what the first pass found: its unobservable verdicts and notes, the
// union of the warnings, and its stage times first.
CalibrationResult merged_held_result(const Pass& first, CalibrationResult h) {
  const CalibrationResult& r = first.r;
  const HoldSpec& hold = first.hold;
  if (h.status != Status::failed) h.status = Status::degenerate;  // a failed held solve stays failed
  keep_unobservable(r.observability, h);
  std::vector<std::string> warnings = r.warnings;
  for (const auto& w : h.warnings)
    if (std::find(warnings.begin(), warnings.end(), w) == warnings.end()) warnings.push_back(w);
  h.warnings = std::move(warnings);
  // The held rerun's stages follow the first pass's under their own names (YAML keys are unique).
  for (auto& stage : h.solver.stage_times_s) stage.first = "held_" + stage.first;
  h.solver.stage_times_s.insert(h.solver.stage_times_s.begin(), r.solver.stage_times_s.begin(),
                                r.solver.stage_times_s.end());
  for (auto& p : h.observability.parameters) {
    if (p.verdict != Verdict::unobservable) continue;
    const ParameterGroup g = parameter_group(p.name);
    std::string value = g == ParameterGroup::time_offset ? fmt::format("{:.6g}", hold.time_offset_s) + " s"
                        : g == ParameterGroup::translation
                            ? "the prior p_imu_cam_m = [" + fmt::format("{:.6g}", hold.p_imu_cam_m.x()) + ", " +
                                  fmt::format("{:.6g}", hold.p_imu_cam_m.y()) + ", " +
                                  fmt::format("{:.6g}", hold.p_imu_cam_m.z()) + "]"
                        : g == ParameterGroup::accel_bias
                            ? "the prior accel_bias_mps2 = [" + fmt::format("{:.6g}", hold.accel_bias_mps2.x()) + ", " +
                                  fmt::format("{:.6g}", hold.accel_bias_mps2.y()) + ", " +
                                  fmt::format("{:.6g}", hold.accel_bias_mps2.z()) + "]"
                            : "its initial value";
    // Gravity has no hold of its own: it follows the held directions (the rotation about a
    // single axis).
    p.note += (p.note.empty() ? "" : "; ") + (g == ParameterGroup::gravity
                                                  ? std::string("follows the held directions (not estimated)")
                                                  : std::string("held at ") + value + " (not estimated)");
  }
  return h;
}

// A drifting clock as the likely cause of a misfit or a conflict, from the evidence: the drift held
// at 0 (time_offset.drift: fixed) while the offset windows' line (pipeline/clock_drift.hpp) shows
// one beyond 3 sigma. Under auto a drift that matters is applied, and one that was not is no
// cause (a misread trajectory tilts the windows too: phone D1 read w-first gives 383 +- 122 ppm).
// "" otherwise.
std::string drift_cause(const CalibrationResult& r, const CalibrateConfig& config) {
  const auto& a = r.alignment;
  if (config.clock_drift != DriftMode::fixed || a.drift_applied || !std::isfinite(a.drift_estimate_ppm) ||
      !std::isfinite(a.drift_sigma_ppm) || a.drift_sigma_ppm <= 0 ||
      std::abs(a.drift_estimate_ppm) <= 3 * a.drift_sigma_ppm)
    return "";
  return "the time offset drifts along the recording (" + fmt::format("{:.6g}", a.drift_estimate_ppm) + " +- " +
         fmt::format("{:.6g}", a.drift_sigma_ppm) +
         " ppm over the offset windows): a drifting camera clock, which one constant offset cannot fit. Calibrate "
         "with --clock-drift estimate (time_offset.drift: estimate)";
}

// The likely cause of a conflict with the gyro-only estimate: a drifting clock (above); otherwise
// step 2's fit (within its bound here) says the positions fit their noise, and the translation
// rows' model is biased for this trajectory.
std::string inconsistency_cause(const CalibrationResult& r, const CalibrateConfig& config) {
  const std::string drift = drift_cause(r, config);
  if (!drift.empty()) return drift + "; the joint solve trades the rotation against it";
  const Step2Fit& f = r.step2.fit;
  const std::string fit = f.computed
                              ? " (step 2's residuals are " + fmt::format("{:.6g}", f.ratio) +
                                    " times the inputs' noise, within the bound " + fmt::format("{:.6g}", f.bound) + ")"
                              : "";
  return "the translation rows pull the rotation, so the step-2 model is biased for this trajectory" + fit +
         " (noisy or high-rate positions, a wrong scale). Use --estimate rotation-only, or hold the gyro-only "
         "rotation (gyro_only in calibration.yaml) with --fix-rotation and a longer solver.step2_interval_s";
}

MisfitReadingAdvice misfit_reading_advice(const ImuSeries& imu, const Trajectory& trajectory,
                                          const CalibrateConfig& config) {
  const ReadingReport report = rank_readings(imu, trajectory, config, true);
  std::string advice = reading_advice(report);
  if (!report.scale_advice.empty()) advice += (advice.empty() ? "" : "; ") + report.scale_advice;
  // reading_advice's own "none fits" sentence when no reading's rotations agree
  const bool none_agrees = report.ranked.empty() || !report.ranked.front().rotation_agrees;
  if (advice.empty()) return {"no other reading of the files fits better", false};
  return {advice, !none_agrees};
}

// Do gyro and camera describe the same rotation? Judged at a window where the motion dominates
// the trajectory's own noise (analysis/rotation_agreement.hpp).
bool rotations_agree(const CalibrateConfig& config, Pass& p) {
  CalibrationResult& r = p.r;
  r.acceptance =
      rotation_agreement(p.final_intervals(), p.poses, p.final1, r.alignment.pose_rotation_noise_deg / kRadToDeg,
                         config.solver.imu_noise.gyro_noise_density_radps_sqrthz);
  const RotationAgreement& agreement = r.acceptance;
  log::info("rotation agreement over windows of " + std::to_string(agreement.window_intervals) + " interval(s) (" +
            fmt::format("{:.6g}", agreement.window_s) + " s): residual " +
            fmt::format("{:.6g}", agreement.median_residual_deg) + " deg (noise floor " +
            fmt::format("{:.6g}", agreement.noise_floor_deg) + ") against " +
            fmt::format("{:.6g}", agreement.median_rotation_deg) + " deg of rotation, excess " +
            fmt::format("{:.6g}", 100 * agreement.excess_ratio) + " %");
  return agreement.agree;
}

// Self-consistency: the final rotation and offset against the gyro-only step-1 estimates
// (analysis/gyro_only_check.hpp); true when they conflict. Fills r.gyro_only.
// With the gyro matrix estimated, step 1 (which reads the rates as measured) sees the camera in
// the gyro's own axes: for gyro_matrix = Q P (polar: Q a rotation, P symmetric) its rotation
// is near Q R_imu_cam, so the statistics are computed in that frame and written out. They do not
// judge the run: step 1's rotation is then no independent estimate of the same quantity (the
// gyro's scale errors P also move its fit, by more than its sigma on precise ground truth:
// EuRoC V2_01 0.06 deg, chi2 82), and step 2's own fit (calib/step2_fit.hpp) still judges the rows.
bool inconsistent_with_gyro_only(const CalibrateConfig& config, Pass& p) {
  CalibrationResult& r = p.r;
  const Step1State& final1 = p.final1;
  Step1State final_in_gyro_axes = final1;
  const bool gyro_matrix_estimated = r.imu_intrinsics.any_gyro();
  if (gyro_matrix_estimated) {
    const Eigen::JacobiSVD<Eigen::Matrix3d> svd(r.imu_intrinsics.gyro_matrix(),
                                                Eigen::ComputeFullU | Eigen::ComputeFullV);
    const Eigen::Matrix3d Q = svd.matrixU() * svd.matrixV().transpose();
    final_in_gyro_axes.q_imu_cam = Eigen::Quaterniond(Q * final1.q_imu_cam.toRotationMatrix());
  }
  const bool inconsistent = p.s2 &&
                            !check_against_gyro_only(p.s1, final_in_gyro_axes, config.observability, r.gyro_only) &&
                            !gyro_matrix_estimated;
  if (gyro_matrix_estimated && !r.gyro_only.consistent)
    log::info("gyro-only check not judged: the gyro matrix is estimated (chi2 " +
              fmt::format("{:.6g}", r.gyro_only.rotation_chi2) + " in the gyro's axes)");
  return inconsistent;
}

// The rotations disagree: the run fails, with the cause as far as it is known.
void refuse_disagreeing_rotations(const ImuSeries& imu, const Trajectory& trajectory, const CalibrateConfig& config,
                                  CalibrationResult& r) {
  const RotationAgreement& agreement = r.acceptance;
  r.status = Status::failed;
  // With positions, the readings the rotations cannot separate are told apart by step-2 fits
  // (a second or so, spent only on a refusal).
  // A restricted time-offset window that misses the shift where the rotations agree is the cause
  // itself; otherwise the alternative readings are tried.
  const double outside_s = r.alignment.agreeing_shift_outside_window_s;
  if (std::isfinite(outside_s))
    r.acceptance.diagnosis =
        "The time offset is the cause: the rotations agree at t_imu = t_cam + " + fmt::format("{:.6g}", outside_s) +
        " s, outside the time-offset search window (+-" + fmt::format("{:.6g}", r.alignment.search_window_s) +
        " s); remove time_offset.search_window_s (--time-offset-window) to search the whole overlap";
  else if (config.diagnose_readings)
    r.acceptance.diagnosis = reading_advice(rank_readings(imu, trajectory, config, config.estimate_full));
  r.warnings.push_back("camera and IMU rotations disagree: over windows of " +
                       fmt::format("{:.6g}", agreement.window_s) + " s the residual is " +
                       fmt::format("{:.6g}", agreement.median_residual_deg) + " deg (median; noise explains " +
                       fmt::format("{:.6g}", agreement.noise_floor_deg) + ") against " +
                       fmt::format("{:.6g}", agreement.median_rotation_deg) + " deg of camera rotation, " +
                       fmt::format("{:.6g}", 100 * agreement.excess_ratio) + " % beyond noise (limit " +
                       fmt::format("{:.6g}", 100 * kMaxRotationExcessRatio) +
                       " %): the inputs do not describe the same motion. " + r.acceptance.diagnosis);
}

// An accelerometer bias above this is not a bias but a wrong solution (gravity absorbed):
// MEMS datasheets give below ~0.5 m/s^2 (EuRoC's ADIS16448: ~0.1 m/s^2 estimated).
constexpr double kMaxPlausibleAccelBiasMps2 = 2.0;

// An estimated accelerometer bias beyond kMaxPlausibleAccelBiasMps2: the run fails.
void refuse_implausible_accel_bias(const ImuSeries& imu, const CalibrateConfig& config, CalibrationResult& r) {
  r.status = Status::failed;
  // Accelerometer values in the wrong unit (g read as m/s^2) make the same symptom; the unit,
  // not the motion, is then the cause.
  const std::string units = accelerometer_unit_advice(imu.samples, config);
  r.warnings.push_back(
      "the accelerometer bias came out at |b_a| = " + fmt::format("{:.6g}", r.accel_bias_mps2->norm()) +
      " m/s^2, which no working IMU has (MEMS biases are below ~0.5 m/s^2): " +
      (units.empty() ? "the solve found a wrong minimum, usually gravity mirrored about a single rotation axis. "
                       "Record motion about several axes, or fix the bias (accel_bias: {initial_mps2: [...], "
                       "fixed: true})"
                     : "the accelerometer's units are wrong: " + units));
}

// What step 2's misfit statistic measured, as the start of its warning.
std::string misfit_text(const CalibrationResult& r) {
  const Step2Fit& f = r.step2.fit;
  return "step 2 does not fit: the translation residuals are " + fmt::format("{:.6g}", f.ratio) +
         " times what the inputs' own noise predicts (bound " + fmt::format("{:.6g}", f.bound) +
         "; per axis, the positions' mean-velocity changes differ from the accelerometer's by " +
         fmt::format("{:.6g}", f.measured_velocity_mps) + " m/s against " +
         fmt::format("{:.6g}", f.expected_velocity_mps) + " expected" +
         (f.scale_misfit ? "; with the scale fixed at " + fmt::format("{:.6g}", r.scale) + " they ask for the scale " +
                               fmt::format("{:.6g}", f.scale_fit) + " +- " + fmt::format("{:.6g}", f.scale_fit_sigma)
                         : std::string()) +
         "): the positions do not describe the IMU's motion as read (a misread position meaning, a wrong unit or "
         "scale, or a model that does not fit). ";
}

// A step-2 misfit fails the run, with its cause as far as the evidence goes: a drifting clock
// the offset windows show, else a reading of the positions (meaning, unit) that fits (the
// readings diagnosis), else what the statistic itself measured.
std::string misfit_cause(const ImuSeries& imu, const Trajectory& trajectory, const CalibrateConfig& config,
                         const CalibrateConfig& asked, bool column_map, const CalibrationResult& r) {
  const std::string drift = drift_cause(r, config);
  if (!drift.empty()) return drift;
  if (column_map && config.diagnose_readings) return std::string();  // check_equivalent_reading decides first
  const MisfitReadingAdvice advice =
      config.diagnose_readings ? misfit_reading_advice(imu, trajectory, asked) : MisfitReadingAdvice{};
  if (advice.found) return advice.text;
  // The IMU's intrinsics next (pipeline/intrinsics_diagnosis.hpp): a second solve, on a refusal only.
  const std::string intrinsics = intrinsics_cause(imu, trajectory, config, r);
  if (!intrinsics.empty()) return (advice.text.empty() ? std::string() : advice.text + "; ") + intrinsics;
  return (advice.text.empty() ? std::string() : advice.text + ", and no drift is measured: ") +
         "the positions' velocity changes are not the accelerometer's. If the positions are right, give the "
         "accelerometer's noise density (imu.accel_noise_density_mps2_sqrthz, --accel-noise-density; this one "
         "was " +
         r.step2.fit.accel_noise_source + ", " + fmt::format("{:.6g}", r.step2.fit.accel_noise_density_mps2_sqrthz) +
         " m/s^2/sqrt(Hz)); otherwise check their unit and meaning (`camimu inspect`)";
}

// The joint solve conflicts with the gyro-only estimate: the run fails, with the cause.
void refuse_inconsistent(const ImuSeries& imu, const Trajectory& trajectory, const CalibrateConfig& config, Pass& p) {
  CalibrationResult& r = p.r;
  r.status = Status::failed;
  // The IMU's intrinsics first (pipeline/intrinsics_diagnosis.hpp): a second solve, on a refusal only.
  const std::string intrinsics = intrinsics_cause(imu, trajectory, config, r);
  if (!intrinsics.empty()) r.acceptance.diagnosis = intrinsics;
  r.warnings.push_back("the joint solve moved R_imu_cam " + fmt::format("{:.6g}", r.gyro_only.rotation_change_deg) +
                       " deg from the gyro-only estimate (chi2 " + fmt::format("{:.6g}", r.gyro_only.rotation_chi2) +
                       " over 3 dof, limit " + fmt::format("{:.6g}", kGyroOnlyMaxRotationChi2) +
                       ") and the time offset from " + fmt::format("{:.6g}", p.s1.state.time_offset_s) + " to " +
                       fmt::format("{:.6g}", p.final1.time_offset_s) + " s (" +
                       fmt::format("{:.6g}", r.gyro_only.time_offset_z) +
                       " sigma): " + (intrinsics.empty() ? inconsistency_cause(r, config) : intrinsics));
}

// A column map leaves the quaternion order to the user, and one misreading of it is exactly
// equivalent for the rotations (pipeline/readings.hpp): the positions decide. A step-2 misfit that
// no equivalent reading explains gets the whole ranking's advice.
void check_equivalent_reading(const ImuSeries& imu, const Trajectory& trajectory, const CalibrateConfig& asked,
                              bool misfit, CalibrationResult& r) {
  if (const std::optional<Reading> alt = better_equivalent_reading(imu, trajectory, asked)) {
    r.status = Status::failed;
    std::string lines;
    for (const std::string& l : alt->config_lines) lines += (lines.empty() ? "" : "; ") + l;
    r.acceptance.diagnosis = "your files look like: " + alt->what;
    r.warnings.push_back("the positions fit the accelerometer far better read as " + alt->what + " (scale / sigma " +
                         fmt::format("{:.6g}", alt->scale_significance.value_or(0)) + "; " + alt->position_note +
                         "): the column map misreads the poses. Set " + lines +
                         "; `camimu inspect` ranks every reading");
  } else if (misfit) {  // no equivalent reading fits better: the whole ranking names what does
    r.acceptance.diagnosis = misfit_reading_advice(imu, trajectory, asked).text;
    r.warnings.push_back("step 2's misfit: " + r.acceptance.diagnosis);
  }
}

// The verdict: gyro and camera agreement, bias plausibility, self-consistency, convergence, and
// for a column map the rotation-equivalent readings. `asked` is the configuration as the user gave
// it: a held pass (config then holds the first pass's undetermined directions) still tries the
// other readings as the user's configuration reads them (a misread column map can leave the free
// scale undetermined: phone D1 read x-first).
void judge(const ImuSeries& imu, const Trajectory& trajectory, const CalibrateConfig& config, Pass& p,
           const CalibrateConfig& asked) {
  CalibrationResult& r = p.r;
  const std::optional<Step2Result>& s2 = p.s2;
  const bool implausible = !rotations_agree(config, p);
  // A column map leaves the quaternion order to the user (see check_equivalent_reading).
  const bool column_map = asked.trajectory_format.kind == TrajectoryFormat::Kind::generic && asked.solver.hold.empty();
  bool misfit = false;
  const bool inconsistent = inconsistent_with_gyro_only(config, p);
  if (implausible) {
    refuse_disagreeing_rotations(imu, trajectory, config, r);
  } else if (r.accel_bias_mps2 && !config.solver.fix_accel_bias &&
             r.accel_bias_mps2->norm() > kMaxPlausibleAccelBiasMps2) {
    refuse_implausible_accel_bias(imu, config, r);
  } else if (s2 && !r.step2.fit.within()) {
    r.status = Status::failed;
    misfit = true;
    r.acceptance.diagnosis = misfit_cause(imu, trajectory, config, asked, column_map, r);
    r.warnings.push_back(misfit_text(r) + r.acceptance.diagnosis);
  } else if (inconsistent) {
    refuse_inconsistent(imu, trajectory, config, p);
  } else if (!r.solver.converged) {
    r.status = Status::failed;
    r.warnings.push_back("the solver did not converge (" + r.solver.termination + ")");
  } else if (r.status != Status::degenerate && config.solver.hold.empty()) {
    r.status = Status::ok;
  }
  if ((r.status != Status::failed || (misfit && r.acceptance.diagnosis.empty())) && s2 && config.diagnose_readings &&
      column_map)
    check_equivalent_reading(imu, trajectory, asked, misfit, r);
}

}  // namespace

bool untrustworthy(const CalibrationResult& r, const CalibrateConfig& config) {
  if (r.status == Status::failed) return true;
  if (r.status == Status::degenerate && !config.allow_degenerate) return true;
  return false;
}

// A degenerate result with the scale fixed may be positions in the wrong unit (millimetres read as
// metres: step 2 then finds no lever arm, gravity or bias); a free-scale solve, run only then,
// names the unit (pipeline/readings.hpp).
void add_scale_advice(const ImuSeries& imu, const Trajectory& trajectory, const CalibrateConfig& config,
                      CalibrationResult& r) {
  if (!config.diagnose_readings || config.solver.free_scale || !config.estimate_full ||
      r.status != Status::degenerate || !untrustworthy(r, config))
    return;
  const std::string advice = scale_unit_advice(imu, trajectory, config);
  if (!advice.empty()) r.observability.advice.insert(r.observability.advice.begin(), advice);
}

// The accelerometer bias in the measurement model's convention. Step 2 estimates
// a_true = T_a a_meas - c (calib/translation_residual.hpp, T_a = diag(t_a) plus the lower
// off-diagonal entries); with measured = M true + b_a, M = T_a^-1 and b_a = T_a^-1 c (the same
// numbers when T_a = I), sigmas per axis from T_a^-1 diag(sigma_c^2) T_a^-T.
void accel_bias_in_measurement_model(CalibrationResult& r) {
  const Eigen::Matrix3d T = r.imu_intrinsics.accel_correction();
  if (T == Eigen::Matrix3d::Identity()) return;
  const Eigen::Matrix3d M = T.inverse();
  if (r.accel_bias_mps2) r.accel_bias_mps2 = Eigen::Vector3d(M * *r.accel_bias_mps2);
  if (r.sigma.accel_bias_mps2) {
    const Eigen::Vector3d s = *r.sigma.accel_bias_mps2;
    r.sigma.accel_bias_mps2 = Eigen::Vector3d((M * s.cwiseAbs2().asDiagonal() * M.transpose()).diagonal().cwiseSqrt());
  }
}

// Accelerometer-bias prior while the accelerometer scale is estimated (calib/step2_intrinsics.hpp),
// 1-sigma per axis. 0.1 m/s^2 (~10 mg): the residual zero-g offset of a factory-trimmed consumer
// MEMS accelerometer (datasheets give +-25 to +-40 mg untrimmed at turn-on; the held-direction
// prior, analysis/held_prior.hpp, keeps the untrimmed 0.2 m/s^2 because it covers any unit).
// Biases the shared recordings give without intrinsics (d6457bc, tools/any_rig): EuRoC
// (ADIS16448) up to 0.21 per axis (V2_01; MH_01 0.14), TUM-VI (BMI160) below 0.05, the
// simulations their truth 0.02-0.03: all within 3 sigma; the phones D1/D5 0.44-0.49 on z, beyond
// it (docs/math.md 3a: auto then holds their scale). observability.held_prior_sigma.accel_bias_mps2
// overrides it.
constexpr double kAccelBiasPriorSigmaMps2 = 0.1;

CalibrationResult calibrate_data(const ImuSeries& imu, const Trajectory& trajectory,
                                 const CalibrateConfig& configured) {
  const auto t_all = Clock::now();
  CalibrateConfig config = configured;
  // --imu-intrinsics: scale estimates every axis's scale of both sensors, scale-misalignment also
  // the accelerometer's three off-diagonal entries and the whole gyro matrix; auto lets step 2
  // decide once after its first round what the motion determines of the accelerometer's scale
  // (calib/step2_intrinsics.hpp); none holds both sensors at identity.
  const bool intrinsics = config.estimate_full && config.imu_intrinsics != "none";
  const bool misalignment = intrinsics && config.imu_intrinsics == "scale-misalignment";
  const bool fixed_scale = intrinsics && (config.imu_intrinsics == "scale" || misalignment);
  config.solver.estimate_accel_scale = {fixed_scale, fixed_scale, fixed_scale};
  config.solver.estimate_accel_misalignment = {misalignment, misalignment, misalignment};
  for (size_t k = 0; k < 9; ++k) config.solver.estimate_gyro_matrix[k] = misalignment || (fixed_scale && k % 4 == 0);
  config.solver.accel_scale_auto = intrinsics && config.imu_intrinsics == "auto";
  if (intrinsics)
    config.solver.accel_bias_prior_sigma_mps2 =
        config.observability.held_prior_sigma.accel_bias_mps2.value_or(kAccelBiasPriorSigmaMps2);
  Pass p = run_pass_or_name_the_reading(imu, trajectory, config);
  auto finish = [&](CalibrationResult r) {
    r.imu_intrinsics.mode = config.imu_intrinsics;
    if (r.imu_intrinsics.note_warns) r.warnings.push_back("imu_intrinsics: " + r.imu_intrinsics.note);
    if (config.solver.free_scale && config.diagnose_readings) {  // a free scale a unit explains
      const std::string unit = free_scale_unit_note(r.scale, r.sigma.scale);
      if (!unit.empty()) r.warnings.push_back(unit);
    }
    accel_bias_in_measurement_model(r);
    r.solver.time_s = seconds_since(t_all);
    return r;
  };
  if (!p.hold.empty()) {  // degenerate motion: the held pass decides (held_config above)
    const CalibrateConfig held = held_config(config, p);
    log::progress("degenerate motion: solving again with the undetermined directions held at their priors");
    Pass h = run_pass(imu, trajectory, held);
    judge(imu, trajectory, held, h, config);
    CalibrationResult r = merged_held_result(p, std::move(h.r));
    add_scale_advice(imu, trajectory, config, r);
    return finish(std::move(r));
  }
  judge(imu, trajectory, config, p, config);
  add_scale_advice(imu, trajectory, config, p.r);
  return finish(std::move(p.r));
}

std::string imu_sha256(const CalibrateConfig& config) {
  if (config.gyro_path.empty()) return sha256_file(config.imu_path);
  return sha256_hex(sha256_file(config.gyro_path) + "\n" + sha256_file(config.accel_path));
}

std::string imu_path_label(const CalibrateConfig& config) {
  return config.gyro_path.empty() ? config.imu_path : config.gyro_path + " + " + config.accel_path;
}

namespace {
// Every reader returns strictly increasing stamps (a stamp going back is the file's InputError,
// a repeated one is dropped with a warning); the stages after it rely on that.
template <class T>
void check_strictly_increasing(const std::vector<T>& v, const std::string& path) {
  CAMIMU_CHECK(
      std::adjacent_find(v.begin(), v.end(), [](const T& a, const T& b) { return a.t_ns >= b.t_ns; }) == v.end(),
      "the reader of " + path + " returned stamps that do not increase");
}
}  // namespace

ImuSeries read_imu_input(const CalibrateConfig& config) {
  ImuSeries imu = !config.gyro_path.empty() ? read_imu_streams(config.gyro_path, config.accel_path, config.imu_format)
                  : !config.imu_format.topic.name.empty() ? read_imu_topic(config.imu_path, config.imu_format)
                                                          : read_imu_csv(config.imu_path, config.imu_format);
  check_strictly_increasing(imu.samples, imu.path);
  return imu;
}

Trajectory read_trajectory_input(const CalibrateConfig& config) {
  Trajectory traj = !config.trajectory_format.topic.name.empty()
                        ? read_trajectory_topic(config.trajectory_path, config.trajectory_format)
                        : read_trajectory(config.trajectory_path, config.trajectory_format);
  check_strictly_increasing(traj.poses, traj.path);
  return traj;
}

CalibrationResult calibrate(const CalibrateConfig& config) {
  validate_calibrate_config(config, false);
  const auto t0 = Clock::now();
  // The input hashes only go into the output: with a second thread they are computed while the
  // files are parsed and the solves run (hash_inputs is then the wait for them, usually 0).
  // A recording that holds both topics is hashed once.
  auto hash_inputs = [&config]() {
    const std::string imu = imu_sha256(config);
    const bool same_file = config.gyro_path.empty() && config.trajectory_path == config.imu_path;
    return std::make_pair(imu, same_file ? imu : sha256_file(config.trajectory_path));
  };
  std::future<std::pair<std::string, std::string>> hashes =
      std::async(config.solver.num_threads > 1 ? std::launch::async : std::launch::deferred, carry(hash_inputs));
  log::progress("read: " + imu_path_label(config) + ", " + config.trajectory_path);
  const ImuSeries imu = read_imu_input(config);
  const Trajectory traj = read_trajectory_input(config);
  const double t_read = seconds_since(t0);
  CalibrationResult r = calibrate_data(imu, traj, config);
  r.solver.stage_times_s.insert(r.solver.stage_times_s.begin(), {"read", t_read});
  const auto t1 = Clock::now();
  // The trajectory put on the IMU at the result (pipeline/aligned_outputs.hpp): report.html's
  // specific-force plot (only report.html reads it: 0.33 s of the 1 h, 1 kHz run's 4.4 s), and
  // the aligned-trajectory export when asked for.
  if (config.report) fill_specific_force(imu, traj, r);
  if (std::find(config.exports.begin(), config.exports.end(), "aligned-trajectory") != config.exports.end())
    r.aligned_trajectory = aligned_trajectory(traj, r);
  r.solver.stage_times_s.emplace_back("aligned_outputs", seconds_since(t1));
  const auto t2 = Clock::now();
  std::tie(r.imu.sha256, r.trajectory.sha256) = hashes.get();
  if (!config.gyro_path.empty() && r.imu.streams.size() == 2) {
    r.imu.streams[0].sha256 = sha256_file(config.gyro_path);
    r.imu.streams[1].sha256 = sha256_file(config.accel_path);
  }
  r.solver.stage_times_s.emplace_back("hash_inputs", seconds_since(t2));
  r.solver.time_s += t_read + seconds_since(t1);
  return r;
}

}  // namespace camimu
