// ROS 1 bags, format 2.0 (http://wiki.ros.org/Bags/Format/2.0), read by our own code on bzip2 and
// LZ4 (recording.hpp). We chose this over Debian's librosbag-storage-dev because that chain needs
// ament's CMake with the system Python and four extra link libraries, and is fragile to set up on a
// fresh machine; the format is small: a sequence of records (u32 header length, header fields
// "u32 length, name=value", u32 data length, data) with chunks of records, possibly compressed.
//
// The file is mapped once (io_detail::read_whole_file); chunks are decompressed one (or one group
// of time-overlapping ones) at a time. Every length is checked against the bytes left, so a
// truncated or corrupt file is an InputError naming the record's offset, never an overread.
#include <bzlib.h>
#include <lz4frame.h>

#include <algorithm>
#include <cstring>
#include <map>
#include <memory>
#include <optional>
#include <string_view>

#include "camimu/core/errors.hpp"
#include "camimu/io/parse_util.hpp"
#include "camimu/io/recording.hpp"

namespace camimu {
namespace {

constexpr std::string_view kMagic = "#ROSBAG V2.0\n";
// rosbag writes chunks of 768 KB; a chunk claiming more than this is damage, not data, and must
// not make us allocate gigabytes (the fuzzer would run out of memory).
constexpr uint32_t kMaxChunkBytes = 256u << 20;

enum Op : uint8_t {
  kMessageData = 0x02,
  kBagHeader = 0x03,
  kIndexData = 0x04,
  kChunk = 0x05,
  kChunkInfo = 0x06,
  kConnection = 0x07
};

// Where a byte range lives, for error messages: the file, or the uncompressed data of the chunk
// record at `chunk_offset`.
struct Place {
  const std::string* path;
  bool in_chunk = false;
  uint64_t chunk_offset = 0;  // file offset of the chunk record
  uint64_t base = 0;          // file offset of byte 0 of the range (in_chunk and uncompressed)
  bool compressed = false;

  [[noreturn]] void fail(uint64_t off, const std::string& what) const {
    std::string where;
    if (!in_chunk) where = "offset " + std::to_string(off);
    else if (!compressed) where = "offset " + std::to_string(base + off);
    else
      where = "offset " + std::to_string(chunk_offset) + " (chunk), byte " + std::to_string(off) +
              " of its uncompressed data";
    throw InputError(*path, 0, "", where + ": " + what);
  }
  uint64_t file_offset(uint64_t off) const { return in_chunk && compressed ? chunk_offset : base + off; }
};

uint32_t load_u32(const uint8_t* p) {
  return uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16 | uint32_t(p[3]) << 24;
}
uint64_t load_u64(const uint8_t* p) { return uint64_t(load_u32(p)) | uint64_t(load_u32(p + 4)) << 32; }

// One record: its header fields and data, both inside the buffer.
struct Record {
  uint64_t offset = 0;  // of the record in its buffer
  std::map<std::string_view, std::string_view> fields;
  const uint8_t* data = nullptr;
  uint32_t data_len = 0;
  uint8_t op = 0;

