#include "camimu/report/calibration_yaml.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <map>
#include <charconv>
#include <cmath>

#include "camimu/core/units.hpp"
#include "camimu/core/version.hpp"

namespace camimu {
namespace {

constexpr const char* kConventions =
    "# camimu calibration result\n"
    "# Conventions:\n"
    "#   T_a_b maps coordinates in frame b into frame a: p_a = T_a_b * p_b.\n"
    "#   T_imu_cam is the camera pose in the IMU frame (Kalibr's T_cam_imu is its inverse).\n"
    "#   Quaternions are Hamilton; q_imu_cam_xyzw lists x, y, z, w.\n"
    "#   p_imu_cam_m is the camera origin expressed in the IMU frame, metres.\n"
    "#   time_offset_s: t_imu = t_cam + clock_offset_s + time_offset_s (same sign as Kalibr's\n"
    "#   timeshift_cam_imu, OpenVINS's calib_dt_CAMtoIMU, Basalt's cam_time_offset_ns).\n"
    "#   clock_offset_s is a whole-seconds clock-base shift, 0 when both streams share a clock.\n"
    "#   A clock drift adds clock_drift_ppm * 1e-6 * (t_cam - time_reference_s): time_offset_s holds at\n"
    "#   the camera stamp time_reference_s (the trajectory file's clock); clock_drift_ppm is 0 when held.\n"
    "#   scale: metric = scale * trajectory units. gravity_world_mps2: gravity in the trajectory's\n"
    "#   world frame. Biases: gyro_true = gyro_measured - gyro_bias_radps with an identity gyro_matrix (below).\n"
    "#   sigma: 1-sigma from the solver's information matrix (rotation about the IMU-frame axes of\n"
    "#   the right perturbation R_imu_cam * Exp(d)), inflated by sqrt(variance_factor) when the\n"
    "#   residuals are larger than their assumed noise; null = not determined or not estimated.\n"
    "#   Residual statistics are norms per camera interval: before = at the initial guess.\n"
    "#   imu_intrinsics: accel_measured = accel_matrix * accel_true + accel_bias_mps2, gyro_measured =\n"
    "#   gyro_matrix * gyro_true + gyro_bias_radps; identity where not estimated. accel_matrix is lower\n"
    "#   triangular (its diagonal the per-axis scale, 0.96 reads 4 % low; the IMU frame is the\n"
    "#   accelerometer's: x along its x axis, y in its x-y plane); gyro_matrix is full (scale, axis\n"
    "#   misalignment and the gyro's rotation against that frame). camimu estimates the corrections\n"
    "#   a_true = accel_matrix^-1 (a_measured - accel_bias), w_true = gyro_matrix^-1 (w_measured - gyro_bias).\n";

// time_alignment.rejected_pose_t_s lists at most this many stamps (the count is complete).
constexpr size_t kRejectedPoseStampsListed = 100;

void vec(doc::Builder& e, const Eigen::Vector3d& v) {
  e << YAML::Flow << YAML::BeginSeq << v.x() << v.y() << v.z() << YAML::EndSeq;
}
void opt_vec(doc::Builder& e, const std::optional<Eigen::Vector3d>& v) {
  if (v) vec(e, *v);
  else e << YAML::Null;
}
void opt_num(doc::Builder& e, const std::optional<double>& v) {
  if (v) e << *v;
  else e << YAML::Null;
}
void mat4(doc::Builder& e, const Eigen::Matrix4d& T) {
  e << YAML::BeginSeq;
  for (int r = 0; r < 4; ++r) {
    e << YAML::Flow << YAML::BeginSeq;
    for (int c = 0; c < 4; ++c) e << T(r, c);
    e << YAML::EndSeq;
  }
  e << YAML::EndSeq;
}
void stats(doc::Builder& e, const ResidualStats& s) {
  e << YAML::Flow << YAML::BeginMap << YAML::Key << "count" << YAML::Value << s.count << YAML::Key << "rms"
    << YAML::Value << s.rms << YAML::Key << "mean" << YAML::Value << s.mean << YAML::Key << "median" << YAML::Value
    << s.median << YAML::Key << "p95" << YAML::Value << s.p95 << YAML::Key << "max" << YAML::Value << s.max
    << YAML::EndMap;
}
void summary(doc::Builder& e, const ResidualSummary& s) {
  e << YAML::BeginMap;
  e << YAML::Key << "before" << YAML::Value;
  stats(e, s.before);
  e << YAML::Key << "after" << YAML::Value;
  stats(e, s.after);
  e << YAML::Key << "rms_per_axis_before" << YAML::Value;
  vec(e, s.rms_axis_before);
  e << YAML::Key << "rms_per_axis_after" << YAML::Value;
  vec(e, s.rms_axis_after);
  e << YAML::Key << "outliers" << YAML::Value << s.outliers;
  e << YAML::EndMap;
}
void input(doc::Builder& e, const InputSummary& in, const char* count_key) {
  e << YAML::BeginMap << YAML::Key << "path" << YAML::Value << in.path << YAML::Key << "format" << YAML::Value
    << in.format << YAML::Key << count_key << YAML::Value << in.count << YAML::Key << "rate_hz" << YAML::Value
    << in.rate_hz << YAML::Key << "duration_s" << YAML::Value << in.duration_s << YAML::Key << "first_ns" << YAML::Value
    << in.first_ns << YAML::Key << "last_ns" << YAML::Value << in.last_ns << YAML::Key << "sha256" << YAML::Value
    << in.sha256;
  if (!in.pose_rotation.empty())
    e << YAML::Key << "rotation" << YAML::Value << in.pose_rotation << YAML::Key << "position" << YAML::Value
      << in.pose_position << YAML::Comment("what the file's columns meant; converted to T_world_cam");
  if (!in.pose_frame.empty() && in.pose_frame != "camera")  // absent: a camera's poses
    e << YAML::Key << "frame" << YAML::Value << in.pose_frame << YAML::Comment("what the poses are of");
  if (!in.topic.topic.empty()) {
    const TopicSource& t = in.topic;
    e << YAML::Key << "topic" << YAML::Value << YAML::BeginMap << YAML::Key << "name" << YAML::Value << t.topic
      << YAML::Key << "type" << YAML::Value << t.type << YAML::Key << "messages" << YAML::Value << t.messages
      << YAML::Key << "stamp" << YAML::Value << t.stamp
      << YAML::Comment(t.stamp == "header" ? "the messages' header.stamp" : "the recorder's receive time") << YAML::Key
      << "frame_id" << YAML::Value << t.frame_id;
    if (!t.child_frame_id.empty())
      e << YAML::Key << "child_frame_id" << YAML::Value << t.child_frame_id
        << YAML::Comment("poses are T_frame_id_child_frame_id");
    e << YAML::EndMap;
  }
  if (!in.streams.empty()) {
    e << YAML::Key << "streams" << YAML::Value << YAML::BeginSeq;
    for (const StreamStats& st : in.streams) {
      e << YAML::BeginMap << YAML::Key << "name" << YAML::Value << st.name << YAML::Key << "path" << YAML::Value
        << st.path << YAML::Key << "samples" << YAML::Value << st.count << YAML::Key << "rate_hz" << YAML::Value
        << st.rate_hz << YAML::Key << "median_step_s" << YAML::Value << st.median_step_s << YAML::Key << "jitter_s"
        << YAML::Value << st.jitter_s << YAML::Comment("1.4826 x median |step - median step|") << YAML::Key
        << "longest_step_s" << YAML::Value << st.longest_step_s << YAML::Key << "gaps" << YAML::Value << st.gaps;
      if (st.name == "gyro") e << YAML::Key << "dropped_no_accel" << YAML::Value << st.dropped;
      if (!st.sha256.empty()) e << YAML::Key << "sha256" << YAML::Value << st.sha256;
      e << YAML::EndMap;
    }
    e << YAML::EndSeq;
  }
  e << YAML::EndMap;
}

}  // namespace

std::string frame_note(const CalibrationResult& r) {
  const std::string f = result_frame(r);
  if (f == "cam") return "";
  const std::string what = f == "body" ? "the IMU's body (mocap of it, an INS)" : "a mocap marker body";
  return "# trajectory.frame: " + f + ": the poses are of " + what + ", not of a camera.\n" +
         "# The keys keep the name cam for the frame the poses are of: T_imu_cam is T_imu_" + f +
         "\n# (p_imu = T_imu_" + f + " * p_" + f + "), p_imu_cam_m the " + f +
         " origin in the IMU frame, t_cam the poses'\n# stamps, cam0 the " + f + ".\n";
}

Eigen::Matrix4d T_imu_cam_matrix(const CalibrationResult& r) {
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  T.topLeftCorner<3, 3>() = r.q_imu_cam.normalized().toRotationMatrix();
  if (r.p_imu_cam_m) T.topRightCorner<3, 1>() = *r.p_imu_cam_m;
  return T;
}

namespace {

// The estimate and its conventions: T_imu_cam both ways, the offsets, biases, gravity, scale.
void emit_estimate(doc::Builder& e, const CalibrationResult& r) {
  const Eigen::Matrix4d T = T_imu_cam_matrix(r);
  Eigen::Matrix4d T_inv = Eigen::Matrix4d::Identity();
  T_inv.topLeftCorner<3, 3>() = T.topLeftCorner<3, 3>().transpose();
  T_inv.topRightCorner<3, 1>() = -T.topLeftCorner<3, 3>().transpose() * T.topRightCorner<3, 1>();
  const Eigen::Quaterniond q = r.q_imu_cam.normalized();

  e << YAML::Key << "T_imu_cam" << YAML::Value << YAML::Comment("p_imu = T_imu_cam * p_cam");
  mat4(e, T);
  e << YAML::Key << "T_cam_imu" << YAML::Value << YAML::Comment("inverse of T_imu_cam");
  mat4(e, T_inv);
  e << YAML::Key << "q_imu_cam_xyzw" << YAML::Value << YAML::Flow << YAML::BeginSeq << q.x() << q.y() << q.z() << q.w()
    << YAML::EndSeq;
  e << YAML::Key << "p_imu_cam_m" << YAML::Value;
  opt_vec(e, r.p_imu_cam_m);
  e << YAML::Key << "time_offset_s" << YAML::Value << r.time_offset_s << YAML::Comment("t_imu = t_cam + time_offset_s");
  e << YAML::Key << "clock_offset_s" << YAML::Value << r.clock_offset_s;
  e << YAML::Key << "clock_drift_ppm" << YAML::Value << r.clock_drift_ppm
    << YAML::Comment(
           "t_imu = t_cam + clock_offset_s + time_offset_s + clock_drift_ppm 1e-6 (t_cam - time_reference_s)");
  e << YAML::Key << "time_reference_s" << YAML::Value << r.time_reference_s
    << YAML::Comment("camera stamp at which time_offset_s holds");
  e << YAML::Key << "gyro_bias_radps" << YAML::Value;
  vec(e, r.gyro_bias_radps);
  e << YAML::Key << "accel_bias_mps2" << YAML::Value;
  opt_vec(e, r.accel_bias_mps2);
  e << YAML::Key << "gravity_world_mps2" << YAML::Value;
  opt_vec(e, r.gravity_world_mps2);
  e << YAML::Key << "scale" << YAML::Value << r.scale;
  e << YAML::Key << "scale_mode" << YAML::Value << scale_mode_name(r.scale_mode);
}

// The sigma of M = T^-1 per entry from independent sigmas S_T of T's entries, to first order:
// dM = -M dT M, so sigma(M_ij)^2 = sum_kl (M_ik M_lj S_T,kl)^2 (diagonal T: sigma(t) / t^2).
Eigen::Matrix3d inverse_matrix_sigma(const Eigen::Matrix3d& M, const Eigen::Matrix3d& S_T) {
  Eigen::Matrix3d out = Eigen::Matrix3d::Zero();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      double v = 0;
      for (int k = 0; k < 3; ++k)
        for (int l = 0; l < 3; ++l) v += std::pow(M(i, k) * M(l, j) * S_T(k, l), 2);
      out(i, j) = std::sqrt(v);
    }
  return out;
}

// IMU intrinsics (result.hpp ImuIntrinsics): the matrices of measured = M true + bias, with sigmas.
void emit_imu_intrinsics(doc::Builder& e, const CalibrationResult& r) {
  const ImuIntrinsics& in = r.imu_intrinsics;
  const Eigen::Matrix3d M = in.accel_matrix(), M_g = in.gyro_matrix();
  auto mat3 = [&](const Eigen::Matrix3d& A) {
    e << YAML::Flow << YAML::BeginSeq;
    for (int i = 0; i < 3; ++i) {
      e << YAML::Flow << YAML::BeginSeq;
      for (int j = 0; j < 3; ++j) e << A(i, j);
      e << YAML::EndSeq;
    }
    e << YAML::EndSeq;
  };
  e << YAML::Key << "imu_intrinsics" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "mode" << YAML::Value << in.mode;
  e << YAML::Key << "model" << YAML::Value << in.model;
  e << YAML::Key << "accel_matrix" << YAML::Value << YAML::Comment("accel_measured = accel_matrix * accel_true + bias");
  mat3(M);
  e << YAML::Key << "accel_matrix_sigma" << YAML::Value;
  const bool any_m =
      in.accel_misalignment_estimated[0] || in.accel_misalignment_estimated[1] || in.accel_misalignment_estimated[2];
  if (in.accel_scale_correction_sigma && (!any_m || in.accel_misalignment_sigma)) {
    // 0 on the entries held at identity.
    Eigen::Matrix3d S_T = Eigen::Matrix3d::Zero();
    S_T.diagonal() = *in.accel_scale_correction_sigma;
    if (in.accel_misalignment_sigma) {
      S_T(1, 0) = (*in.accel_misalignment_sigma)(0);
      S_T(2, 0) = (*in.accel_misalignment_sigma)(1);
      S_T(2, 1) = (*in.accel_misalignment_sigma)(2);
    }
    mat3(inverse_matrix_sigma(M, S_T));
  } else {
    e << YAML::Null;
  }
  e << YAML::Key << "accel_axes_estimated" << YAML::Value << YAML::Comment("per IMU axis: estimated or held at 1")
    << YAML::Flow << YAML::BeginSeq;
  const char* axes[] = {"x", "y", "z"};
  for (size_t k = 0; k < 3; ++k) e << (in.accel_scale_estimated[k] ? axes[k] : "held");
  e << YAML::EndSeq;
  if (in.any_gyro()) {
    e << YAML::Key << "gyro_matrix" << YAML::Value << YAML::Comment("gyro_measured = gyro_matrix * gyro_true + bias");
    mat3(M_g);
    e << YAML::Key << "gyro_matrix_sigma" << YAML::Value;
    if (in.gyro_correction_sigma) mat3(inverse_matrix_sigma(M_g, *in.gyro_correction_sigma));
    else e << YAML::Null;
    e << YAML::Key << "gyro_entries_estimated" << YAML::Value
      << YAML::Comment("row-major: the entry's name (row, column axes) or held") << YAML::Flow << YAML::BeginSeq;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        e << (in.gyro_matrix_estimated[static_cast<size_t>(3 * j + i)] ? std::string() + "xyz"[i] + "xyz"[j]
                                                                       : std::string("held"));
    e << YAML::EndSeq;
  } else {
    e << YAML::Key << "gyro_matrix" << YAML::Value << YAML::Comment("not estimated: identity");
    mat3(Eigen::Matrix3d::Identity());
    e << YAML::Key << "gyro_matrix_sigma" << YAML::Value << YAML::Null;
  }
  // A held scale's cost per estimate (analysis/sigma_widening.hpp), when there is one.
  auto sensitivity = [&](const char* key, const char* comment, const std::map<std::string, double>& w) {
    if (w.empty()) return;
    e << YAML::Key << key << YAML::Value << YAML::Comment(comment) << YAML::Flow << YAML::BeginMap;
    for (const auto& [name, v] : w) e << YAML::Key << name << YAML::Value << v;
    e << YAML::EndMap;
  };
  sensitivity("held_scale_sensitivity",
              "the accelerometer scale held at 1, or its axes held to one factor: what that may cost each estimate (tangent units), joined to sigma",
              in.held_scale_sensitivity);
  sensitivity("gyro_scale_held_sensitivity",
              "the gyro's scale held at 1: what its error may cost each estimate (tangent units), joined to sigma",
              in.gyro_scale_held_sensitivity);
  if (in.accel_bias_prior_sigma_mps2 > 0)
    e << YAML::Key << "accel_bias_prior_sigma_mps2" << YAML::Value << in.accel_bias_prior_sigma_mps2
      << YAML::Comment("b_a ~ N(0, sigma^2) per axis while the scale is estimated");
  if (!in.note.empty()) e << YAML::Key << "note" << YAML::Value << in.note;
  e << YAML::EndMap;
}

// 1-sigma of every estimate (null where not determined) and the correlation times behind them.
void emit_sigma(doc::Builder& e, const CalibrationResult& r) {
  e << YAML::Key << "sigma" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "rotation_deg" << YAML::Value;
  opt_vec(e, r.sigma.rotation_deg);
  e << YAML::Key << "translation_m" << YAML::Value;
  opt_vec(e, r.sigma.translation_m);
  e << YAML::Key << "time_offset_s" << YAML::Value;
  opt_num(e, r.sigma.time_offset_s);
  e << YAML::Key << "clock_drift_ppm" << YAML::Value;
  opt_num(e, r.sigma.clock_drift_ppm);
  e << YAML::Key << "gyro_bias_radps" << YAML::Value;
  opt_vec(e, r.sigma.gyro_bias_radps);
  e << YAML::Key << "accel_bias_mps2" << YAML::Value;
  opt_vec(e, r.sigma.accel_bias_mps2);
  e << YAML::Key << "scale" << YAML::Value;
  opt_num(e, r.sigma.scale);
  e << YAML::Key << "gravity_direction_deg" << YAML::Value;
  opt_num(e, r.sigma.gravity_direction_deg);
  e << YAML::Key << "variance_factor" << YAML::Value << r.sigma.variance_factor;
  if (!r.sigma.correlation_time.empty()) {
    e << YAML::Key << "correlation_time" << YAML::Value
      << YAML::Comment("per parameter: the score's integrated autocorrelation time; each sigma includes sqrt(it)");
    e << YAML::Flow << YAML::BeginMap;
    for (const auto& [name, tau] : r.sigma.correlation_time) e << YAML::Key << name << YAML::Value << tau;
    e << YAML::EndMap;
  }
  e << YAML::EndMap;
}

// Residual statistics before and after the solve.
void emit_residuals(doc::Builder& e, const CalibrationResult& r) {
  e << YAML::Key << "residuals" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "rotation_deg" << YAML::Value;
  summary(e, r.rotation_residuals);
  if (r.position_residuals) {
    e << YAML::Key << "translation_m" << YAML::Value;
    summary(e, *r.position_residuals);
  }
  if (r.velocity_residuals) {
    e << YAML::Key << "velocity_mps" << YAML::Value;
    summary(e, *r.velocity_residuals);
  }
  e << YAML::EndMap;
  if (r.gravity_norm_linear_init_mps2)
    e << YAML::Key << "gravity_norm_linear_init_mps2" << YAML::Value << *r.gravity_norm_linear_init_mps2;
}

// Per-parameter verdicts, weakest directions, excitation, advice, held-prior dependence.
void emit_observability(doc::Builder& e, const CalibrationResult& r) {
  const ObservabilityReport& o = r.observability;
  e << YAML::Key << "observability" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "analysed" << YAML::Value << o.analysed;
  e << YAML::Key << "thresholds" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key << "weak_below"
    << YAML::Value << o.thresholds_weak << YAML::Key << "unobservable_below" << YAML::Value << o.thresholds_unobservable
    << YAML::Key << "single_axis_snr_below" << YAML::Value << o.thresholds_single_axis_snr << YAML::EndMap;
  e << YAML::Key << "parameters" << YAML::Value << YAML::BeginMap;
  for (const auto& p : o.parameters) {
    e << YAML::Key << p.name << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key << "verdict" << YAML::Value
      << verdict_name(p.verdict) << YAML::Key << "score" << YAML::Value << p.score;
    if (!p.note.empty()) e << YAML::Key << "note" << YAML::Value << p.note;
    e << YAML::EndMap;
  }
  e << YAML::EndMap;
  e << YAML::Key << "weakest_directions" << YAML::Value << YAML::BeginSeq;
  for (const auto& w : o.weakest_directions)
    e << YAML::Flow << YAML::BeginMap << YAML::Key << "relative_eigenvalue" << YAML::Value << w.relative_eigenvalue
      << YAML::Key << "direction" << YAML::Value << w.description << YAML::EndMap;
  e << YAML::EndSeq;
  e << YAML::Key << "rotation_excitation_deg" << YAML::Value;
  vec(e, o.rotation_excitation_deg);
  e << YAML::Key << "angular_rate_rms_radps" << YAML::Value;
  vec(e, o.angular_rate_rms_radps);
  e << YAML::Key << "angular_accel_rms_radps2" << YAML::Value;
  vec(e, o.angular_accel_rms_radps2);
  e << YAML::Key << "time_offset_excitation_snr" << YAML::Value << o.time_offset_excitation_snr;
  if (o.single_axis_analysed) {
    e << YAML::Key << "rotation_axis_imu" << YAML::Value;
    vec(e, o.rotation_axis_imu);
    e << YAML::Key << "off_axis_rate_snr" << YAML::Value << o.off_axis_rate_snr;
    if (o.cross_axis_accel_snr) e << YAML::Key << "cross_axis_accel_snr" << YAML::Value << *o.cross_axis_accel_snr;
  }
  e << YAML::Key << "advice" << YAML::Value << YAML::BeginSeq;
  for (const auto& a : o.advice) e << a;
  e << YAML::EndSeq;
  // Only after a held solve (degenerate motion): what the estimates owe to the held priors.
  if (!o.held_prior_dependence.empty()) {
    e << YAML::Key << "held_prior_dependence" << YAML::Value << YAML::BeginSeq;
    for (const auto& d : o.held_prior_dependence)
      e << YAML::Flow << YAML::BeginMap << YAML::Key << "parameter" << YAML::Value << d.parameter << YAML::Key << "held"
        << YAML::Value << d.held << YAML::Key << "parameter_unit" << YAML::Value << d.parameter_unit << YAML::Key
        << "held_unit" << YAML::Value << d.held_unit << YAML::Key << "held_prior_sigma" << YAML::Value
        << d.held_prior_sigma << YAML::Key << "per_held_unit" << YAML::Value << d.per_held_unit << YAML::Key
        << "shift_per_prior_sigma" << YAML::Value << d.shift_per_prior_sigma << YAML::EndMap;
    e << YAML::EndSeq;
  }
  e << YAML::EndMap;
}

// Coarse alignment, pose noise and glitches, the offset scan.
void emit_time_alignment(doc::Builder& e, const CalibrationResult& r) {
  const auto& a = r.alignment;
  e << YAML::Key << "time_alignment" << YAML::Value << YAML::BeginMap << YAML::Key << "coarse_time_offset_s"
    << YAML::Value << a.coarse_time_offset_s << YAML::Key << "peak_correlation" << YAML::Value << a.peak_correlation
    << YAML::Key << "second_peak_correlation" << YAML::Value << a.second_peak_correlation << YAML::Key << "weak_peak"
    << YAML::Value << a.weak_peak << YAML::Key << "search" << YAML::Value << a.search
    << YAML::Comment(
           "whole_overlap: every shift leaving a third of the shorter stream in common; window: +-search_window_s")
    << YAML::Key << "search_window_s" << YAML::Value << a.search_window_s
    << YAML::Comment("+- around the stamps' alignment (plus clock_offset_s) of the local passes");
  if (std::isfinite(a.searched_range_s[0]))
    e << YAML::Key << "searched_range_s" << YAML::Value << YAML::Flow << YAML::BeginSeq << a.searched_range_s[0]
      << a.searched_range_s[1] << YAML::EndSeq
      << YAML::Comment("total shifts t_imu - t_cam of the whole-overlap search");
  if (!a.candidates.empty()) {
    e << YAML::Key << "candidates" << YAML::Comment("distinct whole-overlap peaks; the rotation misfit settles them")
      << YAML::Value << YAML::BeginSeq;
    for (const auto& c : a.candidates) {
      e << YAML::Flow << YAML::BeginMap << YAML::Key << "total_offset_s" << YAML::Value << c.total_offset_s << YAML::Key
        << "correlation" << YAML::Value << c.correlation << YAML::Key << "rotation_misfit";
      if (std::isfinite(c.rotation_misfit)) e << YAML::Value << c.rotation_misfit;
      else e << YAML::Value << YAML::Null;
      e << YAML::Key << "chosen" << YAML::Value << c.chosen << YAML::EndMap;
    }
    e << YAML::EndSeq;
  }
  e << YAML::Key << "peak_half_width_s" << YAML::Value << a.peak_half_width_s
    << YAML::Comment("of the coarse correlation peak; the offset scan covers at least this");
  e << YAML::Key << "drift" << YAML::Value << YAML::BeginMap << YAML::Key << "mode" << YAML::Value
    << drift_mode_name(a.drift_mode) << YAML::Key << "estimate_ppm" << YAML::Value;
  if (std::isfinite(a.drift_estimate_ppm))
    e << a.drift_estimate_ppm << YAML::Key << "sigma_ppm" << YAML::Value << a.drift_sigma_ppm;
  else e << YAML::Null << YAML::Key << "sigma_ppm" << YAML::Value << YAML::Null;
  e << YAML::Key << "applied" << YAML::Value << a.drift_applied
    << YAML::Comment("true: clock_drift_ppm was estimated in step 1 and the joint solve; false: held at 0") << YAML::Key
    << "note" << YAML::Value << a.drift_note << YAML::EndMap;
  e << YAML::Key << "windows"
    << YAML::Comment(
           "time offset over windows along the recording (t_s: middle camera stamp; before any drift correction)")
    << YAML::Value << YAML::BeginSeq;
  for (const auto& w : a.windows)
    e << YAML::Flow << YAML::BeginMap << YAML::Key << "t_s" << YAML::Value << w.t_s << YAML::Key << "offset_s"
      << YAML::Value << w.offset_s << YAML::Key << "sigma_s" << YAML::Value << w.sigma_s << YAML::EndMap;
  e << YAML::EndSeq;
  e << YAML::Key << "pose_rotation_noise_deg" << YAML::Value << a.pose_rotation_noise_deg
    << YAML::Comment("per axis, from the trajectory's own fourth differences");
  e << YAML::Key << "pose_position_noise" << YAML::Value << a.pose_position_noise
    << YAML::Comment("per axis, trajectory units");
  e << YAML::Key << "rejected_poses" << YAML::Value << a.rejected_poses
    << YAML::Comment("glitch poses left out before the alignment");
  {
    // The first 100 stamps (seconds after the first pose); the count above is complete.
    const size_t n = std::min<size_t>(a.rejected_pose_t_s.size(), kRejectedPoseStampsListed);
    e << YAML::Key << "rejected_pose_t_s";
    if (n < a.rejected_pose_t_s.size())
      e << YAML::Comment("the first " + std::to_string(n) + " of " + std::to_string(a.rejected_pose_t_s.size()) +
                         " (rejected_pose_t_s_listed_of)");
    e << YAML::Value << YAML::Flow << YAML::BeginSeq;
    for (size_t k = 0; k < n; ++k) e << a.rejected_pose_t_s[k];
    e << YAML::EndSeq;
    // [listed, all]: a cut list says so in the keys too (the comment is lost in calibration.json).
    e << YAML::Key << "rejected_pose_t_s_listed_of" << YAML::Value << YAML::Flow << YAML::BeginSeq << n
      << a.rejected_pose_t_s.size() << YAML::EndSeq;
  }
  if (a.scan_half_width_s > 0) {
    e << YAML::Key << "scan_time_offset_s" << YAML::Value << a.scan_time_offset_s
      << YAML::Comment("minimum of the robust step-1 cost over the scan, the local solve's start");
    e << YAML::Key << "scan_half_width_s" << YAML::Value << a.scan_half_width_s;
    e << YAML::Key << "scan_step_s" << YAML::Value << a.scan_step_s;
  }
  e << YAML::EndMap;
}

// Step 2 re-solved at the neighbouring lengths, and the spread it adds to the sigmas.
void emit_length_check(doc::Builder& e, const Step2Info& st) {
  if (st.neighbours.empty()) return;
  e << YAML::Key << "length_check" << YAML::Value
    << YAML::Comment(
           "step 2 again at the neighbouring lengths, rotation and offset held; their spread beyond both sigmas "
           "is in sigma (docs/step2_intervals.md)");
  e << YAML::BeginSeq;
  for (const NeighbourLength& nb : st.neighbours) {
    e << YAML::Flow << YAML::BeginMap << YAML::Key << "interval_s" << YAML::Value << nb.length_s << YAML::Key
      << "p_imu_cam_m" << YAML::Value << YAML::Flow << YAML::BeginSeq << nb.p_imu_cam_m.x() << nb.p_imu_cam_m.y()
      << nb.p_imu_cam_m.z() << YAML::EndSeq << YAML::Key << "sigma_p_m" << YAML::Value << YAML::Flow << YAML::BeginSeq
      << nb.sigma_p_m.x() << nb.sigma_p_m.y() << nb.sigma_p_m.z() << YAML::EndSeq;
    if (nb.sigma_scale > 0)
      e << YAML::Key << "scale" << YAML::Value << nb.scale << YAML::Key << "sigma_scale" << YAML::Value
        << nb.sigma_scale;
    e << YAML::EndMap;
  }
  e << YAML::EndSeq;
  e << YAML::Key << "length_sensitivity_m" << YAML::Value << YAML::Flow << YAML::BeginSeq << st.length_sensitivity_m.x()
    << st.length_sensitivity_m.y() << st.length_sensitivity_m.z() << YAML::EndSeq
    << YAML::Comment("per axis, joined to sigma.translation_m in quadrature");
  if (st.length_sensitivity_scale > 0)
    e << YAML::Key << "length_sensitivity_scale" << YAML::Value << st.length_sensitivity_scale
      << YAML::Comment("joined to sigma.scale in quadrature");
  if (st.rotation_noise.done)
    e << YAML::Key << "rotation_noise_check" << YAML::Value
      << YAML::Comment(
             "step 2 again with the camera orientations turned by +d and -d (d ~ the pose rotation noise): what the "
             "orientation noise's errors in variables move the scale (relative) and lever arm by; joined to their "
             "sigmas in quadrature")
      << YAML::Flow << YAML::BeginMap << YAML::Key << "scale_bias_rel" << YAML::Value
      << st.rotation_noise.scale_bias_rel
      << YAML::Key << "p_bias_m" << YAML::Value << YAML::Flow << YAML::BeginSeq << st.rotation_noise.p_bias_m.x()
      << st.rotation_noise.p_bias_m.y() << st.rotation_noise.p_bias_m.z() << YAML::EndSeq << YAML::EndMap;
}

// Step 2's interval choice and its candidates.
// Step 2's fit against the inputs' own noise (calib/step2_fit.hpp).
void emit_fit(doc::Builder& e, const Step2Fit& f) {
  if (!f.computed) return;
  e << YAML::Key << "fit" << YAML::Value << YAML::BeginMap;
  e << YAML::Comment(
      "translation residuals at the solution against what the inputs' own noise predicts: velocity-free "
      "combinations of consecutive rows (calib/step2_fit.hpp), per axis; ratio above bound: the positions do not "
      "describe the IMU's motion (status failed)");
  e << YAML::Key << "expected_velocity_residual_mps" << YAML::Value << f.expected_velocity_mps;
  e << YAML::Key << "measured_velocity_residual_mps" << YAML::Value << f.measured_velocity_mps;
  e << YAML::Key << "expected_position_residual_m" << YAML::Value << f.expected_position_m;
  e << YAML::Key << "measured_position_residual_m" << YAML::Value << f.measured_position_m;
  e << YAML::Key << "ratio" << YAML::Value << f.ratio;
  e << YAML::Key << "ratio_sigma" << YAML::Value << f.ratio_sigma
    << YAML::Comment("over the effective rows (rows / correlation time)");
  e << YAML::Key << "bound" << YAML::Value << f.bound;
  e << YAML::Key << "within_bound" << YAML::Value << f.within();
  e << YAML::Key << "rows" << YAML::Value << f.rows;
  e << YAML::Key << "rows_per_composite" << YAML::Value << f.span
    << YAML::Comment("the time scale judged: 1 = step 2's rows, else composites of the balanced length");
  e << YAML::Key << "correlation_time" << YAML::Value << f.correlation_time;
  if (f.scale_fit_sigma > 0) {
    e << YAML::Key << "scale_asked" << YAML::Value << f.scale_fit
      << YAML::Comment("the scale the velocity-free values ask for, with no solve");
    e << YAML::Key << "scale_asked_sigma" << YAML::Value << f.scale_fit_sigma;
    e << YAML::Key << "scale_misfit" << YAML::Value << f.scale_misfit
      << YAML::Comment("fixed scale beyond 3 sigma and a factor 2 of it: positions not in the unit read");
  }
  e << YAML::Key << "noise_sources" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "accel_noise_density_mps2_sqrthz" << YAML::Value << f.accel_noise_density_mps2_sqrthz;
  e << YAML::Key << "accel_noise_source" << YAML::Value << f.accel_noise_source;
  e << YAML::Key << "position_noise_m" << YAML::Value << f.position_noise_m;
  e << YAML::Key << "position_noise_source" << YAML::Value << f.position_noise_source;
  e << YAML::Key << "rotation_noise_deg" << YAML::Value << f.rotation_noise_rad * kRadToDeg
    << YAML::Comment("per axis: the smaller of fourth differences and step 1's residuals");
  e << YAML::EndMap;
  e << YAML::EndMap;
}

void emit_step2(doc::Builder& e, const CalibrationResult& r) {
  if (r.step2.poses_per_interval > 0) {
    const auto& st = r.step2;
    e << YAML::Key << "step2" << YAML::Value << YAML::BeginMap;
    e << YAML::Comment(
        "translation rows over intervals of this length, overlapping, on up to 4 interleaved pose chains "
        "(docs/step2_intervals.md)");
    e << YAML::Key << "interval_s" << YAML::Value << st.interval_s;
    e << YAML::Key << "poses_per_interval" << YAML::Value << st.poses_per_interval;
    e << YAML::Key << "chosen_by" << YAML::Value << (st.configured ? "solver.step2_interval_s" : "data");
    e << YAML::Key << "linear_init_window_s" << YAML::Value << st.linear_init_window_s;
    e << YAML::Key << "linear_init_gravity_norm_fixed" << YAML::Value << st.linear_init_gravity_norm_fixed
      << YAML::Comment("true: no free linear solution was plausible; solved with |g| fixed");
    e << YAML::Key << "pose_position_noise" << YAML::Value << st.pose_position_noise
      << YAML::Comment("white, per axis, trajectory units (fourth differences)");
    if (st.pose_position_noise_attenuation > 0)
      e << YAML::Key << "pose_position_noise_attenuation" << YAML::Value << st.pose_position_noise_attenuation
        << YAML::Comment(
               "per axis, trajectory units: what the free scale's attenuation over the row lengths shows (correlated "
               "noise); behind the scale's bias estimates where larger than the white value");
    e << YAML::Key << "pose_rotation_noise_deg" << YAML::Value << st.pose_rotation_noise_deg
      << YAML::Comment("white, per axis: the smaller of fourth differences and step 1's residuals");
    if (!st.candidates.empty()) {
      e << YAML::Key << "candidates" << YAML::Value
        << YAML::Comment(
               "row_noise: the three-frame rows' own robust scatter at each length (any noise, correlated or not); the "
               "predicted sigmas follow from it");
      e << YAML::BeginSeq;
      for (const auto& c : st.candidates)
        e << YAML::Flow << YAML::BeginMap << YAML::Key << "interval_s" << YAML::Value << c.length_s << YAML::Key
          << "triplets" << YAML::Value << c.triplets << YAML::Key << "row_noise" << YAML::Value << c.row_sigma
          << YAML::Key << "predicted_sigma_p_m" << YAML::Value << c.sigma_p_m << YAML::Key
          << "predicted_sigma_scale_rel" << YAML::Value << c.sigma_scale_rel << YAML::Key << "bias_p_m" << YAML::Value
          << c.bias_p_m << YAML::Key << "bias_scale_rel" << YAML::Value << c.bias_scale_rel << YAML::EndMap;
      e << YAML::EndSeq;
    }
    e << YAML::Key << "intervals" << YAML::Value << st.intervals;
    emit_length_check(e, st);
    emit_fit(e, st.fit);
    e << YAML::EndMap;
  }
}

// Step 1 alone and the final solve's agreement with it.
void emit_gyro_only(doc::Builder& e, const CalibrationResult& r) {
  if (r.gyro_only.q_imu_cam) {
    const auto& go = r.gyro_only;
    const Eigen::Quaterniond& q = *go.q_imu_cam;
    e << YAML::Key << "gyro_only" << YAML::Value << YAML::BeginMap;
    e << YAML::Comment("step 1 alone (gyro vs camera rotation); the final solve must agree within 3 sigma");
    e << YAML::Key << "q_imu_cam_xyzw" << YAML::Value << YAML::Flow << YAML::BeginSeq << q.x() << q.y() << q.z()
      << q.w() << YAML::EndSeq;
    if (go.rotation_sigma_deg)
      e << YAML::Key << "rotation_sigma_deg" << YAML::Value << YAML::Flow << YAML::BeginSeq
        << go.rotation_sigma_deg->x() << go.rotation_sigma_deg->y() << go.rotation_sigma_deg->z() << YAML::EndSeq;
    if (go.time_offset_s) e << YAML::Key << "time_offset_s" << YAML::Value << *go.time_offset_s;
    if (go.time_offset_sigma_s) e << YAML::Key << "time_offset_sigma_s" << YAML::Value << *go.time_offset_sigma_s;
    e << YAML::Key << "rotation_change_deg" << YAML::Value << go.rotation_change_deg
      << YAML::Comment("final vs gyro-only");
    e << YAML::Key << "rotation_chi2" << YAML::Value << go.rotation_chi2
      << YAML::Comment("3 dof; conflict above 14.16");
    e << YAML::Key << "time_offset_z" << YAML::Value << go.time_offset_z << YAML::Comment("conflict above 3 in size");
    e << YAML::Key << "consistent" << YAML::Value << go.consistent;
    e << YAML::EndMap;
  }
}

// The acceptance test (docs/acceptance.md).
void emit_rotation_agreement(doc::Builder& e, const CalibrationResult& r) {
  const auto& ac = r.acceptance;
  e << YAML::Key << "rotation_agreement" << YAML::Value << YAML::BeginMap;
  e << YAML::Comment("gyro vs camera rotation over windows where motion dominates the pose noise (docs/acceptance.md)");
  e << YAML::Key << "agree" << YAML::Value << ac.agree;
  e << YAML::Key << "window_intervals" << YAML::Value << ac.window_intervals;
  e << YAML::Key << "window_s" << YAML::Value << ac.window_s;
  e << YAML::Key << "windows" << YAML::Value << ac.windows;
  e << YAML::Key << "median_rotation_deg" << YAML::Value << ac.median_rotation_deg;
  e << YAML::Key << "median_residual_deg" << YAML::Value << ac.median_residual_deg;
  e << YAML::Key << "noise_floor_deg" << YAML::Value << ac.noise_floor_deg;
  e << YAML::Key << "excess_ratio" << YAML::Value << ac.excess_ratio
    << YAML::Comment("(residual - noise floor) / rotation; fails above limit");
  e << YAML::Key << "limit" << YAML::Value << ac.limit;
  e << YAML::Key << "norm_ratio" << YAML::Value << ac.norm_ratio
    << YAML::Comment("|gyro rotation| / |camera rotation|");
  if (!ac.diagnosis.empty()) e << YAML::Key << "diagnosis" << YAML::Value << ac.diagnosis;
  e << YAML::EndMap;
}

// Iterations, convergence, timings, interval counts.
void emit_solver(doc::Builder& e, const CalibrationResult& r) {
  const auto& s = r.solver;
  e << YAML::Key << "solver" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "iterations" << YAML::Value << s.iterations;
  e << YAML::Key << "relinearisations" << YAML::Value << s.relinearisations;
  e << YAML::Key << "converged" << YAML::Value << s.converged;
  e << YAML::Key << "termination" << YAML::Value << s.termination;
  if (s.timings_recorded) {
    e << YAML::Key << "time_s" << YAML::Value << s.time_s;
    e << YAML::Key << "stage_times_s" << YAML::Value << YAML::BeginMap;
    for (const auto& st : s.stage_times_s) e << YAML::Key << st.first << YAML::Value << st.second;
    e << YAML::EndMap;
  } else {
    e << YAML::Key << "time_s" << YAML::Value << YAML::Null
      << YAML::Comment("timings not recorded (outputs.timings: false), so reruns are byte-identical");
  }
  e << YAML::Key << "intervals_used" << YAML::Value << s.intervals_used;
  e << YAML::Key << "intervals_dropped_imu_gap" << YAML::Value << s.intervals_dropped_gap;
  e << YAML::Key << "intervals_dropped_outside_imu" << YAML::Value << s.intervals_dropped_span;
  e << YAML::EndMap;
}

// What was read: paths, formats, counts, rates, streams, conventions, sha256.
void emit_inputs(doc::Builder& e, const CalibrationResult& r) {
  e << YAML::Key << "inputs" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "imu" << YAML::Value;
  input(e, r.imu, "samples");
  e << YAML::Key << "trajectory" << YAML::Value;
  input(e, r.trajectory, "poses");
  e << YAML::EndMap;
}

// The effective options and every warning.
void emit_options_and_warnings(doc::Builder& e, const CalibrationResult& r) {
  e << YAML::Key << "options" << YAML::Value << YAML::BeginMap;
  for (const auto& [name, v] : r.options) {
    e << YAML::Key << name << YAML::Value;
    if (v.kind == OptionValue::Kind::number) e << doc::Real{v.number, OptionValue::kDigits};
    else if (v.kind == OptionValue::Kind::flag) e << v.flag;
    else e << v.text;
  }
  e << YAML::EndMap;
  e << YAML::Key << "warnings" << YAML::Value << YAML::BeginSeq;
  for (const auto& w : r.warnings) e << w;
  e << YAML::EndSeq;
}

}  // namespace

