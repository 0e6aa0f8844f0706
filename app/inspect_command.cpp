// camimu inspect: reads the inputs (guessing their layout when no format is given), summarises
// them, and ranks the plausible readings of the files by how well the data fits each
// (pipeline/readings.hpp), with the config lines for the best one. Exit 0 when the reading as
// given ranks first, 3 when another reading fits better or none fits, 2 on an input error.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <sstream>

#include <fmt/format.h>

#include "camimu/core/log.hpp"
#include "camimu/io/imu_csv.hpp"
#include "camimu/io/imu_streams.hpp"
#include "camimu/io/parse_util.hpp"
#include "camimu/io/recording.hpp"
#include "camimu/io/ros_messages.hpp"
#include "camimu/io/sniff.hpp"
#include "camimu/io/trajectory_reader.hpp"
#include "camimu/pipeline/calibrate.hpp"
#include "camimu/pipeline/calibrate_options.hpp"
#include "camimu/pipeline/readings.hpp"
#include "commands.hpp"
#include "input_options.hpp"

namespace camimu::app {
namespace {

std::string delimiter_value(char d) { return d == ' ' ? "space" : d == '\t' ? "tab" : std::string("'") + d + "'"; }

// Dotted config lines ("trajectory.rotation: R_cam_world") as nested YAML, in first-seen order;
// a later line for the same key replaces the earlier one.
std::string nested_yaml(const std::vector<std::string>& lines) {
  std::vector<std::string> sections;
  std::map<std::string, std::vector<std::pair<std::string, std::string>>> keys;
  std::vector<std::string> comments, top;
  for (const std::string& block : lines) {
    std::istringstream in(block);
    std::string line;
    while (std::getline(in, line)) {
      if (line.rfind('#', 0) == 0) {
        comments.push_back(line);
        continue;
      }
      const size_t dot = line.find('.'), colon = line.find(": ");
      if (colon == std::string::npos) continue;
      if (dot == std::string::npos || dot > colon) {  // a top-level key ("scale: free")
        top.push_back(line);
        continue;
      }
      const std::string section = line.substr(0, dot), key = line.substr(dot + 1, colon - dot - 1),
                        value = line.substr(colon + 2);
      if (!keys.count(section)) sections.push_back(section);
      auto& kv = keys[section];
      bool replaced = false;
      for (auto& [k, v] : kv)
        if (k == key) v = value, replaced = true;
      if (!replaced) kv.emplace_back(key, value);
    }
  }
  std::string out;
  for (const std::string& c : comments) out += "  " + c + "\n";
  for (const std::string& s : sections) {
    out += "  " + s + ":\n";
    // "gyro.unit" inside imu: one more level, written as one flow map per sub-section.
    std::vector<std::string> subs;
    std::map<std::string, std::string> flow;
    for (const auto& [k, v] : keys[s]) {
      const size_t dot = k.find('.');
      if (dot == std::string::npos) {
        out += "    " + k + ": " + v + "\n";
        continue;
      }
      const std::string sub = k.substr(0, dot);
      if (!flow.count(sub)) subs.push_back(sub);
      flow[sub] += (flow[sub].empty() ? "" : ", ") + k.substr(dot + 1) + ": " + v;
    }
    for (const std::string& sub : subs) out += "    " + sub + ": {" + flow[sub] + "}\n";
  }
  for (const std::string& t : top) out += "  " + t + "\n";
  return out;
}

std::string stats_line(const StreamStats& s) {
  return fmt::format("{} samples, {:.1f} Hz, jitter {:.3g} ms, longest step {:.3g} s, {} gap(s)", s.count, s.rate_hz,
                     1e3 * s.jitter_s, s.longest_step_s, s.gaps);
}

// `camimu inspect run.mcap`: the topics with type, count and rate, which of them can be an IMU
// or a trajectory source, the frame pairs of /tf topics, and a command line for the first pair.
// Exit 0 when the recording holds both an IMU and a pose topic, 3 otherwise.
int inspect_recording(const std::string& path) {
  const std::vector<RecordingTopic> topics = recording_topics(path);
  std::printf("%s: %s, %zu topic(s)\n", path.c_str(), recording_kind_name(recording_kind(path)), topics.size());
  std::printf("  %-36s %-44s %9s %10s  %s\n", "topic", "type", "messages", "rate [Hz]", "use");
  const auto& pose_types = ros_pose_types();
  std::string imu_topic, pose_topic, tf_frames;
  for (const RecordingTopic& t : topics) {
    const std::string type = ros_type_name(t.type);
    const double span_s = 1e-9 * static_cast<double>(t.last_ns - t.first_ns);
    const double rate = t.count > 1 && span_s > 0 ? static_cast<double>(t.count - 1) / span_s : 0.0;
    std::string use = "-";
    if (t.encoding == MessageEncoding::other) use = "- (not a ROS encoding)";
    else if (type == "sensor_msgs/Imu") use = "IMU (--imu " + path + ":" + t.name + ")";
    else if (std::find(pose_types.begin(), pose_types.end(), type) != pose_types.end())
      use = "poses (--trajectory " + path + ":" + t.name +
            (type == "tf2_msgs/TFMessage" ? " --tf-frames PARENT,CHILD)" : ")");
    std::printf("  %-36s %-44s %9llu %10.2f  %s\n", t.name.c_str(), t.type.c_str(),
                static_cast<unsigned long long>(t.count), rate, use.c_str());
    if (use.rfind("IMU", 0) == 0 && imu_topic.empty()) imu_topic = t.name;
    if (use.rfind("poses", 0) == 0 && type != "tf2_msgs/TFMessage" && pose_topic.empty()) pose_topic = t.name;
    if (type == "tf2_msgs/TFMessage" && t.encoding != MessageEncoding::other) {
      // Which transforms the topic carries, with counts: the trajectory is one of them. A pair
      // whose transform never changes (a static mount, a map -> odom identity) is no trajectory.
      struct PairStats {
        size_t count = 0;
        bool moves = false;
        Eigen::Quaterniond q0;
        Eigen::Vector3d p0;
      };
      std::map<std::pair<std::string, std::string>, PairStats> pairs;
      read_topic_messages(path, t.name, [&](const RecordingTopic& topic, const RecordedMessage& m) {
        try {
          for (const RosPose& p : decode_ros_poses(type, m.data, m.size, topic.encoding)) {
            PairStats& s = pairs[{p.header.frame_id, p.child_frame_id}];
            const Eigen::Quaterniond q(p.qw, p.qx, p.qy, p.qz);
            if (s.count++ == 0) {
              s.q0 = q, s.p0 = p.position;
            } else if (!s.moves) {
              // Changes of 1e-9 (rad, or the position's unit) are the rounding of a fixed value.
              s.moves = (p.position - s.p0).norm() > 1e-9 ||
                        std::abs(std::abs(q.dot(s.q0)) - q.norm() * s.q0.norm()) > 1e-12 * (1 + q.squaredNorm());
            }
          }
        } catch (const MessageDecodeError&) {}
      });
      size_t best_count = 0;
      for (const auto& [pc, st] : pairs) {
        std::printf("      %s -> %s: %zu transforms%s  (--tf-frames %s,%s)\n", pc.first.c_str(), pc.second.c_str(),
                    st.count, st.moves ? "" : ", static", pc.first.c_str(), pc.second.c_str());
        if (pose_topic.empty() && st.moves && st.count > best_count)
          tf_frames = pc.first + "," + pc.second, best_count = st.count;
      }
      if (pose_topic.empty() && !tf_frames.empty()) pose_topic = t.name;
    }
  }
  if (imu_topic.empty() || pose_topic.empty()) {
    std::printf("\n%s\n", imu_topic.empty() ? "no sensor_msgs/Imu topic: camimu needs one for the IMU"
                                            : "no pose topic (PoseStamped, PoseWithCovarianceStamped, "
                                              "TransformStamped, Odometry or TFMessage with a moving frame pair): "
                                              "camimu needs one");
    return kExitUntrustworthy;
  }
  std::printf(
      "\nto calibrate (the result is the pose topic's frame in the IMU frame: check that it is the camera's, "
      "or read the result as that frame's):\n"
      "  camimu calibrate --imu %s --trajectory %s%s --output-dir out\n",
      shell_word(path + ":" + imu_topic).c_str(), shell_word(path + ":" + pose_topic).c_str(),
      tf_frames.empty() ? "" : (" --tf-frames " + shell_word(tf_frames)).c_str());
  return kExitOk;
}

struct InspectArgs {
  InputArgs input;
  std::string recording;
  std::optional<double> time_offset_window_s;
  bool no_position_fit = false;
};

// A delimiter as a flag's value (--imu-delimiter).
std::string delimiter_flag(char d) { return d == ' ' ? "space" : d == '\t' ? "tab" : std::string(1, d); }

std::string time_unit_text(TimeUnit u) { return std::string(io_detail::time_unit_name(u)); }

// The one-file IMU layout guessed from its first lines: printed, applied to `config`, appended
// to `layout_lines` as config lines and to `flags` as flags.
void guess_imu_layout(const InputArgs& input, CalibrateConfig& config, FlagList& flags,
                      std::vector<std::string>& layout_lines) {
  SniffedImu s = sniff_imu(config.imu_path);
  if (!input.imu_time_unit.empty()) s.format.time_unit = config.imu_format.time_unit;
  set_imu_format(s.name, config);
  config.imu_format.delimiter = s.format.delimiter;
  config.imu_format.time_unit = s.format.time_unit;
  config.imu_format.col_t = s.format.col_t;  // the header's column names, when it gives them
  std::copy(s.format.col_gyro, s.format.col_gyro + 3, config.imu_format.col_gyro);
  std::copy(s.format.col_accel, s.format.col_accel + 3, config.imu_format.col_accel);
  std::printf("IMU layout (guessed): %s\n", s.description.c_str());
  layout_lines.push_back("imu.format: " + s.name);
  flags.set("--imu-format", s.name);
  if (s.name == "generic") {
    layout_lines.push_back("imu.delimiter: " + delimiter_value(s.format.delimiter));
    flags.set("--imu-delimiter", delimiter_flag(s.format.delimiter));
  }
  if (s.name == "generic" || (s.name == "euroc" && s.format.time_unit != TimeUnit::ns)) {
    layout_lines.push_back("imu.time_unit: " + time_unit_text(s.format.time_unit));
    flags.set("--imu-time-unit", time_unit_text(s.format.time_unit));
  }
  const ImuFormat& f = s.format;
  const ImuFormat plain;
  if (s.name == "generic" && (f.col_t != plain.col_t || !std::equal(f.col_gyro, f.col_gyro + 3, plain.col_gyro) ||
                              !std::equal(f.col_accel, f.col_accel + 3, plain.col_accel))) {
    layout_lines.push_back(fmt::format("imu.columns: {{t: {}, gyro: [{}, {}, {}], accel: [{}, {}, {}]}}", f.col_t,
                                       f.col_gyro[0], f.col_gyro[1], f.col_gyro[2], f.col_accel[0], f.col_accel[1],
                                       f.col_accel[2]));
    flags.set("--imu-columns", fmt::format("{},{},{},{},{},{},{}", f.col_t, f.col_gyro[0], f.col_gyro[1], f.col_gyro[2],
                                           f.col_accel[0], f.col_accel[1], f.col_accel[2]));
  }
}

// The time units of the two IMU files (gyro, accel), the same way.
void guess_imu_streams(const InputArgs& input, CalibrateConfig& config, FlagList& flags,
                       std::vector<std::string>& layout_lines) {
  ImuFormat& f = config.imu_format;
  if (input.imu_time_unit.empty()) {
    f.gyro_stream.time_unit = sniff_stream_time_unit(config.gyro_path);
    f.accel_stream.time_unit = sniff_stream_time_unit(config.accel_path);
  }
  std::printf("IMU layout (guessed): two files t x y z, time in %s / %s\n",
              time_unit_text(f.gyro_stream.time_unit).c_str(), time_unit_text(f.accel_stream.time_unit).c_str());
  layout_lines.push_back("imu.gyro.path: " + config.gyro_path);
  layout_lines.push_back("imu.gyro.time_unit: " + time_unit_text(f.gyro_stream.time_unit));
  layout_lines.push_back("imu.accel.path: " + config.accel_path);
  layout_lines.push_back("imu.accel.time_unit: " + time_unit_text(f.accel_stream.time_unit));
  if (f.gyro_stream.time_unit == f.accel_stream.time_unit)
    flags.set("--imu-time-unit", time_unit_text(f.gyro_stream.time_unit));
  else std::printf("(the two files' stamps are in different units: --imu-time-unit sets both; use the config)\n");
}

// The trajectory layout, the same way; the configured rotation and position meanings stay.
void guess_trajectory_layout(const InputArgs& input, CalibrateConfig& config, FlagList& flags,
                             std::vector<std::string>& layout_lines) {
  SniffedTrajectory s = sniff_trajectory(config.trajectory_path);
  if (!input.trajectory_time_unit.empty()) s.format.time_unit = config.trajectory_format.time_unit;
  const PoseRotation rotation = config.trajectory_format.rotation;
  const PosePosition position = config.trajectory_format.position;
  set_trajectory_format(s.name, config);
  TrajectoryFormat& f = config.trajectory_format;
  f.delimiter = s.format.delimiter;
  f.time_unit = s.format.time_unit;
  f.col_t = s.format.col_t;
  std::copy(s.format.col_p, s.format.col_p + 3, f.col_p);
  std::copy(s.format.col_q, s.format.col_q + 4, f.col_q);
  f.rotation = rotation, f.position = position;
  std::printf("trajectory layout (guessed): %s\n", s.description.c_str());
  layout_lines.push_back("trajectory.format: " + s.name);
  flags.set("--trajectory-format", s.name);
  if (s.name == "generic") {
    layout_lines.push_back("trajectory.delimiter: " + delimiter_value(f.delimiter));
    flags.set("--trajectory-delimiter", delimiter_flag(f.delimiter));
  }
  if (s.name == "generic" || (s.name == "tum" && f.time_unit != TimeUnit::s)) {
    layout_lines.push_back("trajectory.time_unit: " + time_unit_text(f.time_unit));
    flags.set("--trajectory-time-unit", time_unit_text(f.time_unit));
  }
  if (s.name == "generic") {
    layout_lines.push_back(
        fmt::format("trajectory.columns: {{t: {}, position: [{}, {}, {}], quaternion_xyzw: [{}, {}, {}, {}]}}", f.col_t,
                    f.col_p[0], f.col_p[1], f.col_p[2], f.col_q[0], f.col_q[1], f.col_q[2], f.col_q[3]));
    flags.set("--trajectory-columns", fmt::format("{},{},{},{},{},{},{},{}", f.col_t, f.col_p[0], f.col_p[1],
                                                  f.col_p[2], f.col_q[0], f.col_q[1], f.col_q[2], f.col_q[3]));
  }
}

// Without a config or a format, the layouts are guessed from the files' first lines: printed,
// applied to `config`, and returned as config lines for the advice; `flags` gets the same as
// command-line flags.
std::vector<std::string> guess_layouts(const InputArgs& input, CalibrateConfig& config, FlagList& flags) {
  std::vector<std::string> layout_lines;  // the guessed layout, as config lines
  if (!input.config.empty()) return layout_lines;
  // A flag the user gave wins over the guess (a column map or delimiter flag: no guess at all).
  if (input.imu_format.empty() && input.imu_columns.empty() && input.imu_delimiter.empty() &&
      !config.imu_path.empty() && config.imu_format.topic.name.empty())
    guess_imu_layout(input, config, flags, layout_lines);
  if (!config.gyro_path.empty()) guess_imu_streams(input, config, flags, layout_lines);
  if (input.trajectory_format.empty() && input.trajectory_columns.empty() && input.trajectory_delimiter.empty() &&
      config.trajectory_format.topic.name.empty())
    guess_trajectory_layout(input, config, flags, layout_lines);
  return layout_lines;
}

// Reads the inputs and prints one timing line per IMU stream and one for the trajectory.
std::pair<ImuSeries, Trajectory> read_and_describe(const CalibrateConfig& config) {
  const ImuSeries imu = read_imu_input(config);
  const Trajectory traj = read_trajectory_input(config);
  // The readers' warnings, once (the readers do not log them).
  for (const std::string& w : imu.warnings) log::warn(imu.path + ": " + w);
  for (const std::string& w : traj.warnings) log::warn(traj.path + ": " + w);
  for (const StreamStats& s : imu.streams)
    std::printf("%s: %s: %s\n", s.name.c_str(), s.path.c_str(), stats_line(s).c_str());
  {
    std::vector<int64_t> t(traj.poses.size());
    for (size_t i = 0; i < t.size(); ++i) t[i] = traj.poses[i].t_ns;
    const double span_s = t.size() > 1 ? 1e-9 * static_cast<double>(t.back() - t.front()) : 0;
    std::printf("trajectory: %s: %zu poses over %.1f s (%.1f Hz mean)\n", traj.path.c_str(), t.size(), span_s,
                span_s > 0 ? static_cast<double>(t.size() - 1) / span_s : 0.0);
  }
  return {imu, traj};
}

// The readings ranked by fit, the best one's config and flags; the exit code.
int print_readings(const ReadingReport& report, const std::vector<std::string>& layout_lines, FlagList flags) {
  std::printf(
      "\nreadings, best first (rotation fit: median gyro-camera residual / rotation over the acceptance "
      "windows, limit %s;\nstep-2 fit: scale / sigma(scale) of a free-scale solve, how much of the accelerometer the "
      "motion "
      "explains, and the rms position residual):\n",
      "15 % beyond noise");
  std::printf("  %-4s %-22s %-18s %s\n", "rank", "rotation fit", "step-2 fit", "reading");
  bool any_screened = false;
  for (size_t k = 0; k < report.ranked.size(); ++k) {
    const Reading& r = report.ranked[k];
    const std::string rot =
        std::isfinite(r.rotation_residual_ratio)
            ? fmt::format("{:>6.2f} % {}", 100 * r.rotation_residual_ratio, r.rotation_agrees ? "agrees" : "disagrees")
            : std::string("no fit");
    // A reading the short screen ruled out (pipeline/readings.hpp) is marked with its screen.
    const bool screened = r.position_note.rfind("screened", 0) == 0;
    any_screened = any_screened || screened;
    const std::string pos = r.scale_significance
                                ? fmt::format("{:>6.1f} ({:.3g} mm){}", *r.scale_significance,
                                              1e3 * r.position_rms_m.value_or(NAN), screened ? "*" : "")
                            : !r.position_note.empty() ? std::string(screened ? "no scale*" : "failed")
                                                       : std::string("-");
    std::printf("  %-4zu %-22s %-18s %s%s\n", k + 1, rot.c_str(), pos.c_str(),
                r.what.empty() ? "as given" : r.what.c_str(), r.as_configured ? "  [as given]" : "");
  }
  if (any_screened)
    std::printf("  * over the first seconds only (the screen): the first reading fits at least 3 times better\n");
  for (const std::string& n : report.notes) std::printf("%s\n", n.c_str());

  if (report.ranked.empty() || !report.ranked.front().rotation_agrees) {
    std::printf("\nno reading fits: %s\n", reading_advice(report).c_str());
    return kExitUntrustworthy;
  }
  const Reading& best = report.ranked.front();
  std::vector<std::string> lines = layout_lines;
  lines.insert(lines.end(), best.config_lines.begin(), best.config_lines.end());
  std::printf("\n%s: %s\n", best.as_configured ? "the files read as given fit best" : "the files fit best read as",
              best.what.c_str());
  if (!lines.empty()) std::printf("config:\n%s", nested_yaml(lines).c_str());
  if (!best.flags.empty()) {
    std::string f;
    for (const std::string& x : best.flags) f += " " + x;
    std::printf("flags:%s\n", f.c_str());
  }
  // The whole command line: the inputs as given, the layout guessed, the reading's flags.
  for (const std::string& x : best.flags) flags.set(x);
  std::printf("to calibrate so:\n  camimu calibrate%s --output-dir out\n", flags.text().c_str());
  return report.configured_is_best ? kExitOk : kExitUntrustworthy;
}

}  // namespace

Command add_inspect_command(CLI::App& app) {
  auto args = std::make_shared<InspectArgs>();
  CLI::App* sub = app.add_subcommand(
      "inspect", "Summarise the inputs and rank the readings of them (quaternion order, pose direction, units) by fit");
  sub->footer(
      "Without a format (and without --config) the layout is guessed from the files' first lines.\n"
      "Ranks how well gyro and camera agree under each reading of the files: the quaternion's order\n"
      "and direction, the position's meaning (by the step-2 fit), swapped gyro/accel columns, gyro\n"
      "deg/s vs rad/s, time units off by 10^3; and prints the config for the best reading.\n"
      "Exit codes: 0 the reading as given ranks first, 2 input error, 3 another reading fits better\n"
      "(or none fits).");
  sub->add_option("recording", args->recording,
                  "A ROS 1 .bag, .mcap or ROS 2 .db3 (or bag folder): list its topics and the ones to calibrate from");
  add_input_options(sub, args->input);
  // calibrate's --time-offset-window (pipeline/calibrate_options.hpp), the one number inspect takes.
  const NumberOption* window = &*std::find_if(kNumberOptions.begin(), kNumberOptions.end(), [](const NumberOption& o) {
    return std::string_view(o.yaml_map) == "time_offset" && std::string_view(o.key) == "search_window_s";
  });
  sub->add_option(window->flag, args->time_offset_window_s, window->help)->check(CLI::PositiveNumber);
  sub->add_flag("--no-position-fit", args->no_position_fit,
                "Judge by the rotations only (skips the two step-2 solves per tied reading)");

  auto run = [args, window]() -> int {
    if (!args->recording.empty()) return inspect_recording(args->recording);
    CalibrateConfig config = config_from(args->input);
    if (args->time_offset_window_s) window->set(config, *args->time_offset_window_s);
    validate_calibrate_config(config, false);
    FlagList flags = given_input_flags(args->input);
    if (args->time_offset_window_s) {
      flags.set(window->flag, fmt::format("{:g}", *args->time_offset_window_s));
    }
    const std::vector<std::string> layout_lines = guess_layouts(args->input, config, flags);
    const auto [imu, traj] = read_and_describe(config);
    return print_readings(rank_readings(imu, traj, config, !args->no_position_fit), layout_lines, flags);
  };
  return {sub, run};
}

}  // namespace camimu::app
