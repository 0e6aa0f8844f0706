// Reads a simulate config YAML on top of a preset. Every key is optional except duration_s and
// preset (unless given on the command line); unknown keys are errors naming file:line.
#include <yaml-cpp/yaml.h>

#include <functional>
#include <map>

#include "camimu/core/errors.hpp"
#include "camimu/core/yaml_read.hpp"
#include "camimu/lie/so3.hpp"
#include "camimu/sim/sim_config.hpp"

namespace camimu::sim {
namespace {

using Handlers = std::map<std::string, std::function<void(const YAML::Node&)>>;

class Reader {
 public:
  explicit Reader(std::string path) : path_(std::move(path)) {}

  size_t line(const YAML::Node& n) const { return yaml_read::line_of(n); }

  [[noreturn]] void fail(const YAML::Node& n, const std::string& key, const std::string& msg) const {
    throw InputError(path_, line(n), key, msg);
  }

  // Dispatches every key of `map` to its handler; an unknown key is an error at its own line.
  void each_key(const YAML::Node& map, const std::string& prefix, const Handlers& handlers) const {
    if (!map.IsMap()) fail(map, prefix, "expected a mapping");
    for (const auto& kv : map) {
      const std::string key = yaml_read::key_name(kv.first, path_, prefix);
      auto it = handlers.find(key);
      if (it == handlers.end()) fail(kv.first, prefix.empty() ? key : prefix + "." + key, "unknown key");
      it->second(kv.second);
    }
  }

  template <typename T>
  T scalar(const YAML::Node& n, const std::string& key) const {
    if (!n.IsScalar()) fail(n, key, "expected a scalar");
    try {
      return n.as<T>();
    } catch (const YAML::Exception&) {
      fail(n, key, "cannot read '" + n.Scalar() + "' as a number");
    }
  }

  Eigen::Vector3d vec3(const YAML::Node& n, const std::string& key) const {
    if (!n.IsSequence() || n.size() != 3) fail(n, key, "expected a list of 3 numbers");
    return Eigen::Vector3d(scalar<double>(n[0], key), scalar<double>(n[1], key), scalar<double>(n[2], key));
  }

  // A 3x3 nested list, or a list of 3 numbers for a diagonal matrix.
  Eigen::Matrix3d mat3_or_diagonal(const YAML::Node& n, const std::string& key) const {
    const std::string expected = "expected a 3x3 nested list or a list of 3 numbers (the diagonal)";
    if (!n.IsSequence() || n.size() != 3) fail(n, key, expected);
    if (n[0].IsScalar()) return vec3(n, key).asDiagonal();
    Eigen::Matrix3d m;
    for (int r = 0; r < 3; ++r) {
      if (!n[r].IsSequence() || n[r].size() != 3) fail(n[r], key, expected);
      for (int c = 0; c < 3; ++c) m(r, c) = scalar<double>(n[r][c], key);
    }
    return m;
  }

  Eigen::Matrix4d mat4(const YAML::Node& n, const std::string& key) const {
    if (!n.IsSequence() || n.size() != 4) fail(n, key, "expected a 4x4 nested list");
    Eigen::Matrix4d m;
    for (int r = 0; r < 4; ++r) {
      if (!n[r].IsSequence() || n[r].size() != 4) fail(n[r], key, "expected a 4x4 nested list");
      for (int c = 0; c < 4; ++c) m(r, c) = scalar<double>(n[r][c], key);
    }
    return m;
  }