std::string calibration_yaml(const CalibrationResult& r) {
  return std::string(kConventions) + frame_note(r) + doc::to_yaml(calibration_document(r), kCalibrationDigits) + "\n";
}

doc::Node calibration_document(const CalibrationResult& r) {
  doc::Builder e;
  e << YAML::BeginMap;
  e << YAML::Key << "camimu_version" << YAML::Value << kVersion;
  e << YAML::Key << "status" << YAML::Value << status_name(r.status);
  e << YAML::Key << "estimate" << YAML::Value << estimate_name(r.estimate);
  emit_estimate(e, r);
  emit_imu_intrinsics(e, r);
  emit_sigma(e, r);
  emit_residuals(e, r);
  emit_observability(e, r);
  emit_time_alignment(e, r);
  emit_step2(e, r);
  emit_gyro_only(e, r);
  emit_rotation_agreement(e, r);
  emit_solver(e, r);
  emit_inputs(e, r);
  emit_options_and_warnings(e, r);
  e << YAML::EndMap;
  return e.root();
}

std::string camchain_imucam_yaml(const CalibrationResult& r) {
  // Kalibr camchain-imucam.yaml: cam0.T_cam_imu maps IMU coordinates into the camera frame;
  // timeshift_cam_imu: t_imu = t_cam + timeshift_cam_imu (Kalibr's own definition).
  const Eigen::Matrix4d T = T_imu_cam_matrix(r);
  Eigen::Matrix4d T_cam_imu = Eigen::Matrix4d::Identity();
  T_cam_imu.topLeftCorner<3, 3>() = T.topLeftCorner<3, 3>().transpose();
  T_cam_imu.topRightCorner<3, 1>() = -T.topLeftCorner<3, 3>().transpose() * T.topRightCorner<3, 1>();
  doc::Builder e;
  e << YAML::BeginMap << YAML::Key << "cam0" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "T_cam_imu" << YAML::Value;
  mat4(e, T_cam_imu);
  e << YAML::Key << "timeshift_cam_imu" << YAML::Value << r.clock_offset_s + r.time_offset_s;
  e << YAML::Key << "rostopic" << YAML::Value << "/cam0/image_raw";
  e << YAML::EndMap << YAML::EndMap;
  std::string header =
      "# Kalibr-compatible camchain-imucam.yaml written by camimu " + std::string(kVersion) +
      ".\n# T_cam_imu maps IMU-frame coordinates into the camera frame (inverse of camimu's T_imu_cam).\n"
      "# timeshift_cam_imu [s]: t_imu = t_cam + timeshift_cam_imu.\n";
  if (r.clock_drift_ppm != 0)
    header += "# The clock drift (" + std::to_string(r.clock_drift_ppm) +
              " ppm) is not representable here: timeshift_cam_imu is the offset at t_cam = " +
              std::to_string(r.time_reference_s) + " s (calibration.yaml time_reference_s).\n";
  if (!r.p_imu_cam_m) header += "# Translation was not estimated (rotation-only run): it is written as zero.\n";
  return header + frame_note(r) + doc::to_yaml(e.root(), kCalibrationDigits) + "\n";
}

