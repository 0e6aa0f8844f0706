#include "camimu/io/recording.hpp"

#include <cstring>
#include <filesystem>
#include <fstream>

#include "camimu/core/errors.hpp"

namespace camimu {
namespace {

namespace fs = std::filesystem;

// A ROS 2 bag is a folder (metadata.yaml plus one or more storage files): read its one .mcap or
// .db3 file. A bag split into several files is refused with the list, to be named one by one.
std::string storage_file(const std::string& path) {
  std::error_code ec;
  if (!fs::is_directory(path, ec)) return path;
  std::vector<std::string> found;
  for (const auto& e : fs::directory_iterator(path, ec)) {
    const std::string ext = e.path().extension().string();
    if (ext == ".mcap" || ext == ".db3") found.push_back(e.path().string());
  }
  if (found.size() == 1) return found[0];
  if (found.empty()) throw InputError(path, 0, "", "is a folder with no .mcap or .db3 file in it");
  std::string list;
  for (const auto& f : found) list += "\n  " + f;
  throw InputError(path, 0, "", "is a ROS 2 bag split into several files; name one of them:" + list);
}

std::string topic_list(const std::vector<RecordingTopic>& topics) {
  std::string s;
  for (const auto& t : topics) s += "\n  " + t.name + "  (" + t.type + ", " + std::to_string(t.count) + " messages)";
  return s.empty() ? " none" : s;
}

}  // namespace

RecordingKind recording_kind(const std::string& path) {
  const std::string file = storage_file(path);
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file, 0, "", "cannot open file");
  char magic[16] = {};
  in.read(magic, sizeof magic);
  const size_t n = static_cast<size_t>(in.gcount());
  const auto starts = [&](const char* m, size_t len) { return n >= len && std::memcmp(magic, m, len) == 0; };
  if (starts("#ROSBAG V2.0\n", 13)) return RecordingKind::ros1_bag;
  if (starts("\x89MCAP0\r\n", 8)) return RecordingKind::mcap;
  if (starts("SQLite format 3\0", 16)) return RecordingKind::ros2_db3;
  return RecordingKind::none;
}

const char* recording_kind_name(RecordingKind kind) {
  switch (kind) {
    case RecordingKind::ros1_bag: return "ROS 1 bag";
    case RecordingKind::mcap: return "MCAP";
    case RecordingKind::ros2_db3: return "ROS 2 db3";
    case RecordingKind::none: break;
  }
  return "not a recording";
}

std::vector<RecordingTopic> recording_topics(const std::string& path) {
  const std::string file = storage_file(path);
  switch (recording_kind(file)) {
    case RecordingKind::ros1_bag: return bag_topics(file);
    case RecordingKind::mcap: return mcap_topics(file);
    case RecordingKind::ros2_db3: return db3_topics(file);
    case RecordingKind::none: break;
  }
  throw InputError(file, 0, "",
                   "is not a recording camimu reads (a ROS 1 bag 2.0, an MCAP file or a ROS 2 db3 bag, told by "
                   "the first bytes)");
}

RecordingTopic read_topic_messages(const std::string& path, const std::string& topic, const TopicVisitor& visit_topic) {
  const std::string file = storage_file(path);
  RecordingTopic described;
  const MessageVisitor visit = [&](const RecordedMessage& m) { visit_topic(described, m); };
  bool found = false;
  switch (recording_kind(file)) {
    case RecordingKind::ros1_bag: found = read_bag_messages(file, topic, visit, described); break;
    case RecordingKind::mcap: found = read_mcap_messages(file, topic, visit, described); break;
    case RecordingKind::ros2_db3: found = read_db3_messages(file, topic, visit, described); break;
    case RecordingKind::none: recording_topics(file); break;  // throws the "not a recording" error
  }
  if (!found)
    throw InputError(file, 0, "topic",
                     "no messages on topic '" + topic + "'; the recording holds:" + topic_list(recording_topics(file)));
  return described;
}

}  // namespace camimu
