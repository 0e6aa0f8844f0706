// ROS 2 sqlite3 bags (.db3, rosbag2's default storage before MCAP), read with SQLite (recording.hpp).
// Tables: topics(id, name, type, serialization_format, offered_qos_profiles, ...) and
// messages(id, topic_id, timestamp, data); messages are CDR, timestamp the receive time in ns.
#include <sqlite3.h>

#include <algorithm>
#include <map>
#include <memory>

#include "camimu/core/errors.hpp"
#include "camimu/io/recording.hpp"

namespace camimu {
namespace {

using Db = std::unique_ptr<sqlite3, int (*)(sqlite3*)>;
using Stmt = std::unique_ptr<sqlite3_stmt, int (*)(sqlite3_stmt*)>;

[[noreturn]] void fail(const std::string& path, sqlite3* db, const std::string& what) {
  throw InputError(path, 0, "", what + (db ? std::string(": ") + sqlite3_errmsg(db) : std::string()));
}

Db open_db(const std::string& path) {
  sqlite3* raw = nullptr;
  const int rc = sqlite3_open_v2(path.c_str(), &raw, SQLITE_OPEN_READONLY, nullptr);
  Db db(raw, sqlite3_close);
  if (rc != SQLITE_OK) {
    if (!raw) throw InputError(path, 0, "", "cannot open as an SQLite database");
    fail(path, raw, "cannot open as an SQLite database");
  }
  // A rosbag2 file has both tables; say so plainly instead of an SQL error about a missing table.
  sqlite3_stmt* s = nullptr;
  if (sqlite3_prepare_v2(raw,
                         "SELECT count(*) FROM sqlite_master WHERE type = 'table' AND name IN ('topics', 'messages')",
                         -1, &s, nullptr) != SQLITE_OK)
    fail(path, raw, "not a readable SQLite database");
  const Stmt guard(s, sqlite3_finalize);
  const int step = sqlite3_step(s);
  if (step != SQLITE_ROW) fail(path, raw, "not a readable SQLite database");
  if (sqlite3_column_int(s, 0) != 2)
    throw InputError(path, 0, "", "an SQLite database but not a ROS 2 bag (no 'topics' and 'messages' tables)");
  return db;
}

Stmt prepare(const std::string& path, sqlite3* db, const char* sql) {
  sqlite3_stmt* s = nullptr;
  if (sqlite3_prepare_v2(db, sql, -1, &s, nullptr) != SQLITE_OK)
    fail(path, db, "not a ROS 2 bag of a known layout (query failed)");
  return Stmt(s, sqlite3_finalize);
}

std::string column_text(sqlite3_stmt* s, int col) {
  const unsigned char* t = sqlite3_column_text(s, col);
  return t ? std::string(reinterpret_cast<const char*>(t), size_t(sqlite3_column_bytes(s, col))) : std::string();
}

// One topic row; a bag may in principle hold one name under several ids (several types).
struct TopicRow {
  int64_t id = 0;
  RecordingTopic topic;
};

std::vector<TopicRow> topic_rows(const std::string& path, sqlite3* db) {
  const Stmt s = prepare(path, db,
                         "SELECT t.id, t.name, t.type, t.serialization_format, count(m.id), min(m.timestamp), "
                         "max(m.timestamp) FROM topics t LEFT JOIN messages m ON m.topic_id = t.id "
                         "GROUP BY t.id ORDER BY t.name, t.id");
  std::vector<TopicRow> rows;
  int rc;
  while ((rc = sqlite3_step(s.get())) == SQLITE_ROW) {
    TopicRow r;
    r.id = sqlite3_column_int64(s.get(), 0);
    r.topic.name = column_text(s.get(), 1);
    r.topic.type = column_text(s.get(), 2);
    const std::string format = column_text(s.get(), 3);
    if (format != "cdr")
      throw InputError(path, 0, "",
                       "topic " + r.topic.name + " is serialized as '" + format + "'; camimu reads CDR only");
    r.topic.encoding = MessageEncoding::cdr;
    r.topic.count = uint64_t(sqlite3_column_int64(s.get(), 4));
    r.topic.first_ns = sqlite3_column_int64(s.get(), 5);
    r.topic.last_ns = sqlite3_column_int64(s.get(), 6);
    rows.push_back(std::move(r));
  }
  if (rc != SQLITE_DONE) fail(path, db, "reading the topics table failed");
  return rows;
}

// Folds rows of one name into one description.
void merge_into(RecordingTopic& into, const RecordingTopic& t) {
  if (t.count == 0) return;
  if (into.count == 0) into.first_ns = t.first_ns, into.last_ns = t.last_ns;
  into.first_ns = std::min(into.first_ns, t.first_ns);
  into.last_ns = std::max(into.last_ns, t.last_ns);
  into.count += t.count;
}

}  // namespace

std::vector<RecordingTopic> db3_topics(const std::string& path) {
  const Db db = open_db(path);
  std::vector<RecordingTopic> out;
  for (const TopicRow& r : topic_rows(path, db.get())) {
    if (out.empty() || out.back().name != r.topic.name) {
      RecordingTopic t = r.topic;
      t.count = 0;
      out.push_back(t);
    }
    merge_into(out.back(), r.topic);
  }
  return out;
}

bool read_db3_messages(const std::string& path, const std::string& topic, const MessageVisitor& visit,
                       RecordingTopic& described) {
  const Db db = open_db(path);
  bool found = false;
  for (const TopicRow& r : topic_rows(path, db.get())) {
    if (r.topic.name != topic) continue;
    if (!found) described = r.topic, described.count = 0, described.first_ns = described.last_ns = 0;
    found = true;
  }
  if (!found) return false;
  const Stmt s = prepare(path, db.get(),
                         "SELECT m.timestamp, m.data, m.id FROM messages m JOIN topics t ON m.topic_id = t.id "
                         "WHERE t.name = ?1 ORDER BY m.timestamp, m.id");
  if (sqlite3_bind_text(s.get(), 1, topic.c_str(), int(topic.size()), SQLITE_TRANSIENT) != SQLITE_OK)
    fail(path, db.get(), "binding the topic name failed");
  int rc;
  while ((rc = sqlite3_step(s.get())) == SQLITE_ROW) {
    RecordedMessage m;
    m.receive_time_ns = sqlite3_column_int64(s.get(), 0);
    // sqlite3_column_blob before _bytes, as SQLite's documentation asks; a zero-length blob is null.
    m.data = static_cast<const uint8_t*>(sqlite3_column_blob(s.get(), 1));
    m.size = size_t(sqlite3_column_bytes(s.get(), 1));
    m.offset = uint64_t(sqlite3_column_int64(s.get(), 2));  // no byte offset in a database: the row id
    if (described.count == 0) described.first_ns = m.receive_time_ns;
    described.last_ns = m.receive_time_ns;
    ++described.count;
    visit(m);
  }
  if (rc != SQLITE_DONE) fail(path, db.get(), "reading the messages table failed");
  return true;
}

}  // namespace camimu
