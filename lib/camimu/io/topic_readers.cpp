#include "camimu/io/topic_readers.hpp"

#include <algorithm>
#include <filesystem>
#include <map>
#include <set>

#include "camimu/core/errors.hpp"
#include "camimu/io/imu_checks.hpp"
#include "camimu/io/parse_util.hpp"
#include "camimu/io/pose_parts.hpp"
#include "camimu/io/recording.hpp"
#include "camimu/io/ros_messages.hpp"

namespace camimu {
namespace {
using namespace io_detail;

const char* stamp_name(StampSource s) { return s == StampSource::header ? "header" : "receive"; }

// "file: topic /imu0, message 12 (offset 3456): <what>".
[[noreturn]] void throw_message_error(const std::string& path, const std::string& topic, size_t index, uint64_t offset,
                                      const std::string& what) {
  throw InputError(path + ": topic " + topic + ", message " + std::to_string(index + 1) + " (offset " +
                   std::to_string(offset) + "): " + what);
}

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

// Sorts items by t_ns (stable: file order among equal stamps) and keeps the later of each repeated
// stamp; returns how many were dropped.
template <class T>
size_t sort_and_dedupe(std::vector<T>& items) {
  const auto before = [](const T& a, const T& b) { return a.t_ns < b.t_ns; };
  // Usually already strictly increasing (the sort was half the read time of a 1 h IMU topic).
  if (std::adjacent_find(items.begin(), items.end(), [](const T& a, const T& b) { return a.t_ns >= b.t_ns; }) ==
      items.end())
    return 0;
  std::stable_sort(items.begin(), items.end(), before);
  size_t kept = 0;
  for (size_t i = 0; i < items.size(); ++i) {
    if (kept > 0 && items[kept - 1].t_ns == items[i].t_ns) items[kept - 1] = std::move(items[i]);
    else items[kept++] = std::move(items[i]);
  }
  const size_t dropped = items.size() - kept;
  items.resize(kept);
  return dropped;
}

void require_topic(const TopicSelection& topic, const std::string& path) {
  if (topic.name.empty()) throw InputError(path, 0, "topic", "no topic given for a recording");
}

TopicSource source_of(const RecordingTopic& t, const std::string& path, StampSource stamp) {
  TopicSource s;
  s.topic = t.name;
  s.type = ros_type_name(t.type);
  s.container = recording_kind_name(recording_kind(path));
  s.stamp = stamp_name(stamp);
  s.messages = t.count;
  return s;
}

void check_readable(const RecordingTopic& t, const std::string& path) {
  if (t.encoding == MessageEncoding::other)
    throw InputError(path, 0, "topic",
                     "topic " + t.name + " is not in the ROS 1 or CDR encoding; camimu reads ROS messages only");
}

}  // namespace

std::pair<std::string, std::string> split_topic_spec(const std::string& spec) {
  std::error_code ec;
  for (size_t k = spec.find(":/"); k != std::string::npos; k = spec.find(":/", k + 1)) {
    const std::string file = spec.substr(0, k);
    if (!file.empty() && std::filesystem::exists(file, ec)) return {file, spec.substr(k + 1)};
  }
  return {spec, ""};
}

ImuSeries read_imu_topic(const std::string& path, const ImuFormat& format) {
  const TopicSelection& sel = format.topic;
  require_topic(sel, path);
  if (!(format.max_gap_periods > 1.0)) throw InputError(path, 0, "max_gap_periods", "must be > 1");
  ImuSeries series;
  series.path = path + ":" + sel.name;
  std::set<std::string> frame_ids;
  std::string last_frame_id;
  size_t index = 0;
  const RecordingTopic t =
      read_topic_messages(path, sel.name, [&](const RecordingTopic& topic, const RecordedMessage& m) {
        if (index == 0) {
          check_readable(topic, path);
          if (ros_type_name(topic.type) != "sensor_msgs/Imu")
            throw InputError(
                path, 0, "topic",
                "topic " + topic.name + " holds " + topic.type + " messages; an IMU topic must be sensor_msgs/Imu");
        }
        RosImu msg;
        try {
          msg = decode_ros_imu(m.data, m.size, topic.encoding);
        } catch (const MessageDecodeError& e) {
          throw_message_error(path, topic.name, index, m.offset, e.what());
        }
        ImuSample s;
        s.t_ns = sel.stamp == StampSource::header ? msg.header.stamp_ns : m.receive_time_ns;
        s.gyro_radps = msg.angular_velocity;
        s.accel_mps2 = msg.linear_acceleration;
        if (!s.gyro_radps.allFinite() || !s.accel_mps2.allFinite())
          throw_message_error(path, topic.name, index, m.offset,
                              "angular_velocity or linear_acceleration is NaN or Inf");
        series.samples.push_back(s);
        if (frame_ids.empty() || msg.header.frame_id != last_frame_id) {
          frame_ids.insert(msg.header.frame_id);
          last_frame_id = msg.header.frame_id;
        }
        ++index;
      });
  const size_t repeated = sort_and_dedupe(series.samples);
  if (repeated > 0)
    add_imu_warning(series, std::to_string(repeated) + " message(s) repeated an earlier " + stamp_name(sel.stamp) +
                                " stamp; the later message of each was kept");
  series.source = source_of(t, path, sel.stamp);
  series.source.frame_id = join({frame_ids.begin(), frame_ids.end()});
  if (frame_ids.size() > 1)
    add_imu_warning(series, "messages carry several frame ids (" + series.source.frame_id + ")");

  const int64_t median_step = median_step_ns_of(series.samples, [](const ImuSample& x) { return x.t_ns; });
  // Warnings name samples by their message number after sorting.
  const SampleLine line_of = [](size_t i) { return i + 1; };
  check_imu_series(series, line_of, format, median_step, true);
  series.streams.push_back(stream_stats("imu", series.path, series.samples, format.max_gap_periods));
  return series;
}

namespace {

// A pose as the messages gave it, before the conventions apply.
struct RawPose {
  int64_t t_ns;
  size_t index;  // message number, for messages
  Eigen::Quaterniond q;
  Eigen::Vector3d p;
};

// The poses of a pose topic: for TFMessage (and where frames are named) only those of the named
// frame pair; every frame pair seen, with counts, for messages.
struct TopicPoses {
  std::vector<RawPose> raw;
  std::map<std::pair<std::string, std::string>, size_t> pairs;
  bool is_tf = false;
  RecordingTopic topic;
};

void check_pose_type(const RecordingTopic& topic, const std::string& path) {
  check_readable(topic, path);
  const auto& types = ros_pose_types();
  const std::string type = ros_type_name(topic.type);
  if (std::find(types.begin(), types.end(), type) == types.end())
    throw InputError(
        path, 0, "topic",
        "topic " + topic.name + " holds " + topic.type + " messages; a trajectory topic must be one of " + join(types));
}

TopicPoses read_topic_poses(const std::string& path, const TopicSelection& sel) {
  const bool frames_given = !sel.parent_frame.empty() || !sel.child_frame.empty();
  TopicPoses out;
  size_t index = 0;
  out.topic = read_topic_messages(path, sel.name, [&](const RecordingTopic& topic, const RecordedMessage& m) {
    const std::string type = ros_type_name(topic.type);
    if (index == 0) {
      check_pose_type(topic, path);
      out.is_tf = type == "tf2_msgs/TFMessage";
    }
    std::vector<RosPose> poses;
    try {
      poses = decode_ros_poses(type, m.data, m.size, topic.encoding);
    } catch (const MessageDecodeError& e) {
      throw_message_error(path, topic.name, index, m.offset, e.what());
    }
    for (const RosPose& p : poses) {
      ++out.pairs[{p.header.frame_id, p.child_frame_id}];
      if (frames_given &&
          (p.header.frame_id != sel.parent_frame || (!p.child_frame_id.empty() && p.child_frame_id != sel.child_frame)))
        continue;
      const int64_t t_ns = sel.stamp == StampSource::header ? p.header.stamp_ns : m.receive_time_ns;
      const Eigen::Quaterniond q(p.qw, p.qx, p.qy, p.qz);
      if (!q.coeffs().allFinite() || !p.position.allFinite())
        throw_message_error(path, topic.name, index, m.offset, "position or orientation is NaN or Inf");
      out.raw.push_back({t_ns, index, q, p.position});
    }
    ++index;
  });
  return out;
}

}  // namespace

Trajectory read_trajectory_topic(const std::string& path, const TrajectoryFormat& format) {
  const TopicSelection& sel = format.topic;
  require_topic(sel, path);
  const bool frames_given = !sel.parent_frame.empty() || !sel.child_frame.empty();
  TopicPoses in = read_topic_poses(path, sel);
  std::string pair_list;
  for (const auto& [pc, n] : in.pairs)
    pair_list += "\n  " + pc.first + (pc.second.empty() ? "" : " -> " + pc.second) + "  (" + std::to_string(n) + ")";
  // A TFMessage topic carries many transforms; which one is the trajectory must be said. The
  // topic is read whole first, so the error can list the frame pairs it holds.
  if (in.is_tf && (sel.parent_frame.empty() || sel.child_frame.empty()))
    throw InputError(path, 0, "topic",
                     "topic " + sel.name +
                         " is tf2_msgs/TFMessage: name the transform with parent and child frames "
                         "(--tf-frames PARENT,CHILD or trajectory.parent_frame / child_frame); its frame pairs are:" +
                         pair_list);
  if (in.raw.empty())
    throw InputError(path, 0, "topic",
                     "topic " + sel.name + " has no pose from '" + sel.parent_frame + "' to '" + sel.child_frame +
                         "'; its frame pairs are:" + pair_list);
  Trajectory traj;
  traj.path = path + ":" + sel.name;
  const size_t repeated = sort_and_dedupe(in.raw);
  NormStats norms;
  traj.poses.reserve(in.raw.size());
  for (const RawPose& r : in.raw) {
    StampedPose pose = pose_from_parts(r.t_ns, r.q, r.p, false, format, traj.path, r.index + 1, norms);
    make_sign_continuous(traj.poses.empty() ? nullptr : &traj.poses.back(), pose);
    traj.poses.push_back(pose);
  }
  traj.source = source_of(in.topic, path, sel.stamp);
  if (in.pairs.size() == 1 || frames_given) {
    traj.source.frame_id = frames_given ? sel.parent_frame : in.pairs.begin()->first.first;
    traj.source.child_frame_id = frames_given ? sel.child_frame : in.pairs.begin()->first.second;
  }
  const auto warn = [&traj](const std::string& w) { traj.warnings.push_back(w); };  // not logged (imu_checks.cpp)
  if (repeated > 0)
    warn(std::to_string(repeated) + " pose(s) repeated an earlier " + stamp_name(sel.stamp) +
         " stamp; the later pose of each was kept");
  if (in.pairs.size() > 1 && !frames_given && !in.is_tf)
    warn("poses come in several frame pairs; name one with parent/child frames:" + pair_list);
  const std::string norm = norm_warning(norms, "message");
  if (!norm.empty()) warn(norm);
  return traj;
}

}  // namespace camimu
