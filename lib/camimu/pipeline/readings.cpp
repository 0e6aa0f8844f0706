// Ranks the readings of the input files by how well the data fits each (readings.hpp).
#include "camimu/pipeline/readings.hpp"

#include <algorithm>
#include <cmath>
#include <functional>

#include <fmt/format.h>

#include "camimu/analysis/rotation_agreement.hpp"
#include "camimu/calib/step1.hpp"
#include "camimu/core/errors.hpp"
#include "camimu/core/log.hpp"
#include "camimu/core/parallel.hpp"
#include "camimu/core/robust_stats.hpp"
#include "camimu/core/units.hpp"
#include "camimu/io/parse_util.hpp"
#include "camimu/pipeline/calibrate.hpp"
#include "camimu/sync/pose_noise.hpp"
#include "camimu/sync/time_alignment.hpp"

namespace camimu {
namespace {

// Rotation residuals within this factor of the best do not tell readings apart: on a trajectory
// whose orientation barely changes some misreadings are nearly equivalent (the bundled sample:
// w-first read x-first 1.8 % against R_cam_world 1.8 %; distinct readings differ by 5-40x).
constexpr double kTieRatio = 1.5;
constexpr double kPositionFitSpan_s = 60.0;
// The screen of the position readings (fit_positions_of_tied): free-scale solves over the first
// seconds only, without the joint refinement, the accelerometer intrinsics or the drift. A misread position meaning makes step 2 iterate (60-70 iterations, 4-5 s per 60 s solve
// on TUM-VI room1, against 0.7 s for the right reading); screened over 5 s the four readings cost
// 0.15-0.6 s each and the right one alone determines a scale (TUM-VI room1: scale / sigma 35,
// the others none). A screen that does not single out one reading decides nothing: then every
// reading gets its full solve, as without a screen; the winner always gets its full solve.
constexpr double kPositionScreenSpan_s = 5.0;
// A reading whose scale significance is this many times the one as given fits clearly better.
// Measured ratios of correct to rotation-equivalent misreadings: 6.2 (phone D1), 72 (EuRoC
// MH_01), 50 (TUM-VI room1); between correct readings of one file they are 1.
constexpr double kClearlyBetter = 3.0;
// A scale with scale / sigma below this is not determined well enough to judge a unit by, nor to
// let a screen pick a reading (correct readings of the shared recordings: 22-748 over 60 s; over
// the 5 s screen TUM-VI room1 35, EuRoC MH_01 86, phone D1 2.2, which then gets every full solve).
constexpr double kDeterminedScaleSignificance = 10.0;

// ---- what a reading is ----

// The quaternion's columns as the reader took them (x, y, z, w), and how the file may order them.
enum class QuaternionOrder { as_read, w_first_read_x_first, x_first_read_w_first };

struct PoseReading {
  QuaternionOrder order = QuaternionOrder::as_read;
  PoseRotation rotation = PoseRotation::R_world_cam;
  PosePosition position = PosePosition::p_world_cam;
};

enum class ImuReading {
  as_read,
  swapped,
  gyro_degps,
  gyro_radps,
  imu_time_up,
  imu_time_down,
  pose_time_up,
  pose_time_down
};

// The quaternion and position fields of a pose as the reader parsed them, before it applied the
// configured conventions (their inverse: formats.hpp).
struct RawPose {
  int64_t t_ns;
  Eigen::Quaterniond q;
  Eigen::Vector3d p;
};

std::vector<RawPose> raw_fields(const std::vector<StampedPose>& poses, const TrajectoryFormat& f) {
  std::vector<RawPose> raw;
  raw.reserve(poses.size());
  for (const StampedPose& s : poses) {
    RawPose r{s.t_ns, s.q_world_cam, s.p_world_cam};
    if (f.position == PosePosition::p_cam_world) r.p = -(s.q_world_cam.conjugate() * s.p_world_cam);
    if (f.rotation == PoseRotation::R_cam_world) r.q = s.q_world_cam.conjugate();
    raw.push_back(r);
  }
  return raw;
}

Eigen::Quaterniond reorder(const Eigen::Quaterniond& q, QuaternionOrder o) {
  switch (o) {
    case QuaternionOrder::as_read: return q;
    // Read (x, y, z, w) = file (w, x, y, z).
    case QuaternionOrder::w_first_read_x_first: return Eigen::Quaterniond(q.x(), q.y(), q.z(), q.w()).normalized();
    // Read (w, x, y, z) = file (x, y, z, w).
    case QuaternionOrder::x_first_read_w_first: return Eigen::Quaterniond(q.z(), q.w(), q.x(), q.y()).normalized();
  }
  return q;
}

std::vector<StampedPose> poses_for(const std::vector<RawPose>& raw, const PoseReading& r) {
  std::vector<StampedPose> out(raw.size());
  for (size_t i = 0; i < raw.size(); ++i) {
    Eigen::Quaterniond q = reorder(raw[i].q, r.order);
    if (r.rotation == PoseRotation::R_cam_world) q = q.conjugate();
    out[i].t_ns = raw[i].t_ns;
    out[i].q_world_cam = q;
    out[i].p_world_cam = r.position == PosePosition::p_world_cam ? raw[i].p : Eigen::Vector3d(-(q * raw[i].p));
    if (i > 0 && out[i - 1].q_world_cam.coeffs().dot(q.coeffs()) < 0) out[i].q_world_cam.coeffs() *= -1;
  }
  return out;
}

// ---- how each reading is written in a config ----

const char* rotation_name(PoseRotation r) { return r == PoseRotation::R_world_cam ? "R_world_cam" : "R_cam_world"; }
const char* position_name(PosePosition p) { return p == PosePosition::p_world_cam ? "camera_centre" : "t_cam_world"; }

// Columns of the quaternion in the file, as a config key and list and as the columns of qx, qy,
// qz, qw (for --trajectory-columns), for the layouts whose columns are known; empty otherwise.
struct QuaternionColumns {
  std::string yaml;
  int xyzw[4] = {0, 0, 0, 0};
};
QuaternionColumns quaternion_columns(const TrajectoryFormat& f, QuaternionOrder o) {
  int c[4] = {f.col_q[0], f.col_q[1], f.col_q[2], f.col_q[3]};  // read as x, y, z, w
  if (f.kind == TrajectoryFormat::Kind::tum) c[0] = 4, c[1] = 5, c[2] = 6, c[3] = 7;
  else if (f.kind == TrajectoryFormat::Kind::euroc_csv) c[0] = 5, c[1] = 6, c[2] = 7, c[3] = 4;
  else if (f.kind != TrajectoryFormat::Kind::generic) return {};
  QuaternionColumns q;
  if (o == QuaternionOrder::w_first_read_x_first) {  // w in the column read as x, ...
    q.yaml = fmt::format("quaternion_wxyz: [{}, {}, {}, {}]", c[0], c[1], c[2], c[3]);
    q.xyzw[0] = c[1], q.xyzw[1] = c[2], q.xyzw[2] = c[3], q.xyzw[3] = c[0];
  } else if (o == QuaternionOrder::x_first_read_w_first) {  // x in the column read as w, ...
    q.yaml = fmt::format("quaternion_xyzw: [{}, {}, {}, {}]", c[3], c[0], c[1], c[2]);
    q.xyzw[0] = c[3], q.xyzw[1] = c[0], q.xyzw[2] = c[1], q.xyzw[3] = c[2];
  } else {
    q.yaml = fmt::format("quaternion_xyzw: [{}, {}, {}, {}]", c[0], c[1], c[2], c[3]);
    std::copy(c, c + 4, q.xyzw);
  }
  return q;
}

// Whether the configured layout reads the quaternion x first (TUM order) or w first (EuRoC).
bool reads_x_first(const TrajectoryFormat& f) {
  return f.kind != TrajectoryFormat::Kind::euroc_csv && f.kind != TrajectoryFormat::Kind::vins_fusion &&
         f.kind != TrajectoryFormat::Kind::orbslam3_euroc_gt &&
         !(f.kind == TrajectoryFormat::Kind::generic && f.col_q[3] < f.col_q[0]);
}

// The config lines of a pose reading relative to the configured format.
void describe(const PoseReading& r, const CalibrateConfig& config, bool with_position, Reading& out) {
  const TrajectoryFormat& f = config.trajectory_format;
  const bool file_x_first = reads_x_first(f);
  const bool x_first =
      r.order == QuaternionOrder::as_read ? file_x_first : r.order == QuaternionOrder::x_first_read_w_first;
  const bool rotation_inverted = r.rotation != f.rotation;
  const bool position_changed = with_position && r.position != f.position;
  out.what =
      std::string("quaternion ") + (x_first ? "x-first" : "w-first") + ", " + rotation_name(r.rotation) +
      (with_position ? std::string(", position = ") +
                           (r.position == PosePosition::p_world_cam ? "camera centre" : "translation of T_cam_world")
                     : "") +
      (rotation_inverted && position_changed ? " (the poses inverted)"
       : rotation_inverted                   ? " (the rotation inverted)"
       : position_changed                    ? " (the position's meaning changed)"
                                             : "");
  if (r.order != QuaternionOrder::as_read) {
    const QuaternionColumns q = quaternion_columns(f, r.order);
    if (q.yaml.empty()) {
      out.config_lines.push_back("# the quaternion columns are in the other order than " +
                                 config.trajectory_format_name +
                                 " writes them: read the file with format: generic and a column map");
    } else {
      const bool generic = f.kind == TrajectoryFormat::Kind::generic;
      if (!generic) {
        const bool tum = f.kind == TrajectoryFormat::Kind::tum;
        out.config_lines.push_back("trajectory.format: generic");
        out.config_lines.push_back(std::string("trajectory.delimiter: ") + (tum ? "space" : "','"));
        const std::string unit = tum ? io_detail::time_unit_name(f.time_unit) : "ns";
        out.config_lines.push_back("trajectory.time_unit: " + unit);
        out.flags.push_back("--trajectory-format generic");
        out.flags.push_back(std::string("--trajectory-delimiter ") + (tum ? "space" : ","));
        out.flags.push_back("--trajectory-time-unit " + unit);
      }
      // A generic layout keeps its own time and position columns; the named ones use 0 and 1-3.
      const int t = generic ? f.col_t : 0;
      const int p[3] = {generic ? f.col_p[0] : 1, generic ? f.col_p[1] : 2, generic ? f.col_p[2] : 3};
      out.config_lines.push_back(
          fmt::format("trajectory.columns: {{t: {}, position: [{}, {}, {}], {}}}", t, p[0], p[1], p[2], q.yaml));
      out.flags.push_back(fmt::format("--trajectory-columns {},{},{},{},{},{},{},{}", t, p[0], p[1], p[2], q.xyzw[0],
                                      q.xyzw[1], q.xyzw[2], q.xyzw[3]));
    }
  }
  if (r.rotation != f.rotation) {
    out.config_lines.push_back(std::string("trajectory.rotation: ") + rotation_name(r.rotation));
    out.flags.push_back(std::string("--pose-rotation ") + rotation_name(r.rotation));
  }
  if (with_position && r.position != f.position) {
    out.config_lines.push_back(std::string("trajectory.position: ") + position_name(r.position));
    out.flags.push_back(std::string("--pose-position ") +
                        (r.position == PosePosition::p_world_cam ? "p_world_cam" : "p_cam_world"));
  }
}

TimeUnit shifted(TimeUnit u, int direction) {  // direction +1: stamps 10^3 x longer (ns -> us)
  const TimeUnit order[4] = {TimeUnit::ns, TimeUnit::us, TimeUnit::ms, TimeUnit::s};
  int i = 0;
  while (order[i] != u) ++i;
  return order[std::clamp(i + direction, 0, 3)];
}

void describe(ImuReading k, const CalibrateConfig& config, Reading& out) {
  const bool split = !config.gyro_path.empty();
  const ImuFormat& f = config.imu_format;
  switch (k) {
    case ImuReading::as_read: return;
    case ImuReading::swapped: {
      out.what = "the IMU's gyro and accelerometer columns swapped (their columns look swapped)";
      if (split) {
        out.config_lines.push_back("# imu.gyro.path and imu.accel.path name each other's file");
        out.flags.push_back("--gyro " + config.accel_path);
        out.flags.push_back("--accel " + config.gyro_path);
        return;
      }
      // The configured columns with gyro and accelerometer exchanged (a named layout's are
      // EuRoC's, 0; 1-3; 4-6, which generic keeps by default, with its delimiter).
      const bool generic = f.kind == ImuFormat::Kind::generic;
      const int t = generic ? f.col_t : 0;
      const int g[3] = {generic ? f.col_accel[0] : 4, generic ? f.col_accel[1] : 5, generic ? f.col_accel[2] : 6};
      const int a[3] = {generic ? f.col_gyro[0] : 1, generic ? f.col_gyro[1] : 2, generic ? f.col_gyro[2] : 3};
      out.config_lines.push_back(
          fmt::format("imu.format: generic\nimu.columns: {{t: {}, gyro: [{}, {}, {}], accel: [{}, {}, {}]}}", t, g[0],
                      g[1], g[2], a[0], a[1], a[2]));
      out.flags.push_back("--imu-format generic");
      out.flags.push_back(fmt::format("--imu-columns {},{},{},{},{},{},{}", t, g[0], g[1], g[2], a[0], a[1], a[2]));
      return;
    }
    case ImuReading::gyro_degps:
      out.what = "gyro in deg/s (as read: rad/s)";
      out.config_lines.push_back(split ? "imu.gyro.unit: degps" : "imu.gyro_unit: degps");
      out.flags.push_back("--gyro-unit degps");
      return;
    case ImuReading::gyro_radps:
      out.what = "gyro in rad/s (as read: deg/s)";
      out.config_lines.push_back(split ? "imu.gyro.unit: radps" : "imu.gyro_unit: radps");
      out.flags.push_back("--gyro-unit radps");
      return;
    case ImuReading::imu_time_up:
    case ImuReading::imu_time_down: {
      const TimeUnit declared = split ? f.gyro_stream.time_unit : f.time_unit;
      const TimeUnit u = shifted(declared, k == ImuReading::imu_time_up ? 1 : -1);
      out.what = std::string("IMU stamps in ") + io_detail::time_unit_name(u) +
                 " (as read: " + io_detail::time_unit_name(declared) + ")";
      out.config_lines.push_back(split ? std::string("imu.gyro.time_unit: ") + io_detail::time_unit_name(u) +
                                             "\nimu.accel.time_unit: " + io_detail::time_unit_name(u)
                                       : std::string("imu.time_unit: ") + io_detail::time_unit_name(u));
      out.flags.push_back(std::string("--imu-time-unit ") + io_detail::time_unit_name(u));
      return;
    }
    case ImuReading::pose_time_up:
    case ImuReading::pose_time_down: {
      const TimeUnit declared = config.trajectory_format.time_unit;
      const TimeUnit u = shifted(declared, k == ImuReading::pose_time_up ? 1 : -1);
      out.what = std::string("trajectory stamps in ") + io_detail::time_unit_name(u) +
                 " (as read: " + io_detail::time_unit_name(declared) + ")";
      out.config_lines.push_back(std::string("trajectory.time_unit: ") + io_detail::time_unit_name(u));
      out.flags.push_back(std::string("--trajectory-time-unit ") + io_detail::time_unit_name(u));
      return;
    }
  }
}

// ---- how each reading is judged ----

struct Fit {
  double residual_ratio = HUGE_VAL, excess_ratio = HUGE_VAL, time_offset_s = 0;
  bool agrees = false;
};

// A quick rotation-only calibration of (imu, poses) re-aligned in time: closed-form rotation and
// linear gyro bias on the rotation intervals, judged by analysis/rotation_agreement.hpp.
Fit rotation_fit(const std::vector<ImuSample>& imu, const std::vector<StampedPose>& poses,
                 const CalibrateConfig& config) {
  Fit fit;
  if (imu.size() < 10 || poses.size() < 10) return fit;
  Step1State x;
  try {
    const TimeAlignment ta = align_time(imu, poses, config.alignment);
    x.time_offset_s = ta.clock_offset_s + ta.time_offset_s;
  } catch (const std::exception&) {
    return fit;  // no overlap, too little motion: this reading does not fit
  }
  const IntervalSet set = build_intervals(imu, poses, x, config.solver, false);
  if (set.rotation.size() < 10) return fit;
  const RotationInit init = initial_rotation(set, poses, config.solver);
  if (init.windows_used < 3) return fit;
  x.q_imu_cam = init.q_imu_cam;
  x.gyro_bias_radps = initial_gyro_bias(set, x.q_imu_cam);
  const double sigma_c = estimate_pose_noise(poses).rotation_noise_rad;
  const RotationAgreement ag =
      rotation_agreement(set, poses, x, sigma_c, config.solver.imu_noise.gyro_noise_density_radps_sqrthz);
  if (ag.windows == 0) return fit;
  fit.residual_ratio = ag.residual_ratio;
  fit.excess_ratio = ag.excess_ratio;
  fit.agrees = ag.agree;
  fit.time_offset_s = x.time_offset_s;
  return fit;
}

std::vector<ImuSample> imu_for(const std::vector<ImuSample>& imu, ImuReading k) {
  std::vector<ImuSample> m = imu;
  const double deg = kPi / 180;
  for (ImuSample& s : m) {
    switch (k) {
      case ImuReading::swapped: std::swap(s.gyro_radps, s.accel_mps2); break;
      case ImuReading::gyro_degps: s.gyro_radps *= deg; break;
      case ImuReading::gyro_radps: s.gyro_radps /= deg; break;
      case ImuReading::imu_time_up: s.t_ns *= 1000; break;  // overflow is excluded by the caller
      case ImuReading::imu_time_down: s.t_ns /= 1000; break;
      default: break;
    }
  }
  return m;
}

bool scalable(int64_t first_ns, int64_t last_ns) {
  constexpr int64_t kMax = (int64_t{1} << 62) / 1000;
  return std::abs(first_ns) < kMax && std::abs(last_ns) < kMax;
}

// Order of the readings: agreeing before disagreeing, then by the rotation residual. Agreeing
// readings within 10 % of the best one are not told apart by the rotation test (an orientation
// that barely changes makes some misreadings equivalent): among them the position fit decides,
// then the configured reading. Disagreeing readings are ordered by their residual alone, so the
// table's residuals rise down the ranks outside that front group.
// (Exactly equivalent, always: reading a w-first quaternion x-first permutes its components, an
// odd permutation; composed with the conjugation of a direction swap it is a rotation of R^4,
// q -> a conj(q) b for fixed unit a, b. The camera's relative rotations then match up to the
// constant b, which R_imu_cam absorbs; the world turns by a, which only the positions show.)
template <typename T>
void rank_by_fit(std::vector<T>& items, const std::function<const Reading&(const T&)>& of) {
  std::stable_sort(items.begin(), items.end(), [&](const T& x, const T& y) {
    const Reading &a = of(x), &b = of(y);
    if (a.rotation_agrees != b.rotation_agrees) return a.rotation_agrees;
    return a.rotation_residual_ratio < b.rotation_residual_ratio;
  });
  if (items.empty() || !of(items.front()).rotation_agrees) return;
  const double best = of(items.front()).rotation_residual_ratio;
  size_t n = 0;
  while (n < items.size() && of(items[n]).rotation_agrees && of(items[n]).rotation_residual_ratio <= 1.1 * best) ++n;
  std::stable_sort(items.begin(), items.begin() + static_cast<std::ptrdiff_t>(n), [&](const T& x, const T& y) {
    const Reading &a = of(x), &b = of(y);
    const double pa = a.scale_significance.value_or(-HUGE_VAL), pb = b.scale_significance.value_or(-HUGE_VAL);
    if (pa != pb) return pa > pb;
    return a.as_configured && !b.as_configured;
  });
}

// The position fit of one reading: the rms of the step-2 position residual after a full
// calibration, or a note saying why it could not run.
void position_fit(const std::vector<ImuSample>& imu, const std::vector<StampedPose>& poses,
                  const CalibrateConfig& config, Reading& out, double span_s = kPositionFitSpan_s) {
  CalibrateConfig c = config;
  c.estimate_full = true;
  // Free scale: a reading's positions must fit the accelerometer up to a scale whether or not the
  // trajectory is metric (SfM, monocular SLAM), so the test does not depend on --scale.
  c.solver.free_scale = true;
  c.diagnose_readings = false;
  ImuSeries series;
  series.samples = imu;
  Trajectory traj;
  // The first kPositionFitSpan_s of poses: enough motion for step 2 on every shared recording
  // (the phones' 60 s are used whole), and it keeps the up to six solves near a second on
  // EuRoC's 180 s files. The screen (fit_positions_of_tied) uses kPositionScreenSpan_s.
  const int64_t end_ns = poses.front().t_ns + static_cast<int64_t>(span_s * 1e9);
  for (const StampedPose& p : poses)
    if (p.t_ns <= end_ns) traj.poses.push_back(p);
  // The trial calibration's warnings are not the user's: this thread (and the threads it hands
  // work to, log::carry) log errors only while it runs; other threads keep their level.
  const log::Scoped quiet(log::Level::error);
  try {
    const CalibrationResult r = calibrate_data(series, traj, c);
    if (r.position_residuals && std::isfinite(r.position_residuals->after.rms))
      out.position_rms_m = r.position_residuals->after.rms;
    if (r.sigma.scale && *r.sigma.scale > 0 && std::isfinite(r.scale / *r.sigma.scale))
      out.scale_significance = r.scale / *r.sigma.scale;
    if (out.scale_significance) out.scale = r.scale;
    if (!out.scale_significance)
      out.position_note = "the scale was not determined (status " + std::string(status_name(r.status)) + ")";
  } catch (const std::exception& e) {
    out.position_note = std::string("step 2 failed: ") + e.what();
  }
}

}  // namespace

namespace {

struct Candidate {
  Reading reading;
  PoseReading pose;
  ImuReading imu = ImuReading::as_read;
  std::function<void(Candidate&)> judge;  // the rotation fit, run by judge_all
};

// The rotation fit of one reading: its residual against the gyro, agreement and time offset.
void judge(Candidate& c, const std::vector<ImuSample>& m, const std::vector<StampedPose>& poses,
           const CalibrateConfig& config) {
  const Fit fit = rotation_fit(m, poses, config);
  c.reading.rotation_residual_ratio = fit.residual_ratio, c.reading.rotation_excess_ratio = fit.excess_ratio;
  c.reading.rotation_agrees = fit.agrees, c.reading.time_offset_s = fit.time_offset_s;
}

// Trajectory readings: quaternion order x direction, positions as configured.
void add_pose_candidates(const ImuSeries& imu, const std::vector<RawPose>& raw, const CalibrateConfig& config,
                         std::vector<Candidate>& candidates) {
  const TrajectoryFormat& f = config.trajectory_format;
  const PoseRotation other_rotation =
      f.rotation == PoseRotation::R_world_cam ? PoseRotation::R_cam_world : PoseRotation::R_world_cam;
  // The other order is the one writers use: w first where x first was read, and the reverse.
  const QuaternionOrder other_order =
      reads_x_first(f) ? QuaternionOrder::w_first_read_x_first : QuaternionOrder::x_first_read_w_first;
  for (const QuaternionOrder o : {QuaternionOrder::as_read, other_order}) {
    for (const PoseRotation rot : {f.rotation, other_rotation}) {
      Candidate c;
      c.pose = {o, rot, f.position};
      c.reading.as_configured = o == QuaternionOrder::as_read && rot == f.rotation;
      describe(c.pose, config, false, c.reading);
      c.judge = [&imu, &raw, &config](Candidate& x) { judge(x, imu.samples, poses_for(raw, x.pose), config); };
      candidates.push_back(c);
    }
  }
}

// IMU readings, with the trajectory as configured.
void add_imu_candidates(const ImuSeries& imu, const Trajectory& trajectory, const std::vector<RawPose>& raw,
                        const CalibrateConfig& config, std::vector<Candidate>& candidates) {
  const TrajectoryFormat& f = config.trajectory_format;
  for (const ImuReading k :
       {ImuReading::swapped, ImuReading::gyro_degps, ImuReading::gyro_radps, ImuReading::imu_time_up,
        ImuReading::imu_time_down, ImuReading::pose_time_up, ImuReading::pose_time_down}) {
    const bool pose_time = k == ImuReading::pose_time_up || k == ImuReading::pose_time_down;
    // A time unit already at the end of ns .. s has no neighbour on that side.
    const TimeUnit imu_unit =
        config.gyro_path.empty() ? config.imu_format.time_unit : config.imu_format.gyro_stream.time_unit;
    if ((k == ImuReading::imu_time_up && imu_unit == TimeUnit::s) ||
        (k == ImuReading::imu_time_down && imu_unit == TimeUnit::ns) ||
        (k == ImuReading::pose_time_up && f.time_unit == TimeUnit::s) ||
        (k == ImuReading::pose_time_down && f.time_unit == TimeUnit::ns))
      continue;
    // The other gyro unit only: read in rad/s, the file may be in deg/s, and the reverse.
    if ((k == ImuReading::gyro_degps && config.imu_format.gyro_unit != GyroUnit::radps) ||
        (k == ImuReading::gyro_radps && config.imu_format.gyro_unit != GyroUnit::degps))
      continue;
    if (k == ImuReading::imu_time_up && !scalable(imu.samples.front().t_ns, imu.samples.back().t_ns)) continue;
    if (k == ImuReading::pose_time_up && !scalable(raw.front().t_ns, raw.back().t_ns)) continue;
    Candidate c;
    c.pose = {QuaternionOrder::as_read, f.rotation, f.position};
    c.imu = k;
    describe(k, config, c.reading);
    c.judge = [&imu, &trajectory, &config, pose_time](Candidate& x) {
      std::vector<StampedPose> poses = trajectory.poses;
      if (pose_time)
        for (StampedPose& p : poses) p.t_ns = x.imu == ImuReading::pose_time_up ? p.t_ns * 1000 : p.t_ns / 1000;
      judge(x, pose_time ? imu.samples : imu_for(imu.samples, x.imu), poses, config);
    };
    candidates.push_back(c);
  }
}

// The rotation fits of every candidate: independent, so side by side on the configured threads
// (each builds its own copy of the inputs, so at most one copy per thread lives at a time).
void judge_all(std::vector<Candidate>& candidates, const CalibrateConfig& config) {
  parallel_chunks(candidates.size(), useful_threads(config.solver.num_threads, candidates.size(), 1),
                  [&](size_t, size_t begin, size_t end) {
                    for (size_t k = begin; k < end; ++k) candidates[k].judge(candidates[k]);
                  });
}

// Accelerometer units from the median |a| against gravity (a rotation fit cannot tell), judged
// on the IMU as the best rotation reading reads it (with gyro and accelerometer swapped back when
// that reading swaps them): a note, the config line and flag that fix them (empty when they fit),
// and the factor that turns the values as read into m/s^2.
struct AccelUnits {
  std::string line, flag;
  double scale = 1;
};
AccelUnits accelerometer_units(const std::vector<ImuSample>& imu, const CalibrateConfig& config,
                               ReadingReport& report) {
  std::vector<double> norms;
  const size_t stride = std::max<size_t>(1, imu.size() / 20000);
  for (size_t i = 0; i < imu.size(); i += stride) norms.push_back(imu[i].accel_mps2.norm());
  const double m = median(norms), g = config.solver.gravity_norm_mps2, g0 = config.imu_format.standard_gravity_mps2;
  const std::string key = config.gyro_path.empty() ? "imu.accel_unit" : "imu.accel.unit";
  if (std::abs(m * g0 - g) < 0.2 * g) {
    report.notes.push_back("accelerometer: median |accel| is " + fmt::format("{:.3g}", m) +
                           " m/s^2 as read: the accelerometer looks like g (" + key + ": g)");
    return {key + ": g", "--accel-unit g", g0};
  }
  if (std::abs(m / g0 - g) < 0.2 * g) {
    report.notes.push_back("accelerometer: median |accel| is " + fmt::format("{:.4g}", m) +
                           " m/s^2 as read: the accelerometer looks like m/s^2 read as g (" + key + ": mps2)");
    return {key + ": mps2", "--accel-unit mps2", 1 / g0};
  }
  report.notes.push_back("accelerometer: median |accel| is " + fmt::format("{:.4g}", m) + " m/s^2 (gravity " +
                         fmt::format("{:.4g}", g) + ")" +
                         (std::abs(m - g) < 0.2 * g ? ": the accelerometer units fit" : ""));
  return {};
}

// The readings the rotation test cannot tell from the best: residual within kTieRatio of it, at
// most three of them (the pose readings come in exactly equivalent pairs, and an IMU reading may
// tie as well).
size_t count_tied(const std::vector<Candidate>& candidates) {
  const double best_ratio = candidates.front().reading.rotation_residual_ratio;
  size_t n_tied = 0;
  while (n_tied < candidates.size() && n_tied < 3 && candidates[n_tied].reading.rotation_agrees &&
         candidates[n_tied].reading.rotation_residual_ratio <= kTieRatio * best_ratio)
    ++n_tied;
  return n_tied;
}

// The tied reading `tied` with the position meaning `pos`, described for the step-2 fit (its IMU
// reading first) and keeping its rotation fit.
Candidate position_candidate(const Candidate& tied, PosePosition pos, const CalibrateConfig& config) {
  Candidate c = tied;
  c.pose.position = pos;
  c.reading = Reading{};
  c.reading.as_configured = tied.reading.as_configured && pos == config.trajectory_format.position;
  describe(c.pose, config, true, c.reading);
  if (tied.imu != ImuReading::as_read) {
    Reading i;
    describe(tied.imu, config, i);
    c.reading.what = i.what + "; " + c.reading.what;
    c.reading.config_lines.insert(c.reading.config_lines.begin(), i.config_lines.begin(), i.config_lines.end());
    c.reading.flags.insert(c.reading.flags.begin(), i.flags.begin(), i.flags.end());
  }
  c.reading.rotation_residual_ratio = tied.reading.rotation_residual_ratio;
  c.reading.rotation_excess_ratio = tied.reading.rotation_excess_ratio;
  c.reading.rotation_agrees = true;
  c.reading.time_offset_s = tied.reading.time_offset_s;
  return c;
}

// The step-2 fits' readings (each tied one under both position meanings), with the IMU and poses
// each reads.
struct PositionFits {
  std::vector<Candidate> fitted;
  std::vector<std::vector<ImuSample>> imus;     // per tied reading
  std::vector<std::vector<StampedPose>> poses;  // per fitted reading
  std::vector<size_t> imu_of;                   // fitted reading -> its tied reading's IMU
};

PositionFits position_fits(const ImuSeries& imu, const std::vector<RawPose>& raw, const CalibrateConfig& config,
                           double accel_scale, const std::vector<Candidate>& candidates, size_t n_tied) {
  PositionFits p;
  for (size_t t = 0; t < n_tied; ++t) {
    const Candidate& best = candidates[t];
    const bool pose_time = best.imu == ImuReading::pose_time_up || best.imu == ImuReading::pose_time_down;
    p.imus.push_back(best.imu == ImuReading::as_read || pose_time ? imu.samples : imu_for(imu.samples, best.imu));
    if (accel_scale != 1)  // the accelerometer in the units it fits (accelerometer_units)
      for (ImuSample& x : p.imus.back()) x.accel_mps2 *= accel_scale;
    for (const PosePosition pos : {PosePosition::p_world_cam, PosePosition::p_cam_world}) {
      const Candidate c = position_candidate(best, pos, config);
      p.poses.push_back(poses_for(raw, c.pose));
      if (pose_time)
        for (StampedPose& x : p.poses.back())
          x.t_ns = best.imu == ImuReading::pose_time_up ? x.t_ns * 1000 : x.t_ns / 1000;
      p.imu_of.push_back(t);
      p.fitted.push_back(c);
    }
  }
  return p;
}

// Solves of the readings `which`, side by side: each on one thread when two run at once, the
// readings dealt out in turn (a misread one costs several times the right one). The screen
// needs only a ranking: no joint refinement, accelerometer intrinsics or drift (the held pass
// stays: unheld, a degenerate first pass gives a misread reading half the right one's scale /
// sigma, TUM-VI room1: 16 against 33).
void solve_positions(const PositionFits& p, const CalibrateConfig& config, const std::vector<size_t>& which,
                     bool screen, std::vector<Reading>& out) {
  const size_t threads = static_cast<size_t>(useful_threads(config.solver.num_threads, which.size(), 1));
  CalibrateConfig c = config;
  if (threads > 1) c.solver.num_threads = 1;
  if (screen) c.imu_intrinsics = "none", c.clock_drift = DriftMode::fixed, c.solver.joint_refinement = false;
  const double span_s = screen ? kPositionScreenSpan_s : kPositionFitSpan_s;
  parallel_chunks(threads, static_cast<int>(threads), [&](size_t chunk, size_t, size_t) {
    for (size_t k = chunk; k < which.size(); k += threads)
      position_fit(p.imus[p.imu_of[which[k]]], p.poses[which[k]], c, out[which[k]], span_s);
  });
}

double significance(const Reading& r) { return r.scale_significance.value_or(0); }

// What the screen says: the reading with the best scale / sigma, the best of the others, and
// whether the winner stands out (logged with every screened value).
struct ScreenVerdict {
  size_t winner = 0;
  double others = 0;
  bool decided = false;
};

ScreenVerdict screen_verdict(const std::vector<Reading>& screened) {
  ScreenVerdict v;
  for (size_t k = 1; k < screened.size(); ++k)
    if (significance(screened[k]) > significance(screened[v.winner])) v.winner = k;
  for (size_t k = 0; k < screened.size(); ++k)
    if (k != v.winner) v.others = std::max(v.others, significance(screened[k]));
  v.decided = !screened.empty() && significance(screened[v.winner]) >= kDeterminedScaleSignificance &&
              significance(screened[v.winner]) > kClearlyBetter * v.others;
  std::string screen_line;
  for (size_t k = 0; k < screened.size(); ++k)
    screen_line += (k ? ", " : "") + fmt::format("{:.3g}", significance(screened[k]));
  log::info("readings: screened over " + fmt::format("{:g}", kPositionScreenSpan_s) + " s, scale / sigma " +
            screen_line +
            (v.decided ? ": one stands out, solved in full" : ": none stands out, every one solved in full"));
  return v;
}

// The step-2 fit's results of `from` into `to`.
void keep_position_fit(const Reading& from, Reading& to) {
  to.scale_significance = from.scale_significance;
  to.position_rms_m = from.position_rms_m;
  to.scale = from.scale;
  to.position_note = from.position_note;
}

// Position meanings, by full calibrations, for the readings the rotation test cannot tell from
// the best (count_tied). The fitted readings replace the tied ones at the front, best step-2 fit
// first.
// Ranked cheaply first: every one is screened over kPositionScreenSpan_s (independent solves, on
// the configured threads). When one screens a determined scale (kDeterminedScaleSignificance)
// kClearlyBetter times above every other, and its full solve stays kClearlyBetter times above
// their screens, only it is solved in full (the others keep their screen, named in
// position_note); otherwise every one is, as without the screen.
void fit_positions_of_tied(const ImuSeries& imu, const std::vector<RawPose>& raw, const CalibrateConfig& config,
                           double accel_scale, std::vector<Candidate>& candidates) {
  const size_t n_tied = count_tied(candidates);
  PositionFits p = position_fits(imu, raw, config, accel_scale, candidates, n_tied);
  std::vector<Candidate>& fitted = p.fitted;
  std::vector<size_t> all(fitted.size());
  for (size_t k = 0; k < all.size(); ++k) all[k] = k;
  std::vector<Reading> screened(fitted.size(), Reading{});
  solve_positions(p, config, all, true, screened);
  const ScreenVerdict v = screen_verdict(screened);
  const size_t winner = v.winner;
  bool decided = v.decided;
  std::vector<Reading> full(fitted.size(), Reading{});
  if (decided) {
    solve_positions(p, config, {winner}, false, full);
    decided = significance(full[winner]) > kClearlyBetter * v.others;
  }
  if (decided) {
    for (size_t k = 0; k < fitted.size(); ++k) {
      if (k == winner) {
        keep_position_fit(full[k], fitted[k].reading);
        continue;
      }
      keep_position_fit(screened[k], fitted[k].reading);
      fitted[k].reading.position_note = "screened over the first " + fmt::format("{:g}", kPositionScreenSpan_s) + " s" +
                                        (screened[k].position_note.empty() ? "" : ": " + screened[k].position_note);
    }
    std::rotate(fitted.begin(), fitted.begin() + static_cast<std::ptrdiff_t>(winner),
                fitted.begin() + static_cast<std::ptrdiff_t>(winner) + 1);
  } else {
    solve_positions(p, config, all, false, full);
    for (size_t k = 0; k < fitted.size(); ++k) keep_position_fit(full[k], fitted[k].reading);
  }
  std::stable_sort(fitted.begin() + (decided ? 1 : 0), fitted.end(), [](const Candidate& a, const Candidate& b) {
    return a.reading.scale_significance.value_or(-HUGE_VAL) > b.reading.scale_significance.value_or(-HUGE_VAL);
  });
  candidates.erase(candidates.begin(), candidates.begin() + static_cast<std::ptrdiff_t>(n_tied));
  candidates.insert(candidates.begin(), fitted.begin(), fitted.end());
}

// With the scale fixed (a metric trajectory), the best reading's free-scale solve says whether the
// positions are metres. Metric trajectories fit 1 within 3 % (measured: EuRoC MH_01 ground truth
// 0.1 %, the bundled OpenVINS sample, TUM-VI room1 mocap), hence the band 1/1.2 .. 1.2; SfM and
// monocular SLAM fit anything (phone D1's SfM: 0.025). A scale with scale / sigma below 10 is not
// determined well enough to judge (correct readings of the shared recordings: 22-748). A scale
// within 5 % of 0.001 or 0.01 is named as millimetres or centimetres, with a question mark: an
// unscaled trajectory can land there too. The fix is --scale free (or metres in the file).
void scale_units(ReadingReport& report) {
  Reading& best = report.ranked.front();
  if (!best.scale || !best.scale_significance || *best.scale_significance < kDeterminedScaleSignificance) return;
  const double s = *best.scale;
  if (s > 1 / 1.2 && s < 1.2) return;
  const std::string what = "positions not in metres" + position_unit_guess(s);
  report.scale_advice = "the positions fit the accelerometer with scale " + fmt::format("{:.4g}", s) +
                        " (metric = scale x trajectory units): " + what +
                        "; give scale: free (--scale free), or convert the positions to metres";
  report.notes.push_back("scale: " + report.scale_advice);
  best.what += (best.what.empty() ? "" : "; ") + what + ", scale " + fmt::format("{:.4g}", s);
  best.config_lines.push_back("scale: free");
  best.flags.push_back("--scale free");
  best.as_configured = false;
  report.configured_is_best = false;
}

}  // namespace

std::string position_unit_guess(double s) {
  if (std::abs(s / 1e-3 - 1) < 0.05) return " (millimetres?)";
  if (std::abs(s / 1e-2 - 1) < 0.05) return " (centimetres?)";
  return "";
}

std::string free_scale_unit_note(double s, std::optional<double> sigma) {
  if (!sigma || !(*sigma > 0) || s / *sigma < kDeterminedScaleSignificance) return "";
  const std::string unit = position_unit_guess(s);
  if (unit.empty()) return "";
  return "the free scale is " + fmt::format("{:.4g}", s) +
         " (metric = scale x trajectory units): positions not in metres" + unit +
         "; the result is metric as it is, or convert the positions to metres and keep scale: fixed "
         "(the default), which determines the rest better";
}

ReadingReport rank_readings(const ImuSeries& imu, const Trajectory& trajectory, const CalibrateConfig& config,
                            bool fit_positions) {
  log::progress(
      "readings: ranking the quaternion's order and direction, the gyro/accel columns and the units by "
      "the rotation fit");
  const std::vector<RawPose> raw = raw_fields(trajectory.poses, config.trajectory_format);
  std::vector<Candidate> candidates;
  add_pose_candidates(imu, raw, config, candidates);
  add_imu_candidates(imu, trajectory, raw, config, candidates);
  judge_all(candidates, config);
  ReadingReport report;
  rank_by_fit<Candidate>(candidates, [](const Candidate& c) -> const Reading& { return c.reading; });
  const bool swapped = !candidates.empty() && candidates.front().reading.rotation_agrees &&
                       candidates.front().imu == ImuReading::swapped;
  const AccelUnits accel =
      accelerometer_units(swapped ? imu_for(imu.samples, ImuReading::swapped) : imu.samples, config, report);
  if (fit_positions && !candidates.empty() && candidates.front().reading.rotation_agrees) {
    log::progress("readings: step-2 fits of the position's meanings under the best rotation reading");
    fit_positions_of_tied(imu, raw, config, accel.scale, candidates);
  }
  for (Candidate& c : candidates) report.ranked.push_back(std::move(c.reading));
  report.configured_is_best = report.ranked.empty() || report.ranked.front().as_configured;
  if (!config.solver.free_scale && !report.ranked.empty()) scale_units(report);
  if (!accel.line.empty() && !report.ranked.empty()) {  // the accelerometer's units go with any reading
    Reading& best = report.ranked.front();
    best.what +=
        std::string(best.what.empty() ? "" : "; ") + "accelerometer in " + (accel.line.back() == 'g' ? "g" : "m/s^2");
    best.config_lines.push_back(accel.line);
    best.flags.push_back(accel.flag);
    best.as_configured = false;
    report.configured_is_best = false;
  }
  return report;
}

std::optional<Reading> better_equivalent_reading(const ImuSeries& imu, const Trajectory& trajectory,
                                                 const CalibrateConfig& config) {
  const TrajectoryFormat& f = config.trajectory_format;
  if (trajectory.poses.size() < 10) return std::nullopt;
  const std::vector<RawPose> raw = raw_fields(trajectory.poses, f);
  const PoseRotation other_rotation =
      f.rotation == PoseRotation::R_world_cam ? PoseRotation::R_cam_world : PoseRotation::R_world_cam;
  const PosePosition other_position =
      f.position == PosePosition::p_world_cam ? PosePosition::p_cam_world : PosePosition::p_world_cam;
  const QuaternionOrder other_order =
      reads_x_first(f) ? QuaternionOrder::w_first_read_x_first : QuaternionOrder::x_first_read_w_first;
  const PoseReading given{QuaternionOrder::as_read, f.rotation, f.position};
  log::progress("readings: step-2 fits of the column map's equivalent readings of the poses");
  Reading as_given;
  describe(given, config, true, as_given);
  position_fit(imu.samples, poses_for(raw, given), config, as_given);
  std::optional<Reading> best;
  for (const PoseReading& alt : {PoseReading{other_order, other_rotation, f.position},
                                 PoseReading{QuaternionOrder::as_read, f.rotation, other_position}}) {
    Reading r;
    describe(alt, config, true, r);
    position_fit(imu.samples, poses_for(raw, alt), config, r);
    if (!r.scale_significance) continue;
    const double floor = kClearlyBetter * as_given.scale_significance.value_or(0);
    if (*r.scale_significance > floor && (!best || *r.scale_significance > *best->scale_significance)) best = r;
  }
  if (best) {
    best->rotation_agrees = true;
    best->position_note = "as given: scale / sigma " + fmt::format("{:.3g}", as_given.scale_significance.value_or(0));
  }
  return best;
}

std::string accelerometer_unit_advice(const std::vector<ImuSample>& imu, const CalibrateConfig& config) {
  ReadingReport r;
  const AccelUnits u = accelerometer_units(imu, config, r);
  if (u.line.empty()) return "";
  std::vector<double> norms;
  for (const ImuSample& s : imu) norms.push_back(s.accel_mps2.norm());
  return "the median |accel| is " + fmt::format("{:.4g}", median(norms)) + " m/s^2 as read (gravity " +
         fmt::format("{:.4g}", config.solver.gravity_norm_mps2) + "): set " + u.line + " (" + u.flag + ")";
}

std::string scale_unit_advice(const ImuSeries& imu, const Trajectory& trajectory, const CalibrateConfig& config) {
  if (config.solver.free_scale || trajectory.poses.size() < 10 || imu.samples.size() < 10) return "";
  ReadingReport rep;
  rep.ranked.emplace_back();
  position_fit(imu.samples, trajectory.poses, config, rep.ranked.front());
  scale_units(rep);
  return rep.scale_advice;
}

std::string reading_advice(const ReadingReport& report) {
  if (report.ranked.empty() || !report.ranked.front().rotation_agrees)
    return "no other reading of the quaternion order and direction, the gyro/accel columns, the gyro units or the time "
           "units fits: the files may not belong together (an IMU from another recording?), or the time offset is "
           "outside the search window (when time_offset.search_window_s restricts it)";
  const Reading& best = report.ranked.front();
  if (best.as_configured) return "";
  auto one = [](const Reading& r) {
    std::string s = r.what + " (read so, the gyro and camera rotations differ by " +
                    fmt::format("{:.2g}", 100 * r.rotation_residual_ratio) + " % of the rotation): set ";
    for (size_t i = 0; i < r.config_lines.size(); ++i) {
      std::string line = r.config_lines[i];  // a line may hold two keys, one a line
      for (size_t nl; (nl = line.find('\n')) != std::string::npos;) line.replace(nl, 1, "; ");
      s += (i ? "; " : "") + line;
    }
    if (!r.flags.empty()) {
      s += " (or pass";
      for (const std::string& fl : r.flags) s += " " + fl;
      s += ")";
    }
    return s;
  };
  std::string s = "your files look like: " + one(best);
  // Without a position fit, readings the rotation test cannot separate are all named.
  if (!best.position_rms_m)
    for (size_t k = 1; k < report.ranked.size(); ++k) {
      const Reading& r = report.ranked[k];
      if (r.as_configured || !r.rotation_agrees || r.rotation_residual_ratio > kTieRatio * best.rotation_residual_ratio)
        continue;
      s += "; or like: " + one(r);
    }
  return s + ". `camimu inspect` ranks every reading, with the step-2 fit where the rotations cannot tell";
}

}  // namespace camimu