std::string residuals_csv(const CalibrationResult& r) {
  std::string out =
      "# per camera interval; t_s: interval start on the IMU clock, seconds since the first IMU sample;\n"
      "# rotation residuals Log(dR_imu^T R_imu_cam C R_imu_cam^T) in deg (before = initial guess);\n"
      "# velocity [m/s] and position [m] residuals of step 2 in the IMU frame at the interval start\n"
      "t_s,rot_before_x_deg,rot_before_y_deg,rot_before_z_deg,rot_after_x_deg,rot_after_y_deg,rot_after_z_deg,"
      "outlier,vel_x_mps,vel_y_mps,vel_z_mps,pos_x_m,pos_y_m,pos_z_m\n";
  // std::to_chars with a precision spells a number exactly as printf's %.6f / %.6g does, at a
  // fraction of printf's or fmt's cost (MH_01: 3 630 rows, 47 000 numbers).
  char buf[64];
  auto put = [&](double x, std::chars_format f) {
    out.push_back(',');
    out.append(buf, std::to_chars(buf, buf + sizeof buf, x, f, 6).ptr);
  };
  for (const auto& row : r.interval_residuals) {
    out.append(buf, std::to_chars(buf, buf + sizeof buf, row.t_s, std::chars_format::fixed, 6).ptr);
    for (const Eigen::Vector3d* v : {&row.rotation_before_deg, &row.rotation_after_deg})
      for (int i = 0; i < 3; ++i) put((*v)(i), std::chars_format::general);
    out += row.outlier ? ",1" : ",0";
    if (row.has_translation) {
      for (const Eigen::Vector3d* v : {&row.velocity_after_mps, &row.position_after_m})
        for (int i = 0; i < 3; ++i) put((*v)(i), std::chars_format::general);
      out.push_back('\n');
    } else {
      out += ",,,,,,\n";
    }
  }
  return out;
}

}  // namespace camimu
