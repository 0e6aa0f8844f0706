// MCAP files (https://mcap.dev/spec) through the vendored MCAP C++ library
// (third_party/mcap/README.md); this is the one translation unit that compiles it. Chunks may be
// uncompressed, lz4 or zstd (Debian's liblz4 and libzstd). Messages are read linearly in file
// order, which works with and without the summary section (a recording cut short by a crash has
// none); io/topic_readers.cpp orders them by stamp.
#define MCAP_IMPLEMENTATION
#include <mcap/reader.hpp>
#include <mcap/writer.hpp>  // compiled here too, for tests and benchmarks that write MCAP files

#include <algorithm>
#include <cstring>
#include <fstream>
#include <map>
#include <optional>
#include <system_error>

#include "camimu/core/errors.hpp"
#include "camimu/io/recording.hpp"

namespace camimu {
namespace {

MessageEncoding encoding_of(const std::string& message_encoding) {
  if (message_encoding == "cdr") return MessageEncoding::cdr;
  if (message_encoding == "ros1") return MessageEncoding::ros1;
  return MessageEncoding::other;
}

// The library allocates a chunk's uncompressed_size before it decompresses the chunk, so a
// damaged size field could ask for any amount of memory. Chunks claiming more than 1 GiB are
// refused before reading. Writers use chunks of 768 KiB (MCAP C++, rosbag2) to 1 MiB (the MCAP
// Python writer), so this is some 1000x the defaults. The walk reads each top-level record's
// opcode and length (spec: opcode u8, length u64) up to the Footer, which is a seek per record:
// chunked files have few. It covers exactly the records scan() below reads: the reader goes
// linearly from the Header to the Footer too, through the summary section (it stops only at a
// Footer), and it stops at a record whose length overruns the file, where the walk gives up.
void check_chunk_sizes(const std::string& path) {
  constexpr uint64_t kMaxChunkBytes = uint64_t{1} << 30;
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  const uint64_t size = static_cast<uint64_t>(in.tellg());
  uint64_t offset = 8;  // after the leading magic
  unsigned char head[9 + 24];
  while (offset + 9 <= size) {
    in.seekg(static_cast<std::streamoff>(offset));
    if (!in.read(reinterpret_cast<char*>(head), 9)) return;
    uint64_t length;
    std::memcpy(&length, head + 1, 8);  // little-endian, like the x86/ARM hosts camimu builds for
    const uint8_t opcode = head[0];
    if (opcode == 0x02) return;  // Footer: the reader stops here too
    if (opcode == 0x06 && length >= 24 && in.read(reinterpret_cast<char*>(head + 9), 24)) {
      uint64_t uncompressed;
      std::memcpy(&uncompressed, head + 9 + 16, 8);  // after message_start_time, message_end_time
      if (uncompressed > kMaxChunkBytes)
        throw InputError(path + ": offset " + std::to_string(offset) + ": a chunk claims " +
                         std::to_string(uncompressed) + " uncompressed bytes, more than 1 GiB: the file is damaged");
    }
    if (length > size - offset - 9) return;
    offset += 9 + length;
  }
}

// Calls visit(view) for every message (on `topic` when not empty), then throws the first problem
// the library reported, with the byte offset of the last record that was read whole.
template <class Visit>
void scan(const std::string& path, const std::string& topic, Visit visit) {
  check_chunk_sizes(path);
  mcap::McapReader reader;
  const mcap::Status opened = reader.open(path);
  if (!opened.ok()) throw InputError(path, 0, "", "cannot read as MCAP: " + opened.message);
  std::optional<mcap::Status> problem;
  const auto on_problem = [&problem](const mcap::Status& s) {
    if (!problem) problem = s;
  };
  // The summary section is not read: a file-order read needs none (Channel and Schema records
  // precede their messages in the data section), a recording cut short has none, and the
  // summary's offsets would let a damaged footer or chunk index send the library to records the
  // walk above never checked.
  mcap::ReadMessageOptions options;
  options.readOrder = mcap::ReadMessageOptions::ReadOrder::FileOrder;
  if (!topic.empty()) options.topicFilter = [&topic](std::string_view t) { return t == topic; };
  uint64_t last_offset = 0;
  try {
    for (const mcap::MessageView& view : reader.readMessages(on_problem, options)) {
      if (problem) break;
      last_offset = view.messageOffset.chunkOffset.value_or(view.messageOffset.offset);
      visit(view, last_offset);
    }
  } catch (const std::system_error& e) {  // the library's file reader throws on a failed seek
    throw InputError(path + ": offset " + std::to_string(last_offset) + ": cannot read on: " + e.what());
  }
  reader.close();
  // A file cut short (a recorder that crashed, a partial copy) can end on a record boundary, so
  // that the records read look whole: an MCAP file must end with the footer's magic.
  if (!problem) {
    std::ifstream in(path, std::ios::binary | std::ios::ate);
    const std::streamoff size = in.tellg();
    char magic[8] = {};
    if (size >= 8) {
      in.seekg(size - 8);
      in.read(magic, 8);
    }
    if (size < 8 || std::memcmp(magic, "\x89MCAP0\r\n", 8) != 0)
      throw InputError(path + ": offset " + std::to_string(size) +
                       ": the MCAP file ends without its footer (cut short?); the last whole record read starts at "
                       "offset " +
                       std::to_string(last_offset));
  }
  if (problem)
    throw InputError(path + ": offset " + std::to_string(last_offset) +
                     ": the MCAP file is damaged or cut short after this record (" + problem->message + ")");
}

void describe(RecordingTopic& t, const mcap::MessageView& view) {
  if (t.count == 0) {
    t.name = view.channel->topic;
    t.type = view.schema ? view.schema->name : "";
    t.encoding = encoding_of(view.channel->messageEncoding);
    t.first_ns = static_cast<int64_t>(view.message.logTime);
  }
  ++t.count;
  t.last_ns = std::max(t.last_ns, static_cast<int64_t>(view.message.logTime));
  t.first_ns = std::min(t.first_ns, static_cast<int64_t>(view.message.logTime));
}

}  // namespace

std::vector<RecordingTopic> mcap_topics(const std::string& path) {
  std::map<std::string, RecordingTopic> topics;
  scan(path, "", [&topics](const mcap::MessageView& view, uint64_t) { describe(topics[view.channel->topic], view); });
  std::vector<RecordingTopic> out;
  for (auto& [name, t] : topics) out.push_back(std::move(t));
  return out;
}

bool read_mcap_messages(const std::string& path, const std::string& topic, const MessageVisitor& visit,
                        RecordingTopic& described) {
  described = RecordingTopic{};
  scan(path, topic, [&](const mcap::MessageView& view, uint64_t offset) {
    describe(described, view);
    RecordedMessage m;
    m.receive_time_ns = static_cast<int64_t>(view.message.logTime);
    m.data = reinterpret_cast<const uint8_t*>(view.message.data);
    m.size = view.message.dataSize;
    m.offset = offset;
    visit(m);
  });
  return described.count > 0;
}

}  // namespace camimu