  // A list of {amplitude_<unit>: [x,y,z], frequency_hz, phase_rad}.
  std::vector<Sinusoid> terms(const YAML::Node& n, const std::string& key, const std::string& amp_key) const {
    if (!n.IsSequence()) fail(n, key, "expected a list of {" + amp_key + ", frequency_hz, phase_rad}");
    std::vector<Sinusoid> out;
    for (const auto& item : n) {
      Sinusoid s;
      bool has_amplitude = false;
      each_key(
          item, key,
          {{amp_key, [&](const YAML::Node& v) { s.amplitude = vec3(v, key + "." + amp_key), has_amplitude = true; }},
           {"frequency_hz", [&](const YAML::Node& v) { s.frequency_hz = scalar<double>(v, key + ".frequency_hz"); }},
           {"phase_rad", [&](const YAML::Node& v) { s.phase_rad = scalar<double>(v, key + ".phase_rad"); }}});
      if (!has_amplitude) fail(item, key + "." + amp_key, "missing required key");
      out.push_back(s);
    }
    return out;
  }

  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

void read_motion(const Reader& r, const YAML::Node& n, MotionConfig& m) {
  r.each_key(
      n, "motion",
      {{"axis", [&](const YAML::Node& v) { m.axis = r.vec3(v, "motion.axis"); }},
       {"rotation_offset_rad",
        [&](const YAML::Node& v) { m.rotation_offset_rad = r.vec3(v, "motion.rotation_offset_rad"); }},
       {"rotation_rate_radps",
        [&](const YAML::Node& v) { m.rotation_rate_radps = r.vec3(v, "motion.rotation_rate_radps"); }},
       {"rotation_terms",
        [&](const YAML::Node& v) { m.rotation_terms_rad = r.terms(v, "motion.rotation_terms", "amplitude_rad"); }},
       {"position_offset_m", [&](const YAML::Node& v) { m.position_offset_m = r.vec3(v, "motion.position_offset_m"); }},
       {"position_terms",
        [&](const YAML::Node& v) { m.position_terms_m = r.terms(v, "motion.position_terms", "amplitude_m"); }}});
  if (m.axis.norm() <= 0.0) r.fail(n, "motion.axis", "must be non-zero");
}

void read_imu(const Reader& r, const YAML::Node& n, ImuSimConfig& c) {
  auto num = [&](double& out, const std::string& key) {
    return std::make_pair(key, std::function<void(const YAML::Node&)>(
                                   [&out, &r, key](const YAML::Node& v) { out = r.scalar<double>(v, "imu." + key); }));
  };
  Handlers h = {num(c.rate_hz, "rate_hz"),
                num(c.gyro_noise_density_radps_sqrthz, "gyro_noise_density_radps_sqrthz"),
                num(c.accel_noise_density_mps2_sqrthz, "accel_noise_density_mps2_sqrthz"),
                num(c.gyro_random_walk_radps2_sqrthz, "gyro_random_walk_radps2_sqrthz"),
                num(c.accel_random_walk_mps3_sqrthz, "accel_random_walk_mps3_sqrthz"),
                num(c.gyro_saturation_radps, "gyro_saturation_radps"),
                num(c.accel_saturation_mps2, "accel_saturation_mps2")};
  h["start_ns"] = [&](const YAML::Node& v) { c.start_ns = r.scalar<int64_t>(v, "imu.start_ns"); };
  h["gyro_bias_radps"] = [&](const YAML::Node& v) { c.gyro_bias_radps = r.vec3(v, "imu.gyro_bias_radps"); };
  h["accel_bias_mps2"] = [&](const YAML::Node& v) { c.accel_bias_mps2 = r.vec3(v, "imu.accel_bias_mps2"); };
  h["accel_matrix"] = [&](const YAML::Node& v) { c.accel_matrix = r.mat3_or_diagonal(v, "imu.accel_matrix"); };
  h["gyro_matrix"] = [&](const YAML::Node& v) { c.gyro_matrix = r.mat3_or_diagonal(v, "imu.gyro_matrix"); };
  h["gaps"] = [&](const YAML::Node& v) {
    if (!v.IsSequence()) r.fail(v, "imu.gaps", "expected a list of {start_s, duration_s}");
    c.gaps.clear();
    for (const auto& item : v) {
      ImuGapSpec g;
      r.each_key(
          item, "imu.gaps",
          {{"start_s", [&](const YAML::Node& x) { g.start_s = r.scalar<double>(x, "imu.gaps.start_s"); }},
           {"duration_s", [&](const YAML::Node& x) { g.duration_s = r.scalar<double>(x, "imu.gaps.duration_s"); }}});
      c.gaps.push_back(g);
    }
  };
  r.each_key(n, "imu", h);
}

void read_camera(const Reader& r, const YAML::Node& n, CameraSimConfig& c) {
  auto num = [&](double& out, const std::string& key) {
    return std::make_pair(key, std::function<void(const YAML::Node&)>([&out, &r, key](const YAML::Node& v) {
                            out = r.scalar<double>(v, "camera." + key);
                          }));
  };
  Handlers h = {num(c.rate_hz, "rate_hz"),
                num(c.margin_s, "margin_s"),
                num(c.time_offset_s, "time_offset_s"),
                num(c.clock_offset_s, "clock_offset_s"),
                num(c.clock_drift_ppm, "clock_drift_ppm"),
                num(c.rotation_noise_deg, "rotation_noise_deg"),
                num(c.position_noise_m, "position_noise_m"),
                num(c.position_noise_correlation_s, "position_noise_correlation_s"),
                num(c.outlier_fraction, "outlier_fraction"),
                num(c.outlier_rotation_deg, "outlier_rotation_deg"),
                num(c.outlier_position_m, "outlier_position_m"),
                num(c.drop_fraction, "drop_fraction")};
  bool has_T = false, has_q = false;
  h["T_imu_cam"] = [&](const YAML::Node& v) {
    const Eigen::Matrix4d T = r.mat4(v, "camera.T_imu_cam");
    c.R_imu_cam = T.topLeftCorner<3, 3>();
    c.p_imu_cam_m = T.topRightCorner<3, 1>();
    has_T = true;
  };
  h["q_imu_cam_xyzw"] = [&](const YAML::Node& v) {
    if (!v.IsSequence() || v.size() != 4) r.fail(v, "camera.q_imu_cam_xyzw", "expected [x, y, z, w]");
    Eigen::Quaterniond q(
        r.scalar<double>(v[3], "camera.q_imu_cam_xyzw"), r.scalar<double>(v[0], "camera.q_imu_cam_xyzw"),
        r.scalar<double>(v[1], "camera.q_imu_cam_xyzw"), r.scalar<double>(v[2], "camera.q_imu_cam_xyzw"));
    if (std::abs(q.norm() - 1.0) > 1e-6) r.fail(v, "camera.q_imu_cam_xyzw", "quaternion is not unit norm");
    c.R_imu_cam = q.normalized().toRotationMatrix();
    has_q = true;
  };
  h["p_imu_cam_m"] = [&](const YAML::Node& v) { c.p_imu_cam_m = r.vec3(v, "camera.p_imu_cam_m"); };
  h["offset_steps"] = [&](const YAML::Node& v) {
    if (!v.IsSequence()) r.fail(v, "camera.offset_steps", "expected a list of {at_s, step_s}");
    c.offset_steps.clear();
    for (const auto& item : v) {
      OffsetStepSpec st;
      r.each_key(
          item, "camera.offset_steps",
          {{"at_s", [&](const YAML::Node& x) { st.at_s = r.scalar<double>(x, "camera.offset_steps.at_s"); }},
           {"step_s", [&](const YAML::Node& x) { st.step_s = r.scalar<double>(x, "camera.offset_steps.step_s"); }}});
      c.offset_steps.push_back(st);
    }
  };
  r.each_key(n, "camera", h);
  if (has_T && has_q) r.fail(n, "camera.q_imu_cam_xyzw", "give either T_imu_cam or q_imu_cam_xyzw, not both");
}

void read_trajectory_world(const Reader& r, const YAML::Node& n, TrajectoryWorldConfig& c) {
  r.each_key(
      n, "trajectory_world",
      {{"rotation_rad", [&](const YAML::Node& v) { c.rotation_rad = r.vec3(v, "trajectory_world.rotation_rad"); }},
       {"p_traj_world_m",
        [&](const YAML::Node& v) { c.p_traj_world_m = r.vec3(v, "trajectory_world.p_traj_world_m"); }},
       {"scale", [&](const YAML::Node& v) { c.scale = r.scalar<double>(v, "trajectory_world.scale"); }}});
}

}  // namespace

SimConfig load_sim_config(const std::string& yaml_path) { return load_sim_config(yaml_path, ""); }

SimConfig load_sim_config(const std::string& yaml_path, const std::string& preset_override) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(yaml_path);
  } catch (const YAML::BadFile&) {
    throw InputError(yaml_path, 0, "", "cannot open config file");
  } catch (const YAML::Exception& e) {
    throw InputError(yaml_path, static_cast<size_t>(e.mark.line + 1), "", "YAML syntax error: " + e.msg);
  }
  const Reader r(yaml_path);
  if (!root.IsMap()) throw InputError(yaml_path, 0, "", "expected a YAML mapping at the top level");