  std::optional<std::string_view> field(std::string_view name) const {
    const auto it = fields.find(name);
    if (it == fields.end()) return std::nullopt;
    return it->second;
  }
};

// Header fields "u32 length, name=value" filling [p, p + n).
void parse_fields(const uint8_t* p, size_t n, const Place& place, uint64_t rec_off,
                  std::map<std::string_view, std::string_view>& out) {
  size_t hp = 0;
  while (hp < n) {
    if (n - hp < 4) place.fail(rec_off, "record header field length cut off");
    const uint32_t flen = load_u32(p + hp);
    hp += 4;
    if (flen > n - hp) place.fail(rec_off, "record header field runs past the header's end");
    const std::string_view f(reinterpret_cast<const char*>(p + hp), flen);
    hp += flen;
    const size_t eq = f.find('=');
    if (eq == std::string_view::npos) place.fail(rec_off, "record header field without '='");
    out.emplace(f.substr(0, eq), f.substr(eq + 1));
  }
}

// Reads the record at `pos` of buf[0, size) and advances `pos` past it.
Record read_record(const uint8_t* buf, size_t size, size_t& pos, const Place& place) {
  Record rec;
  rec.offset = pos;
  const size_t left = size - pos;
  if (left < 4) place.fail(pos, "record header length cut off (the file is truncated)");
  const uint32_t header_len = load_u32(buf + pos);
  if (header_len > left - 4)
    place.fail(pos, "record header of " + std::to_string(header_len) + " bytes ends past the end of the " +
                        (place.in_chunk ? "chunk" : "file (truncated?)"));
  parse_fields(buf + pos + 4, header_len, place, pos, rec.fields);
  const size_t after_header = pos + 4 + header_len;
  if (size - after_header < 4) place.fail(pos, "record data length cut off (truncated?)");
  rec.data_len = load_u32(buf + after_header);
  if (rec.data_len > size - after_header - 4)
    place.fail(pos, "record data of " + std::to_string(rec.data_len) + " bytes ends past the end of the " +
                        (place.in_chunk ? "chunk" : "file (truncated?)"));
  rec.data = buf + after_header + 4;
  pos = after_header + 4 + rec.data_len;
  const auto op = rec.field("op");
  if (!op || op->size() != 1) place.fail(rec.offset, "record without a one-byte 'op' header field");
  rec.op = static_cast<uint8_t>((*op)[0]);
  return rec;
}

uint32_t field_u32(const Record& r, std::string_view name, const Place& place) {
  const auto v = r.field(name);
  if (!v || v->size() != 4) place.fail(r.offset, "record lacks the 4-byte field '" + std::string(name) + "'");
  return load_u32(reinterpret_cast<const uint8_t*>(v->data()));
}
uint64_t field_u64(const Record& r, std::string_view name, const Place& place) {
  const auto v = r.field(name);
  if (!v || v->size() != 8) place.fail(r.offset, "record lacks the 8-byte field '" + std::string(name) + "'");
  return load_u64(reinterpret_cast<const uint8_t*>(v->data()));
}
// ROS time: u32 seconds, u32 nanoseconds.
int64_t field_time_ns(const Record& r, std::string_view name, const Place& place) {
  const uint64_t t = field_u64(r, name, place);
  const uint32_t sec = uint32_t(t & 0xffffffffu), nsec = uint32_t(t >> 32);
  if (nsec >= 1000000000u) place.fail(r.offset, "time field '" + std::string(name) + "' has nanoseconds >= 1e9");
  return int64_t(sec) * 1000000000 + nsec;
}

struct Connection {
  std::string topic, type;
};

struct Chunk {
  uint64_t offset = 0;      // of the chunk record in the file
  std::string compression;  // none, bz2, lz4
  uint32_t size = 0;        // uncompressed
  const uint8_t* data = nullptr;
  uint32_t data_len = 0;
  uint64_t data_offset = 0;  // file offset of data[0]
  bool has_range = false;    // start/end from a chunk info record
  int64_t start_ns = 0, end_ns = 0;
};

// What one pass over the top-level records finds; chunk contents are not looked at.
struct BagLayout {
  std::map<uint32_t, Connection> connections;  // from the index section (may be empty)
  std::vector<Chunk> chunks;                   // in file order
};

void add_connection(const Record& r, const Place& place, std::map<uint32_t, Connection>& out) {
  const uint32_t id = field_u32(r, "conn", place);
  // The data is a second header: topic, type, md5sum, message_definition, callerid, latching.
  std::map<std::string_view, std::string_view> fields;
  parse_fields(r.data, r.data_len, place, r.offset, fields);
  const auto topic = fields.find("topic");
  const auto type = fields.find("type");
  const auto outer_topic = r.field("topic");
  if (topic == fields.end() && !outer_topic) place.fail(r.offset, "connection record without a topic");
  if (type == fields.end()) place.fail(r.offset, "connection record without a message type");
  Connection c;
  c.topic = std::string(outer_topic ? *outer_topic : topic->second);
  c.type = std::string(type->second);
  out.emplace(id, std::move(c));
}

BagLayout read_layout(const std::string& path, const uint8_t* buf, size_t size) {
  const Place place{&path};
  if (size == 0) throw InputError(path, 0, "", "empty file, not a ROS 1 bag");
  if (size < kMagic.size() || std::memcmp(buf, kMagic.data(), kMagic.size()) != 0) {
    if (size >= 9 && std::memcmp(buf, "#ROSBAG V", 9) == 0)
      throw InputError(path, 0, "", "ROS bag format other than 2.0 (only 2.0 is read; `rosbag fix` converts 1.2)");
    throw InputError(path, 0, "", "not a ROS 1 bag (no \"#ROSBAG V2.0\" at the start)");
  }
  BagLayout layout;
  std::map<uint64_t, size_t> chunk_at;  // file offset -> index in layout.chunks
  std::vector<Record> infos;
  size_t pos = kMagic.size();
  bool have_header = false;
  while (pos < size) {
    const Record r = read_record(buf, size, pos, place);
    switch (r.op) {
      case kBagHeader: have_header = true; break;
      case kChunk: {
        Chunk c;
        c.offset = r.offset;
        const auto comp = r.field("compression");
        if (!comp) place.fail(r.offset, "chunk record without a 'compression' field");
        c.compression = std::string(*comp);
        if (c.compression != "none" && c.compression != "bz2" && c.compression != "lz4")
          place.fail(r.offset, "chunk compression '" + c.compression + "' is not none, bz2 or lz4");
        c.size = field_u32(r, "size", place);
        if (c.size > kMaxChunkBytes)
          place.fail(r.offset, "chunk claims " + std::to_string(c.size) +
                                   " bytes uncompressed, more than the 256 MiB camimu accepts");
        if (c.compression == "none" && c.size != r.data_len)
          place.fail(r.offset, "uncompressed chunk's size field differs from its data length");
        c.data = r.data;
        c.data_len = r.data_len;
        c.data_offset = uint64_t(r.data - buf);
        chunk_at[c.offset] = layout.chunks.size();
        layout.chunks.push_back(std::move(c));
        break;
      }
      case kConnection: add_connection(r, place, layout.connections); break;
      case kChunkInfo: infos.push_back(r); break;
      default: break;  // index data (the reader does not need it) and unknown ops
    }
    if (!have_header) place.fail(r.offset, "the first record is not the bag header (op 0x03)");
  }
  for (const Record& r : infos) {
    const auto it = chunk_at.find(field_u64(r, "chunk_pos", place));
    if (it == chunk_at.end()) place.fail(r.offset, "chunk info names a chunk position that holds no chunk");
    Chunk& c = layout.chunks[it->second];
    c.start_ns = field_time_ns(r, "start_time", place);
    c.end_ns = field_time_ns(r, "end_time", place);
    c.has_range = c.start_ns <= c.end_ns;
  }
  return layout;
}

// The chunk's uncompressed records: the mapped bytes for "none", else decompressed into `out`.
const uint8_t* chunk_bytes(const std::string& path, const Chunk& c, std::vector<uint8_t>& out) {
  if (c.compression == "none") return c.data;
  const Place place{&path};
  out.resize(c.size);
  if (c.compression == "bz2") {
    unsigned int got = c.size;
    const int rc =
        BZ2_bzBuffToBuffDecompress(reinterpret_cast<char*>(out.data()), &got,
                                   const_cast<char*>(reinterpret_cast<const char*>(c.data)), c.data_len, 0, 0);
    if (rc != BZ_OK) place.fail(c.offset, "bz2 chunk does not decompress (bzip2 error " + std::to_string(rc) + ")");
    if (got != c.size) place.fail(c.offset, "bz2 chunk decompresses to fewer bytes than its size field");
    return out.data();
  }
  // lz4: ROS's roslz4 writes the LZ4 frame format.
  LZ4F_dctx* ctx = nullptr;
  if (LZ4F_isError(LZ4F_createDecompressionContext(&ctx, LZ4F_VERSION)))
    place.fail(c.offset, "cannot create an LZ4 decompression context");
  const std::unique_ptr<LZ4F_dctx, size_t (*)(LZ4F_dctx*)> guard(ctx, LZ4F_freeDecompressionContext);
  size_t in_pos = 0, out_pos = 0;
  for (;;) {
    size_t in_size = c.data_len - in_pos, out_size = out.size() - out_pos;
    const size_t hint = LZ4F_decompress(ctx, out.data() + out_pos, &out_size, c.data + in_pos, &in_size, nullptr);
    if (LZ4F_isError(hint))
      place.fail(c.offset, std::string("lz4 chunk does not decompress (") + LZ4F_getErrorName(hint) + ")");
    in_pos += in_size;
    out_pos += out_size;
    if (hint == 0) break;  // frame complete
    if (in_size == 0 && out_size == 0) {
      if (out_pos == out.size()) place.fail(c.offset, "lz4 chunk decompresses to more bytes than its size field");
      place.fail(c.offset, "lz4 chunk data ends inside its frame");
    }
  }
  if (out_pos != c.size) place.fail(c.offset, "lz4 chunk decompresses to a different length than its size field");
  return out.data();
}

struct InnerMessage {
  uint32_t conn = 0;
  int64_t time_ns = 0;
  const uint8_t* data = nullptr;
  uint32_t size = 0;
  uint64_t offset = 0;  // in the file (the chunk's for a compressed chunk)
};

// Calls on_conn(record, place) and on_msg(message) for the records inside one chunk.
template <typename OnConn, typename OnMsg>
void walk_chunk(const std::string& path, const Chunk& c, const uint8_t* bytes, OnConn&& on_conn, OnMsg&& on_msg) {
  const Place place{&path, true, c.offset, c.data_offset, c.compression != "none"};
  size_t pos = 0;
  while (pos < c.size) {
    const Record r = read_record(bytes, c.size, pos, place);
    if (r.op == kConnection) {
      on_conn(r, place);
    } else if (r.op == kMessageData) {
      InnerMessage m;
      m.conn = field_u32(r, "conn", place);
      m.time_ns = field_time_ns(r, "time", place);
      m.data = r.data;
      m.size = r.data_len;
      m.offset = place.file_offset(r.offset);
      on_msg(m);
    }
  }
}

struct Mapped {
  io_detail::FileBuffer file;
  const uint8_t* buf = nullptr;
  size_t size = 0;
  BagLayout layout;
};

Mapped open_bag(const std::string& path) {
  Mapped m;
  m.file = io_detail::read_whole_file(path);
  const std::string_view v = m.file.view();
  m.buf = reinterpret_cast<const uint8_t*>(v.data());
  m.size = v.size();
  m.layout = read_layout(path, m.buf, m.size);
  return m;
}

// Connections found inside chunks (an unindexed bag has no others) and, for chunks without a chunk
// info record, their time range from their messages: one extra pass over the chunks.
void scan_chunks(const std::string& path, Mapped& m) {
  std::vector<uint8_t> scratch;
  for (Chunk& c : m.layout.chunks) {
    const uint8_t* bytes = chunk_bytes(path, c, scratch);
    const bool set_range = !c.has_range;
    walk_chunk(
        path, c, bytes, [&](const Record& r, const Place& place) { add_connection(r, place, m.layout.connections); },
        [&](const InnerMessage& msg) {
          if (!set_range) return;
          if (!c.has_range) c.start_ns = c.end_ns = msg.time_ns;
          c.has_range = true;
          c.start_ns = std::min(c.start_ns, msg.time_ns);
          c.end_ns = std::max(c.end_ns, msg.time_ns);
        });
  }
}

[[noreturn]] void unknown_connection(const std::string& path, const InnerMessage& msg) {
  throw InputError(path, 0, "",
                   "offset " + std::to_string(msg.offset) + ": message on connection " + std::to_string(msg.conn) +
                       ", which the file does not define");
}

}  // namespace

std::vector<RecordingTopic> bag_topics(const std::string& path) {
  Mapped m = open_bag(path);
  struct Stats {
    uint64_t count = 0;
    int64_t first = 0, last = 0;
  };
  std::map<uint32_t, Stats> stats;
  std::vector<uint8_t> scratch;
  for (const Chunk& c : m.layout.chunks) {
    const uint8_t* bytes = chunk_bytes(path, c, scratch);
    walk_chunk(
        path, c, bytes, [&](const Record& r, const Place& place) { add_connection(r, place, m.layout.connections); },
        [&](const InnerMessage& msg) {
          if (!m.layout.connections.count(msg.conn)) unknown_connection(path, msg);
          Stats& s = stats[msg.conn];
          if (s.count == 0) s.first = s.last = msg.time_ns;
          ++s.count;
          s.first = std::min(s.first, msg.time_ns);
          s.last = std::max(s.last, msg.time_ns);
        });
  }
  std::map<std::string, RecordingTopic> by_name;
  for (const auto& [id, conn] : m.layout.connections) {
    auto [it, fresh] = by_name.try_emplace(conn.topic);
    RecordingTopic& t = it->second;
    if (fresh) {
      t.name = conn.topic;
      t.type = conn.type;
      t.encoding = MessageEncoding::ros1;
    }
    const auto s = stats.find(id);
    if (s == stats.end()) continue;
    if (t.count == 0) t.first_ns = s->second.first, t.last_ns = s->second.last;
    t.count += s->second.count;
    t.first_ns = std::min(t.first_ns, s->second.first);
    t.last_ns = std::max(t.last_ns, s->second.last);
  }
  std::vector<RecordingTopic> out;
  for (auto& [name, t] : by_name) out.push_back(std::move(t));
  return out;
}

// Chunks are visited in groups whose time ranges overlap (rosbag's chunks follow each other in
// time, so a group is usually one chunk); a group's messages are sorted by (time, file order).
bool read_bag_messages(const std::string& path, const std::string& topic, const MessageVisitor& visit,
                       RecordingTopic& described) {
  Mapped m = open_bag(path);
  const bool indexed = !m.layout.connections.empty() && std::all_of(m.layout.chunks.begin(), m.layout.chunks.end(),
                                                                    [](const Chunk& c) { return c.has_range; });
  if (!indexed) scan_chunks(path, m);
  std::vector<uint32_t> ids;
  for (const auto& [id, conn] : m.layout.connections)
    if (conn.topic == topic) ids.push_back(id);
  if (ids.empty()) return false;
  described = RecordingTopic{};
  described.name = topic;
  described.type = m.layout.connections.at(ids.front()).type;
  described.encoding = MessageEncoding::ros1;

  std::vector<size_t> order;  // chunks that hold messages, by start time then file position
  for (size_t i = 0; i < m.layout.chunks.size(); ++i)
    if (m.layout.chunks[i].has_range) order.push_back(i);
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return m.layout.chunks[a].start_ns < m.layout.chunks[b].start_ns; });

  struct Entry {
    InnerMessage msg;
    size_t chunk;  // index in file order
    size_t seq;    // position inside the chunk
  };
  std::vector<std::vector<uint8_t>> buffers;
  std::vector<Entry> entries;
  size_t g = 0;
  while (g < order.size()) {
    size_t end = g + 1;
    int64_t group_end = m.layout.chunks[order[g]].end_ns;
    while (end < order.size() && m.layout.chunks[order[end]].start_ns <= group_end)
      group_end = std::max(group_end, m.layout.chunks[order[end++]].end_ns);
    if (buffers.size() < end - g) buffers.resize(end - g);
    entries.clear();
    for (size_t k = g; k < end; ++k) {
      const Chunk& c = m.layout.chunks[order[k]];
      const uint8_t* bytes = chunk_bytes(path, c, buffers[k - g]);
      size_t seq = 0;
      walk_chunk(
          path, c, bytes, [](const Record&, const Place&) {},
          [&](const InnerMessage& msg) {
            if (!m.layout.connections.count(msg.conn)) unknown_connection(path, msg);
            if (msg.time_ns < c.start_ns || msg.time_ns > c.end_ns)
              throw InputError(path, 0, "",
                               "offset " + std::to_string(c.offset) +
                                   ": chunk holds a message outside the time range its chunk info gives");
            if (std::find(ids.begin(), ids.end(), msg.conn) != ids.end()) entries.push_back({msg, order[k], seq});
            ++seq;
          });
    }
    std::sort(entries.begin(), entries.end(), [](const Entry& a, const Entry& b) {
      if (a.msg.time_ns != b.msg.time_ns) return a.msg.time_ns < b.msg.time_ns;
      if (a.chunk != b.chunk) return a.chunk < b.chunk;
      return a.seq < b.seq;
    });
    for (const Entry& e : entries) {
      RecordedMessage rm;
      rm.receive_time_ns = e.msg.time_ns;
      rm.data = e.msg.data;
      rm.size = e.msg.size;
      rm.offset = e.msg.offset;
      if (described.count == 0) described.first_ns = rm.receive_time_ns;
      described.last_ns = rm.receive_time_ns;
      ++described.count;
      visit(rm);
    }
    g = end;
  }
  return true;
}

}  // namespace camimu
