// One ordered document tree with typed scalars, written as YAML (calibration.yaml,
// camchain-imucam.yaml) and as JSON (calibration.json) from the same values: a string is a string
// in both files (YAML quotes the strings a reader would take for a number, a flag or null: a path
// `2024`, a frame_id `1`), a number is a number, null is null. The tree is built with yaml-cpp's
// emitter vocabulary (b << YAML::Key << "k" << YAML::Value << 1.5, YAML::Flow, YAML::Comment),
// and to_yaml replays those calls on a YAML::Emitter, so the YAML is the emitter's own layout.
#pragma once
#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <string>
#include <type_traits>
#include <vector>

namespace camimu::doc {

struct Node {
  // reals: a sequence of real numbers held compactly in `reals` at one `precision` (report.html's
  // plot data, ~10^5 numbers: one Node each cost a third of the write), written as a sequence.
  enum class Kind { null, flag, integer, unsigned_integer, real, text, sequence, map, reals };
  Kind kind = Kind::null;
  bool flag = false;
  int64_t integer = 0;
  uint64_t unsigned_integer = 0;
  double real = 0;
  int precision = 0;  // significant digits of `real`; 0: the document's
  std::string text;
  bool plain = false;  // text written as given, unquoted: the reader types it (Plain below)
  bool flow = false;
  std::vector<double> reals;      // Kind::reals
  std::vector<Node> items;        // a sequence's items, a map's values
  std::vector<std::string> keys;  // a map's keys, one per item
  std::vector<std::string> key_comments;
  std::string comment_open;    // after the opening of a map or sequence
  std::string comment_before;  // before the node (after its key)
  std::string comment_after;   // after the node
};

// A real number written with `digits` significant digits instead of the document's.
struct Real {
  double value;
  int digits;
};

// A sequence of real numbers, each with `digits` significant digits (0: the document's); the same
// text as BeginSeq, one Real per value, EndSeq.
struct Reals {
  const std::vector<double>& values;
  int digits;
};

// A scalar as a user wrote it in YAML (a manifest's options): written back as given, so `0.5`
// stays a number and `full` a string to the next reader; a JSON string.
struct Plain {
  std::string text;
};

// Builds one Node from emitter-style calls; a comment before the first node is the document's
// header; throws InternalError on calls out of order.
class Builder {
 public:
  Builder& operator<<(YAML::EMITTER_MANIP m);  // BeginMap/EndMap, BeginSeq/EndSeq, Key, Value, Flow
  Builder& operator<<(const YAML::_Comment& c);
  Builder& operator<<(const YAML::_Null&);
  Builder& operator<<(bool v);
  Builder& operator<<(double v);
  Builder& operator<<(Real v);
  Builder& operator<<(const Reals& v);
  Builder& operator<<(const std::string& v);
  Builder& operator<<(const Plain& v);
  Builder& operator<<(const char* v) { return *this << std::string(v); }
  template <typename T, std::enable_if_t<std::is_integral_v<T> && !std::is_same_v<T, bool>, int> = 0>
  Builder& operator<<(T v) {
    Node n;
    if constexpr (std::is_signed_v<T>) n.kind = Node::Kind::integer, n.integer = v;
    else n.kind = Node::Kind::unsigned_integer, n.unsigned_integer = v;
    add(std::move(n));
    return *this;
  }
  Builder& operator<<(float) = delete;  // the emitter writes floats at another precision

  // The finished tree (every map and sequence closed).
  const Node& root() const;

 private:
  enum class Phase { key, key_text, value_marker, value };  // inside a map, what comes next
  void add(Node n);
  Node root_;
  bool has_root_ = false;
  std::vector<Node*> open_;
  std::vector<Phase> phase_;
  bool flow_next_ = false;
  std::string comment_next_;
};

// True when a YAML reader (YAML 1.1, as Python's yaml.safe_load, or 1.2 core) would not read the
// plain scalar `s` as a string: numbers (2024, 1e3, 0x1f, 1_000, .inf), flags (true, yes, off),
// null (~, null, empty), dates (2024-01-01), sexagesimal numbers (1:30).
bool plain_scalar_is_not_a_string(const std::string& s);

// YAML text of `root` (block layout, flow where built so; doubles at `double_precision` digits).
std::string to_yaml(const Node& root, int double_precision);

// JSON text of `root` (no comments; non-finite numbers as null; numbers spelled as in to_yaml at
// the same precision, i.e. "%.*g"). Layout lines: one value per line, sequences of scalars on one
// line (calibration.json). Layout script: no whitespace, and '<' '>' '&' escaped in strings so the
// text can sit inside an HTML <script> element (report.html's data).
enum class JsonLayout { lines, script };
std::string to_json(const Node& root, int double_precision, JsonLayout layout = JsonLayout::lines);

}  // namespace camimu::doc
