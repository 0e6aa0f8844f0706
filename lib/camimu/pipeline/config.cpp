#include "camimu/pipeline/config.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>

#include "camimu/core/errors.hpp"
#include "camimu/core/yaml_read.hpp"
#include "camimu/pipeline/calibrate_options.hpp"
#include "camimu/pipeline/gates.hpp"

namespace fs = std::filesystem;

namespace camimu {
namespace {

using yaml_read::check_keys;
using yaml_read::get;
using yaml_read::line_of;
constexpr auto get_vec3 = yaml_read::vec3;

// `keys` and the option tables' keys of `map` (pipeline/calibrate_options.hpp): what check_keys
// allows there.
std::set<std::string> with_options(const char* map, std::set<std::string> keys) {
  auto add = [&](const auto& table) {
    for (const auto& o : table)
      if (std::strcmp(o.yaml_map, map) == 0) keys.insert(o.key);
  };
  add(kNumberOptions);
  add(kSwitchOptions);
  add(kChoiceOptions);
  return keys;
}

// The option tables' keys of `map` that `n` has: a number (> 0 where the row says so), a
// true/false, or one of the row's words.
void apply_options(const YAML::Node& n, const std::string& src, const char* map, CalibrateConfig& c) {
  for (const NumberOption& o : kNumberOptions) {
    if (std::strcmp(o.yaml_map, map) != 0 || !n[o.key]) continue;
    const double v = get<double>(n[o.key], src, option_key(o));
    if (o.not_positive && !(v > 0)) throw InputError(src, 0, option_key(o), o.not_positive);
    o.set(c, v);
  }
  for (const SwitchOption& o : kSwitchOptions)
    if (std::strcmp(o.yaml_map, map) == 0 && n[o.key]) o.set(c, get<bool>(n[o.key], src, option_key(o)));
  for (const ChoiceOption& o : kChoiceOptions) {
    if (std::strcmp(o.yaml_map, map) != 0 || !n[o.key]) continue;
    const std::string v = get<std::string>(n[o.key], src, option_key(o));
    const std::vector<std::string> words = choice_words(o);
    if (std::find(words.begin(), words.end(), v) == words.end())
      throw InputError(src, line_of(n[o.key]), option_key(o), "expected " + choice_list(o) + "; got '" + v + "'");
    o.set(c, v);
  }
}

// A column index: a whole number >= 0 (a float like -.inf or 1.5 is rejected, not cast).
int get_column(const YAML::Node& n, const std::string& source, const std::string& field) {
  const int c = get<int>(n, source, field);
  if (c < 0) throw InputError(source, line_of(n), field, "column indices start at 0; got " + std::to_string(c));
  return c;
}

void get_columns(const YAML::Node& n, const std::string& source, const std::string& field, int* out, size_t count) {
  if (!n.IsSequence() || n.size() != count)
    throw InputError(source, line_of(n), field, "expected a list of " + std::to_string(count) + " column indices");
  for (size_t k = 0; k < count; ++k) out[k] = get_column(n[k], source, field);
}

Eigen::Matrix4d get_mat4(const YAML::Node& n, const std::string& source, const std::string& field) {
  const Eigen::Matrix4d T = yaml_read::mat4(n, source, field);
  const Eigen::Matrix3d R = T.topLeftCorner<3, 3>();
  if ((R.transpose() * R - Eigen::Matrix3d::Identity()).norm() > 1e-4)
    throw InputError(source, line_of(n), field, "rotation block is not orthonormal");
  return T;
}

std::string resolve(const std::string& p, const std::string& base_dir) {
  if (p.empty() || fs::path(p).is_absolute() || base_dir.empty()) return p;
  return (fs::path(base_dir) / p).lexically_normal().string();
}

TimeUnit parse_time_unit(const YAML::Node& n, const std::string& source, const std::string& field) {
  return time_unit_value(get<std::string>(n, source, field), source, line_of(n), field);
}

char parse_delimiter(const YAML::Node& n, const std::string& source, const std::string& field) {
  return delimiter_value(get<std::string>(n, source, field), source, line_of(n), field);
}

// imu.gyro / imu.accel: one file of a split IMU: {path, delimiter, columns: {t, xyz}, time_unit, unit}.
GyroUnit parse_gyro_unit(const YAML::Node& n, const std::string& src, const std::string& field) {
  return gyro_unit_value(get<std::string>(n, src, field), src, line_of(n), field);
}

AccelUnit parse_accel_unit(const YAML::Node& n, const std::string& src, const std::string& field) {
  return accel_unit_value(get<std::string>(n, src, field), src, line_of(n), field);
}

void apply_imu_stream(const YAML::Node& n, const std::string& src, const std::string& base, bool gyro,
                      CalibrateConfig& c) {
  const std::string pre = gyro ? "imu.gyro." : "imu.accel.";
  check_keys(n, src, pre, {"path", "delimiter", "columns", "time_unit", "unit"});
  StreamFormat& f = gyro ? c.imu_format.gyro_stream : c.imu_format.accel_stream;
  if (n["path"]) (gyro ? c.gyro_path : c.accel_path) = resolve(get<std::string>(n["path"], src, pre + "path"), base);
  if (n["delimiter"]) f.delimiter = parse_delimiter(n["delimiter"], src, pre + "delimiter");
  if (n["columns"]) {
    const YAML::Node& cols = n["columns"];
    check_keys(cols, src, pre + "columns.", {"t", "xyz"});
    if (cols["t"]) f.col_t = get_column(cols["t"], src, pre + "columns.t");
    if (cols["xyz"]) get_columns(cols["xyz"], src, pre + "columns.xyz", f.col_xyz, 3);
  }
  if (n["time_unit"]) f.time_unit = parse_time_unit(n["time_unit"], src, pre + "time_unit");
  if (n["unit"]) {
    if (gyro) c.imu_format.gyro_unit = parse_gyro_unit(n["unit"], src, pre + "unit");
    else c.imu_format.accel_unit = parse_accel_unit(n["unit"], src, pre + "unit");
  }
}

// imu.topic / trajectory.topic: a topic of the recording at `path` (io/topic_readers.hpp), with
// stamp: header | receive, and for /tf the transform's parent_frame and child_frame.
void apply_topic(const YAML::Node& n, const std::string& src, const std::string& pre, TopicSelection& t) {
  if (n["topic"]) t.name = get<std::string>(n["topic"], src, pre + "topic");
  if (n["stamp"]) set_stamp_source(get<std::string>(n["stamp"], src, pre + "stamp"), t, src, line_of(n["stamp"]));
  if (n["parent_frame"]) t.parent_frame = get<std::string>(n["parent_frame"], src, pre + "parent_frame");
  if (n["child_frame"]) t.child_frame = get<std::string>(n["child_frame"], src, pre + "child_frame");
}

void apply_imu(const YAML::Node& n, const std::string& src, const std::string& base, CalibrateConfig& c) {
  check_keys(n, src, "imu.",
             with_options("imu", {"path", "format", "delimiter", "columns", "time_unit", "gyro_unit", "accel_unit",
                                  "max_gap_periods", "gyro", "accel", "topic", "stamp"}));
  apply_topic(n, src, "imu.", c.imu_format.topic);
  if (n["gyro"]) apply_imu_stream(n["gyro"], src, base, true, c);
  if (n["accel"]) apply_imu_stream(n["accel"], src, base, false, c);
  if (n["format"]) set_imu_format(get<std::string>(n["format"], src, "imu.format"), c, src, line_of(n["format"]));
  if (n["path"]) c.imu_path = resolve(get<std::string>(n["path"], src, "imu.path"), base);
  ImuFormat& f = c.imu_format;
  if (n["delimiter"]) f.delimiter = parse_delimiter(n["delimiter"], src, "imu.delimiter");
  if (n["columns"]) {
    const YAML::Node& cols = n["columns"];
    check_keys(cols, src, "imu.columns.", {"t", "gyro", "accel"});
    if (cols["t"]) f.col_t = get_column(cols["t"], src, "imu.columns.t");
    if (cols["gyro"]) get_columns(cols["gyro"], src, "imu.columns.gyro", f.col_gyro, 3);
    if (cols["accel"]) get_columns(cols["accel"], src, "imu.columns.accel", f.col_accel, 3);
  }
  if (n["time_unit"]) f.time_unit = parse_time_unit(n["time_unit"], src, "imu.time_unit");
  if (n["gyro_unit"]) f.gyro_unit = parse_gyro_unit(n["gyro_unit"], src, "imu.gyro_unit");
  if (n["accel_unit"]) f.accel_unit = parse_accel_unit(n["accel_unit"], src, "imu.accel_unit");
  apply_options(n, src, "imu", c);
  if (n["max_gap_periods"]) {
    f.max_gap_periods = get<double>(n["max_gap_periods"], src, "imu.max_gap_periods");
    c.solver.max_gap_periods = f.max_gap_periods;
  }
}

void apply_trajectory(const YAML::Node& n, const std::string& src, const std::string& base, CalibrateConfig& c) {
  check_keys(n, src, "trajectory.",
             with_options("trajectory", {"path", "format", "delimiter", "columns", "time_unit", "poses", "rotation",
                                         "position", "frame", "topic", "stamp", "parent_frame", "child_frame"}));
  apply_topic(n, src, "trajectory.", c.trajectory_format.topic);
  if (n["format"])
    set_trajectory_format(get<std::string>(n["format"], src, "trajectory.format"), c, src, line_of(n["format"]));
  if (n["path"]) c.trajectory_path = resolve(get<std::string>(n["path"], src, "trajectory.path"), base);
  TrajectoryFormat& f = c.trajectory_format;
  if (n["delimiter"]) f.delimiter = parse_delimiter(n["delimiter"], src, "trajectory.delimiter");
  if (n["columns"]) {
    const YAML::Node& cols = n["columns"];
    check_keys(cols, src, "trajectory.columns.", {"t", "position", "quaternion_xyzw", "quaternion_wxyz"});
    if (cols["quaternion_xyzw"] && cols["quaternion_wxyz"])
      throw InputError(src, line_of(cols["quaternion_wxyz"]), "trajectory.columns.quaternion_wxyz",
                       "give the quaternion's columns once: quaternion_xyzw or quaternion_wxyz");
    if (cols["t"]) f.col_t = get_column(cols["t"], src, "trajectory.columns.t");
    if (cols["position"]) get_columns(cols["position"], src, "trajectory.columns.position", f.col_p, 3);
    if (cols["quaternion_xyzw"]) {
      const YAML::Node& q = cols["quaternion_xyzw"];
      if (!q.IsSequence() || q.size() != 4)
        throw InputError(src, line_of(q), "trajectory.columns.quaternion_xyzw",
                         "expected 4 column indices: of qx, qy, qz, qw");
      for (int k = 0; k < 4; ++k) f.col_q[k] = get_column(q[k], src, "trajectory.columns.quaternion_xyzw");
    }
    if (cols["quaternion_wxyz"]) {  // the same columns listed w first; col_q stays x, y, z, w
      const YAML::Node& q = cols["quaternion_wxyz"];
      if (!q.IsSequence() || q.size() != 4)
        throw InputError(src, line_of(q), "trajectory.columns.quaternion_wxyz",
                         "expected 4 column indices: of qw, qx, qy, qz");
      for (int k = 0; k < 4; ++k) f.col_q[(k + 3) % 4] = get_column(q[k], src, "trajectory.columns.quaternion_wxyz");
    }
  }
  if (n["time_unit"]) f.time_unit = parse_time_unit(n["time_unit"], src, "trajectory.time_unit");
  if (n["poses"])
    set_pose_convention(get<std::string>(n["poses"], src, "trajectory.poses"), f, src, line_of(n["poses"]));
  if (n["rotation"])
    set_pose_rotation(get<std::string>(n["rotation"], src, "trajectory.rotation"), f, src, line_of(n["rotation"]));
  if (n["position"])
    set_pose_position(get<std::string>(n["position"], src, "trajectory.position"), f, src, line_of(n["position"]));
  if (n["frame"]) set_pose_frame(get<std::string>(n["frame"], src, "trajectory.frame"), f, src, line_of(n["frame"]));
  apply_options(n, src, "trajectory", c);
}

bool get_fixed(const YAML::Node& n, const std::string& src, const std::string& field) {
  return n ? get<bool>(n, src, field) : false;
}

// ---- one function per top-level section of the config ----

void apply_time_offset(const YAML::Node& n, const std::string& src, CalibrateConfig& c) {
  check_keys(n, src, "time_offset.", with_options("time_offset", {"detect_clock_offset"}));
  apply_options(n, src, "time_offset", c);
  if (n["detect_clock_offset"])
    c.alignment.detect_clock_offset = get<bool>(n["detect_clock_offset"], src, "time_offset.detect_clock_offset");
}

void apply_extrinsic(const YAML::Node& n, const std::string& src, CalibrateConfig& c) {
  check_keys(n, src, "extrinsic.", with_options("extrinsic", {"initial_T_imu_cam"}));
  if (n["initial_T_imu_cam"]) {
    const Eigen::Matrix4d T = get_mat4(n["initial_T_imu_cam"], src, "extrinsic.initial_T_imu_cam");
    c.solver.initial_q_imu_cam = Eigen::Quaterniond(Eigen::Matrix3d(T.topLeftCorner<3, 3>())).normalized();
    c.solver.initial_p_imu_cam_m = T.topRightCorner<3, 1>();
  }
  apply_options(n, src, "extrinsic", c);
}

void apply_gyro_bias(const YAML::Node& n, const std::string& src, CalibrateConfig& c) {
  check_keys(n, src, "gyro_bias.", with_options("gyro_bias", {"initial_radps"}));
  if (n["initial_radps"])
    c.solver.initial_gyro_bias_radps = get_vec3(n["initial_radps"], src, "gyro_bias.initial_radps");
  apply_options(n, src, "gyro_bias", c);
}

void apply_accel_bias(const YAML::Node& n, const std::string& src, CalibrateConfig& c) {
  check_keys(n, src, "accel_bias.", with_options("accel_bias", {"initial_mps2"}));
  if (n["initial_mps2"]) c.solver.initial_accel_bias_mps2 = get_vec3(n["initial_mps2"], src, "accel_bias.initial_mps2");
  apply_options(n, src, "accel_bias", c);
}

void apply_gravity(const YAML::Node& n, const std::string& src, CalibrateConfig& c) {
  check_keys(n, src, "gravity.", with_options("gravity", {"fixed"}));
  apply_options(n, src, "gravity", c);
  c.solver.fix_gravity = get_fixed(n["fixed"], src, "gravity.fixed") || c.solver.fix_gravity;
}

void apply_solver(const YAML::Node& n, const std::string& src, CalibrateConfig& c) {
  check_keys(n, src, "solver.",
             with_options("solver", {"loss_scale", "max_iterations", "max_relinearisations", "threads",
                                     "accel_weight_noise_density_mps2_sqrthz", "joint_refinement", "init_window_s",
                                     "step2_interval_s"}));
  apply_options(n, src, "solver", c);
  if (n["loss_scale"]) c.solver.loss_scale = get<double>(n["loss_scale"], src, "solver.loss_scale");
  if (n["max_iterations"]) c.solver.max_iterations = get<int>(n["max_iterations"], src, "solver.max_iterations");
  if (n["max_relinearisations"])
    c.solver.max_relinearisations = get<int>(n["max_relinearisations"], src, "solver.max_relinearisations");
  if (n["threads"]) c.solver.num_threads = get<int>(n["threads"], src, "solver.threads");
  if (n["accel_weight_noise_density_mps2_sqrthz"])
    c.solver.accel_weight_noise_density_mps2_sqrthz =
        get<double>(n["accel_weight_noise_density_mps2_sqrthz"], src, "solver.accel_weight_noise_density_mps2_sqrthz");
  if (n["joint_refinement"])
    c.solver.joint_refinement = get<bool>(n["joint_refinement"], src, "solver.joint_refinement");
  if (n["init_window_s"]) c.solver.init_window_s = get<double>(n["init_window_s"], src, "solver.init_window_s");
  if (const YAML::Node v = n["step2_interval_s"]) {
    if (v.IsScalar() && v.Scalar() == "auto") {
      c.solver.step2_interval_s = -1;
    } else {
      c.solver.step2_interval_s = get<double>(v, src, "solver.step2_interval_s");
      if (!(c.solver.step2_interval_s >= 0) || !std::isfinite(c.solver.step2_interval_s))
        throw InputError(src, line_of(v), "solver.step2_interval_s",
                         "expected auto (the default) or a duration >= 0 s (0: consecutive poses)");
    }
  }
}

void apply_observability(const YAML::Node& n, const std::string& src, CalibrateConfig& c) {
  check_keys(n, src, "observability.",
             {"weak_below", "unobservable_below", "single_axis_snr_below", "held_prior_sigma"});
  if (n["weak_below"]) c.observability.weak = get<double>(n["weak_below"], src, "observability.weak_below");
  if (n["unobservable_below"])
    c.observability.unobservable = get<double>(n["unobservable_below"], src, "observability.unobservable_below");
  if (n["single_axis_snr_below"]) {
    c.observability.single_axis_snr =
        get<double>(n["single_axis_snr_below"], src, "observability.single_axis_snr_below");
    if (!(c.observability.single_axis_snr >= 0) || !std::isfinite(c.observability.single_axis_snr))
      throw InputError(src, line_of(n["single_axis_snr_below"]), "observability.single_axis_snr_below",
                       "must be a number >= 0 (0 turns the check off)");
  }
  if (const YAML::Node h = n["held_prior_sigma"]) {
    const std::string pre = "observability.held_prior_sigma.";
    check_keys(h, src, pre, {"translation_m", "time_offset_s", "accel_bias_mps2", "rotation_deg", "gyro_bias_radps"});
    HeldPriorSigmas& s = c.observability.held_prior_sigma;
    auto sigma = [&](const char* key, std::optional<double>& out) {
      if (!h[key]) return;
      out = get<double>(h[key], src, pre + key);
      if (!(*out > 0) || !std::isfinite(*out))
        throw InputError(src, line_of(h[key]), pre + key, "must be a positive number");
    };
    sigma("translation_m", s.translation_m);
    sigma("time_offset_s", s.time_offset_s);
    sigma("accel_bias_mps2", s.accel_bias_mps2);
    sigma("rotation_deg", s.rotation_deg);
    sigma("gyro_bias_radps", s.gyro_bias_radps);
  }
}

void apply_gates(const YAML::Node& n, const std::string& src, CalibrateConfig& c) {
  std::set<std::string> keys;
  for (const GateOption& o : kGateOptions) keys.insert(o.key);
  check_keys(n, src, "gates.", keys);
  for (const GateOption& o : kGateOptions)
    if (n[o.key]) c.gates.*o.limit = get<double>(n[o.key], src, std::string("gates.") + o.key);
}

void apply_expect(const YAML::Node& n, const std::string& src, CalibrateConfig& c) {
  check_keys(n, src, "expect.", {"T_imu_cam", "time_offset_s", "tolerance_deg", "tolerance_m", "tolerance_s"});
  if (n["T_imu_cam"]) c.gates.expect_T_imu_cam = get_mat4(n["T_imu_cam"], src, "expect.T_imu_cam");
  if (n["time_offset_s"]) c.gates.expect_time_offset_s = get<double>(n["time_offset_s"], src, "expect.time_offset_s");
  if (n["tolerance_deg"]) c.gates.tolerance_deg = get<double>(n["tolerance_deg"], src, "expect.tolerance_deg");
  if (n["tolerance_m"]) c.gates.tolerance_m = get<double>(n["tolerance_m"], src, "expect.tolerance_m");
  if (n["tolerance_s"]) c.gates.tolerance_s = get<double>(n["tolerance_s"], src, "expect.tolerance_s");
}

void apply_outputs(const YAML::Node& n, const std::string& src, CalibrateConfig& c) {
  check_keys(n, src, "outputs.", with_options("outputs", {"export", "timings"}));
  if (n["timings"]) c.timings = get<bool>(n["timings"], src, "outputs.timings");
  if (n["export"]) {
    if (!n["export"].IsSequence())
      throw InputError(src, line_of(n["export"]), "outputs.export", "expected a list of formats");
    for (const auto& e : n["export"]) c.exports.push_back(get<std::string>(e, src, "outputs.export"));
  }
  apply_options(n, src, "outputs", c);
}

}  // namespace

TimeUnit time_unit_value(const std::string& v, const std::string& source, size_t line, const std::string& key) {
  if (v == "s") return TimeUnit::s;
  if (v == "ms") return TimeUnit::ms;
  if (v == "us") return TimeUnit::us;
  if (v == "ns") return TimeUnit::ns;
  throw InputError(source, line, key, "expected one of s, ms, us, ns; got '" + v + "'");
}

char delimiter_value(const std::string& v, const std::string& source, size_t line, const std::string& key) {
  if (v == "\\t" || v == "tab") return '\t';
  if (v == "space" || v == "whitespace") return ' ';
  if (v.size() != 1) throw InputError(source, line, key, "expected one character (or 'tab', 'space'); got '" + v + "'");
  return v[0];
}

GyroUnit gyro_unit_value(const std::string& v, const std::string& source, size_t line, const std::string& key) {
  if (v == "radps" || v == "rad/s") return GyroUnit::radps;
  if (v == "degps" || v == "deg/s") return GyroUnit::degps;
  throw InputError(source, line, key, "expected radps or degps; got '" + v + "'");
}

AccelUnit accel_unit_value(const std::string& v, const std::string& source, size_t line, const std::string& key) {
  if (v == "mps2" || v == "m/s^2") return AccelUnit::mps2;
  if (v == "g") return AccelUnit::g;
  throw InputError(source, line, key, "expected mps2 or g; got '" + v + "'");
}

void set_pose_convention(const std::string& v, TrajectoryFormat& f, const std::string& source, size_t line) {
  if (v == "T_world_cam") f.rotation = PoseRotation::R_world_cam, f.position = PosePosition::p_world_cam;
  else if (v == "T_cam_world") f.rotation = PoseRotation::R_cam_world, f.position = PosePosition::p_cam_world;
  else
    throw InputError(source.empty() ? "--poses" : source, line, "trajectory.poses",
                     "expected T_world_cam or T_cam_world; got '" + v + "'");
}

void set_pose_rotation(const std::string& v, TrajectoryFormat& f, const std::string& source, size_t line) {
  if (v == "R_world_cam") f.rotation = PoseRotation::R_world_cam;
  else if (v == "R_cam_world") f.rotation = PoseRotation::R_cam_world;
  else
    throw InputError(source.empty() ? "--pose-rotation" : source, line, "trajectory.rotation",
                     "expected R_world_cam (camera to world) or R_cam_world (world to camera); got '" + v + "'");
}

void set_pose_position(const std::string& v, TrajectoryFormat& f, const std::string& source, size_t line) {
  if (v == "p_world_cam" || v == "camera_centre" || v == "camera_center") f.position = PosePosition::p_world_cam;
  else if (v == "p_cam_world" || v == "t_cam_world") f.position = PosePosition::p_cam_world;
  else
    throw InputError(source.empty() ? "--pose-position" : source, line, "trajectory.position",
                     "expected p_world_cam (alias camera_centre: the camera centre in the world) or p_cam_world "
                     "(alias t_cam_world: the translation of T_cam_world); got '" +
                         v + "'");
}

void set_pose_frame(const std::string& v, TrajectoryFormat& f, const std::string& source, size_t line) {
  if (v == "camera") f.frame = PoseFrame::camera;
  else if (v == "body") f.frame = PoseFrame::body;
  else if (v == "marker") f.frame = PoseFrame::marker;
  else
    throw InputError(source.empty() ? "--trajectory-frame" : source, line, "trajectory.frame",
                     "expected camera (the default), body (the IMU's body: mocap of it, an INS) or marker (a "
                     "mocap marker body); got '" +
                         v + "'");
}

void set_stamp_source(const std::string& v, TopicSelection& t, const std::string& source, size_t line) {
  if (v == "header") t.stamp = StampSource::header;
  else if (v == "receive") t.stamp = StampSource::receive;
  else
    throw InputError(source.empty() ? "--stamp" : source, line, "stamp",
                     "expected header (the message's header.stamp) or receive (the recorder's time); got '" + v + "'");
}

void set_imu_format(const std::string& name, CalibrateConfig& c, const std::string& source, size_t line) {
  if (name == "euroc" || name == "kalibr") {
    c.imu_format.kind = ImuFormat::Kind::euroc;
  } else if (name == "generic") {
    c.imu_format.kind = ImuFormat::Kind::generic;
  } else if (name == "rostopic-csv") {
    c.imu_format.kind = ImuFormat::Kind::rostopic_csv;
  } else if (name == "ros2-csv") {
    c.imu_format.kind = ImuFormat::Kind::ros2_csv;
  } else {
    throw InputError(source.empty() ? "--imu-format" : source, line, "imu.format",
                     "expected euroc, kalibr, generic, rostopic-csv or ros2-csv; got '" + name + "'");
  }
  c.imu_format_name = name;
}

void set_trajectory_format(const std::string& name, CalibrateConfig& c, const std::string& source, size_t line) {
  TrajectoryFormat& f = c.trajectory_format;
  if (name == "tum") {
    f.kind = TrajectoryFormat::Kind::tum;
  } else if (name == "euroc-csv" || name == "euroc_csv" || name == "euroc-vicon" || name == "euroc-groundtruth") {
    f.kind = TrajectoryFormat::Kind::euroc_csv;  // vicon0/data.csv (8 fields), state_groundtruth_estimate0 (17)
  } else if (name == "generic") {
    f.kind = TrajectoryFormat::Kind::generic;
  } else if (name == "orbslam3") {
    f.kind = TrajectoryFormat::Kind::orbslam3;
  } else if (name == "orbslam3-euroc-gt") {
    f.kind = TrajectoryFormat::Kind::orbslam3_euroc_gt;
  } else if (name == "openvins") {
    f.kind = TrajectoryFormat::Kind::openvins;
  } else if (name == "vins-fusion") {
    f.kind = TrajectoryFormat::Kind::vins_fusion;
  } else if (name == "hand-eye-csv") {
    f.kind = TrajectoryFormat::Kind::hand_eye_csv;
  } else if (name == "rostopic-csv") {
    f.kind = TrajectoryFormat::Kind::rostopic_csv;
  } else if (name == "ros2-csv") {
    f.kind = TrajectoryFormat::Kind::ros2_csv;
  } else {
    throw InputError(source.empty() ? "--trajectory-format" : source, line, "trajectory.format",
                     "expected tum, euroc-csv, euroc-vicon, euroc-groundtruth, generic, orbslam3, orbslam3-euroc-gt, "
                     "openvins, vins-fusion, hand-eye-csv, rostopic-csv or ros2-csv; got '" +
                         name + "'");
  }
  c.trajectory_format_name = name;
}

void apply_config_yaml(const YAML::Node& root, const std::string& src, const std::string& base, CalibrateConfig& c) {
  if (!root || root.IsNull()) return;
  check_keys(root, src, "",
             with_options("", {"imu", "trajectory", "scale", "time_offset", "extrinsic", "gyro_bias", "accel_bias",
                               "gravity", "solver", "observability", "gates", "expect", "outputs", "name"}));
  if (root["imu"]) apply_imu(root["imu"], src, base, c);
  if (root["trajectory"]) apply_trajectory(root["trajectory"], src, base, c);
  apply_options(root, src, "", c);
  if (root["scale"]) {
    const std::string v = get<std::string>(root["scale"], src, "scale");
    if (v == "fixed") c.solver.free_scale = false;
    else if (v == "free") c.solver.free_scale = true;
    else throw InputError(src, line_of(root["scale"]), "scale", "expected fixed or free; got '" + v + "'");
  }
  if (const YAML::Node n = root["time_offset"]) apply_time_offset(n, src, c);
  if (const YAML::Node n = root["extrinsic"]) apply_extrinsic(n, src, c);
  if (const YAML::Node n = root["gyro_bias"]) apply_gyro_bias(n, src, c);
  if (const YAML::Node n = root["accel_bias"]) apply_accel_bias(n, src, c);
  if (const YAML::Node n = root["gravity"]) apply_gravity(n, src, c);
  if (const YAML::Node n = root["solver"]) apply_solver(n, src, c);
  if (const YAML::Node n = root["observability"]) apply_observability(n, src, c);
  if (const YAML::Node n = root["gates"]) apply_gates(n, src, c);
  if (const YAML::Node n = root["expect"]) apply_expect(n, src, c);
  if (const YAML::Node n = root["outputs"]) apply_outputs(n, src, c);
}

CalibrateConfig load_calibrate_config(const std::string& path) {
  CalibrateConfig c;
  c.source = path;
  if (!fs::exists(path)) throw InputError(path, 0, "", "config file not found");
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::ParserException& e) {
    throw InputError(path, static_cast<size_t>(e.mark.line + 1), "", "invalid YAML: " + e.msg);
  } catch (const YAML::Exception& e) {
    throw InputError(path, 0, "", std::string("cannot read config: ") + e.what());
  }
  apply_config_yaml(root, path, fs::path(path).parent_path().string(), c);
  return c;
}

