// Robot recordings read without ROS: ROS 1 bags (format 2.0), ROS 2 MCAP files and ROS 2 sqlite3
// (.db3) bags. This layer knows containers only: which topics a file holds and the raw serialized
// bytes of each message on one topic. io/ros_messages.hpp decodes the bytes.
//
// The kind is told by the file's first bytes, not its name: "#ROSBAG V2.0\n" (ROS 1),
// "\x89MCAP0\r\n" (MCAP), "SQLite format 3\0" (ROS 2 db3).
// Errors are InputError with the path and, for a damaged container, the byte offset of the bad
// record in the message ("run.bag: offset 123456: chunk ends past the end of the file").
#pragma once
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace camimu {

enum class RecordingKind { none, ros1_bag, mcap, ros2_db3 };

// How a topic's messages are serialized: ROS 1 (packed little-endian, strings without a
// terminator) or CDR (ROS 2: 4-byte encapsulation header, aligned fields, strings with one).
// `other`: an MCAP channel in another encoding (json, protobuf, ...), listed but not read.
enum class MessageEncoding { ros1, cdr, other };

struct RecordingTopic {
  std::string name;  // "/imu0"
  std::string type;  // as stored: "sensor_msgs/Imu" (ROS 1) or "sensor_msgs/msg/Imu"
  MessageEncoding encoding = MessageEncoding::cdr;
  uint64_t count = 0;                 // messages on the topic
  int64_t first_ns = 0, last_ns = 0;  // receive (log) times of its first and last message
};

struct RecordedMessage {
  int64_t receive_time_ns = 0;    // the recorder's time (ROS 1 record time, MCAP log_time, db3 timestamp)
  const uint8_t* data = nullptr;  // serialized message, valid during the visit only
  size_t size = 0;
  uint64_t offset = 0;  // byte offset of the message's record in the file, for messages
};

using MessageVisitor = std::function<void(const RecordedMessage&)>;

// RecordingKind::none for a file that is none of the three (or shorter than its magic); an
// unopenable file is an InputError.
RecordingKind recording_kind(const std::string& path);

// "ROS 1 bag", "MCAP", "ROS 2 db3".
const char* recording_kind_name(RecordingKind kind);

// Every topic in the recording, sorted by name.
std::vector<RecordingTopic> recording_topics(const std::string& path);

// Calls `visit(topic, message)` for each message on `topic`, in file order (io/topic_readers.cpp
// sorts by stamp); `topic` describes it (name, type, encoding). Returns the full description
// (count, times). A topic the file does not hold is an InputError that lists the topics it does
// hold, with their types and counts.
using TopicVisitor = std::function<void(const RecordingTopic&, const RecordedMessage&)>;
RecordingTopic read_topic_messages(const std::string& path, const std::string& topic, const TopicVisitor& visit);

// The container readers behind the two functions above, one per kind (io/bag_file.cpp,
// io/mcap_file.cpp, io/db3_file.cpp). read_*_messages visit only `topic` and return false when
// the file has no such topic (the caller then lists the topics). `described` holds the topic's
// name, type and encoding before the first visit (the visitor decodes by them); its count and
// times are complete on return.
std::vector<RecordingTopic> bag_topics(const std::string& path);
bool read_bag_messages(const std::string& path, const std::string& topic, const MessageVisitor& visit,
                       RecordingTopic& described);
std::vector<RecordingTopic> mcap_topics(const std::string& path);
bool read_mcap_messages(const std::string& path, const std::string& topic, const MessageVisitor& visit,
                        RecordingTopic& described);
std::vector<RecordingTopic> db3_topics(const std::string& path);
bool read_db3_messages(const std::string& path, const std::string& topic, const MessageVisitor& visit,
                       RecordingTopic& described);

}  // namespace camimu