  // Missing required keys are reported together.
  std::string missing;
  if (!root["duration_s"]) missing += "duration_s";
  if (preset_override.empty() && !root["preset"]) missing += std::string(missing.empty() ? "" : ", ") + "preset";
  if (!missing.empty()) throw InputError(yaml_path, 0, missing, "missing required key(s)");

  std::string name = preset_override;
  if (name.empty()) name = r.scalar<std::string>(root["preset"], "preset");
  SimConfig c;
  try {
    c = preset(name);
  } catch (const UsageError& e) {
    if (!preset_override.empty()) throw;
    r.fail(root["preset"], "preset", e.what());
  }

  r.each_key(root, "",
             {{"preset", [](const YAML::Node&) {}},
              {"seed", [&](const YAML::Node& v) { c.seed = r.scalar<uint64_t>(v, "seed"); }},
              {"duration_s", [&](const YAML::Node& v) { c.duration_s = r.scalar<double>(v, "duration_s"); }},
              {"gravity_mps2", [&](const YAML::Node& v) { c.gravity_mps2 = r.scalar<double>(v, "gravity_mps2"); }},
              {"motion", [&](const YAML::Node& v) { read_motion(r, v, c.motion); }},
              {"imu", [&](const YAML::Node& v) { read_imu(r, v, c.imu); }},
              {"camera", [&](const YAML::Node& v) { read_camera(r, v, c.camera); }},
              {"trajectory_world", [&](const YAML::Node& v) { read_trajectory_world(r, v, c.trajectory_world); }}});
  if (c.motion.preset == "single-axis") align_rotation_to_axis(c.motion);
  validate(c, yaml_path);
  return c;
}

}  // namespace camimu::sim