void validate_calibrate_config(const CalibrateConfig& c, bool need_output_dir) {
  std::vector<std::string> missing;
  const bool split = !c.gyro_path.empty() || !c.accel_path.empty();
  if (split && !c.imu_path.empty())
    throw InputError(c.source, 0, "imu.path",
                     "give the IMU either as one file (imu.path, --imu) or as two (imu.gyro.path and imu.accel.path, "
                     "--gyro and --accel), not both");
  if (!split && c.imu_path.empty()) missing.push_back("imu.path (--imu; or --gyro and --accel)");
  if (split && c.gyro_path.empty()) missing.push_back("imu.gyro.path (--gyro)");
  if (split && c.accel_path.empty()) missing.push_back("imu.accel.path (--accel)");
  if (c.trajectory_path.empty()) missing.push_back("trajectory.path (--trajectory)");
  if (need_output_dir && c.output_dir.empty()) missing.push_back("the output directory (--output-dir)");
  if (!missing.empty()) {
    std::string m = "missing required settings: ";
    for (size_t i = 0; i < missing.size(); ++i) m += (i ? ", " : "") + missing[i];
    throw InputError(c.source, 0, "", m);
  }
  if (c.solver.rotation_noise_deg <= 0) throw InputError(c.source, 0, "trajectory.rotation_noise_deg", "must be > 0");
  if (c.solver.position_noise_m <= 0) throw InputError(c.source, 0, "trajectory.position_noise_m", "must be > 0");
  if (c.solver.imu_noise.gyro_noise_density_radps_sqrthz <= 0)
    throw InputError(c.source, 0, "imu.gyro_noise_density_radps_sqrthz", "must be > 0");
  if (c.alignment.search_window_s < 0)
    throw InputError(c.source, 0, "time_offset.search_window_s",
                     "must be > 0 (leave it out to search the whole overlap)");
  if (c.solver.gravity_norm_mps2 <= 0) throw InputError(c.source, 0, "gravity.norm_mps2", "must be > 0");
}

}  // namespace camimu
