// The document tree and its YAML and JSON writers (document.hpp).
#include "camimu/report/document.hpp"

#include <charconv>
#include <cmath>
#include <regex>

#include "camimu/core/errors.hpp"
#include "camimu/report/json_string.hpp"

namespace camimu::doc {

void Builder::add(Node n) {
  if (!comment_next_.empty()) n.comment_before = std::move(comment_next_), comment_next_.clear();
  const bool container = n.kind == Node::Kind::sequence || n.kind == Node::Kind::map;
  if (container) n.flow = flow_next_, flow_next_ = false;
  Node* placed = nullptr;
  if (open_.empty()) {
    if (has_root_) throw InternalError("doc::Builder: a second root");
    root_ = std::move(n), has_root_ = true, placed = &root_;
  } else if (open_.back()->kind == Node::Kind::sequence) {
    open_.back()->items.push_back(std::move(n)), placed = &open_.back()->items.back();
  } else if (phase_.back() == Phase::key_text) {
    if (n.kind != Node::Kind::text) throw InternalError("doc::Builder: a map key that is not a string");
    open_.back()->keys.push_back(n.text), open_.back()->key_comments.emplace_back();
    phase_.back() = Phase::value_marker;
    return;
  } else if (phase_.back() == Phase::value) {
    open_.back()->items.push_back(std::move(n)), placed = &open_.back()->items.back();
    phase_.back() = Phase::key;
  } else {
    throw InternalError("doc::Builder: a map entry without YAML::Key / YAML::Value");
  }
  if (container) open_.push_back(placed), phase_.push_back(Phase::key);
}

Builder& Builder::operator<<(YAML::EMITTER_MANIP m) {
  const bool in_map = !open_.empty() && open_.back()->kind == Node::Kind::map;
  switch (m) {
    case YAML::Flow: flow_next_ = true; break;
    case YAML::BeginSeq:
    case YAML::BeginMap: {
      Node n;
      n.kind = m == YAML::BeginSeq ? Node::Kind::sequence : Node::Kind::map;
      add(std::move(n));
      break;
    }
    case YAML::EndSeq:
    case YAML::EndMap:
      if (open_.empty() || open_.back()->kind != (m == YAML::EndSeq ? Node::Kind::sequence : Node::Kind::map) ||
          (in_map && phase_.back() != Phase::key))
        throw InternalError("doc::Builder: an end without its begin");
      open_.pop_back(), phase_.pop_back();
      break;
    case YAML::Key:
      if (!in_map || phase_.back() != Phase::key) throw InternalError("doc::Builder: YAML::Key outside a map");
      phase_.back() = Phase::key_text;
      break;
    case YAML::Value:
      if (!in_map || phase_.back() != Phase::value_marker)
        throw InternalError("doc::Builder: YAML::Value without a key");
      phase_.back() = Phase::value;
      break;
    default: throw InternalError("doc::Builder: unsupported emitter manipulator");
  }
  return *this;
}

// A comment belongs where it stands: after a key, before a value, after the last node, or at
// the opening of an empty map or sequence.
Builder& Builder::operator<<(const YAML::_Comment& c) {
  if (open_.empty() && !has_root_) return comment_next_ += c.content, *this;  // the header
  if (open_.empty()) throw InternalError("doc::Builder: a comment after the document");
  Node& n = *open_.back();
  const bool in_map = n.kind == Node::Kind::map;
  if (in_map && phase_.back() == Phase::value_marker) n.key_comments.back() += c.content;
  else if (in_map && phase_.back() == Phase::value) comment_next_ += c.content;
  else if (!n.items.empty()) n.items.back().comment_after += c.content;
  else n.comment_open += c.content;
  return *this;
}

Builder& Builder::operator<<(const YAML::_Null&) {
  add(Node{});
  return *this;
}

Builder& Builder::operator<<(bool v) {
  Node n;
  n.kind = Node::Kind::flag, n.flag = v;
  add(std::move(n));
  return *this;
}

Builder& Builder::operator<<(double v) { return *this << Real{v, 0}; }

Builder& Builder::operator<<(Real v) {
  Node n;
  n.kind = Node::Kind::real, n.real = v.value, n.precision = v.digits;
  add(std::move(n));
  return *this;
}

Builder& Builder::operator<<(const Reals& v) {
  Node n;
  n.kind = Node::Kind::reals, n.reals = v.values, n.precision = v.digits;
  n.flow = flow_next_, flow_next_ = false;
  add(std::move(n));
  return *this;
}

Builder& Builder::operator<<(const std::string& v) {
  Node n;
  n.kind = Node::Kind::text, n.text = v;
  add(std::move(n));
  return *this;
}

Builder& Builder::operator<<(const Plain& v) {
  Node n;
  n.kind = Node::Kind::text, n.text = v.text, n.plain = true;
  add(std::move(n));
  return *this;
}

const Node& Builder::root() const {
  if (!has_root_ || !open_.empty()) throw InternalError("doc::Builder: the document is not closed");
  return root_;
}

bool plain_scalar_is_not_a_string(const std::string& s) {
  // YAML 1.1's int, float, bool, null and timestamp, and 1.2 core's int and float (1e3 without a
  // dot), merged: a few strings more are quoted than either needs, which reads the same.
  static const std::regex not_a_string(
      "|~|null|Null|NULL|[yYnN]|yes|Yes|YES|no|No|NO|true|True|TRUE|false|False|FALSE|on|On|ON|off|Off|OFF|=|<<"
      "|[-+]?(0b[01_]+|0o?[0-7_]+|0x[0-9a-fA-F_]+|[0-9][0-9_]*(:[0-5]?[0-9])*(\\.[0-9_]*)?([eE][-+]?[0-9]+)?"
      "|\\.[0-9_]+([eE][-+]?[0-9]+)?|\\.(inf|Inf|INF))|\\.(nan|NaN|NAN)"
      "|[0-9]{4}-[0-9]{1,2}-[0-9]{1,2}([Tt \\t].*)?");
  return std::regex_match(s, not_a_string);
}

namespace {

void emit_string(YAML::Emitter& e, const std::string& s, bool plain = false) {
  if (!plain && plain_scalar_is_not_a_string(s)) e << YAML::DoubleQuoted;
  e << s;
}

void emit(YAML::Emitter& e, const Node& n) {
  if (!n.comment_before.empty()) e << YAML::Comment(n.comment_before);
  switch (n.kind) {
    case Node::Kind::null: e << YAML::Null; break;
    case Node::Kind::flag: e << n.flag; break;
    case Node::Kind::integer: e << static_cast<long long>(n.integer); break;
    case Node::Kind::unsigned_integer: e << static_cast<unsigned long long>(n.unsigned_integer); break;
    case Node::Kind::real:
      if (n.precision > 0) e << YAML::DoublePrecision(n.precision);
      e << n.real;
      break;
    case Node::Kind::text: emit_string(e, n.text, n.plain); break;
    case Node::Kind::reals:
      if (n.flow) e << YAML::Flow;
      e << YAML::BeginSeq;
      for (const double v : n.reals) {
        if (n.precision > 0) e << YAML::DoublePrecision(n.precision);
        e << v;
      }
      e << YAML::EndSeq;
      break;
    case Node::Kind::sequence:
      if (n.flow) e << YAML::Flow;
      e << YAML::BeginSeq;
      if (!n.comment_open.empty()) e << YAML::Comment(n.comment_open);
      for (const Node& item : n.items) emit(e, item);
      e << YAML::EndSeq;
      break;
    case Node::Kind::map:
      if (n.flow) e << YAML::Flow;
      e << YAML::BeginMap;
      if (!n.comment_open.empty()) e << YAML::Comment(n.comment_open);
      for (size_t k = 0; k < n.items.size(); ++k) {
        e << YAML::Key;
        emit_string(e, n.keys[k]);
        if (!n.key_comments[k].empty()) e << YAML::Comment(n.key_comments[k]);
        e << YAML::Value;
        emit(e, n.items[k]);
      }
      e << YAML::EndMap;
      break;
  }
  if (!n.comment_after.empty()) e << YAML::Comment(n.comment_after);
}

// The emitter's spelling of a finite double: std::ostream at `precision` digits, which is
// "%.*g"; std::to_chars prints the same without the stream's cost (report.html's data hold
// ~10^5 numbers).
void append_real(std::string& out, double v, int precision) {
  char buf[40];
  const std::to_chars_result res = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, precision);
  out.append(buf, res.ptr);
}

bool is_scalar(const Node& n) {
  return n.kind != Node::Kind::sequence && n.kind != Node::Kind::map && n.kind != Node::Kind::reals;
}

// Layout lines pads with spaces and breaks lines; layout script writes neither.
void json(std::string& out, const Node& n, int indent, int precision, JsonLayout layout) {
  const bool lines = layout == JsonLayout::lines;
  switch (n.kind) {
    case Node::Kind::null: out += "null"; return;
    case Node::Kind::flag: out += n.flag ? "true" : "false"; return;
    case Node::Kind::integer: out += std::to_string(n.integer); return;
    case Node::Kind::unsigned_integer: out += std::to_string(n.unsigned_integer); return;
    case Node::Kind::real:
      if (!std::isfinite(n.real)) return void(out += "null");
      return append_real(out, n.real, n.precision > 0 ? n.precision : precision);
    case Node::Kind::text: append_json_string(out, n.text, !lines); return;
    case Node::Kind::reals: {  // as a sequence of reals: one line
      out += "[";
      for (size_t k = 0; k < n.reals.size(); ++k) {
        if (k > 0) out += lines ? ", " : ",";
        if (std::isfinite(n.reals[k])) append_real(out, n.reals[k], n.precision > 0 ? n.precision : precision);
        else out += "null";
      }
      out += "]";
      return;
    }
    case Node::Kind::sequence: {
      if (n.items.empty()) return void(out += "[]");
      bool flat = true;  // numbers and strings: one line
      for (const Node& item : n.items) flat = flat && is_scalar(item);
      flat = flat || !lines;
      const std::string pad(flat ? 0 : static_cast<size_t>(indent + 2), ' ');
      out += flat ? "[" : "[\n";
      for (size_t k = 0; k < n.items.size(); ++k) {
        if (k > 0) out += !lines ? "," : flat ? ", " : ",\n";
        out += pad;
        json(out, n.items[k], indent + 2, precision, layout);
      }
      out += flat ? "]" : "\n" + std::string(static_cast<size_t>(indent), ' ') + "]";
      return;
    }
    case Node::Kind::map: {
      if (n.items.empty()) return void(out += "{}");
      const std::string pad(lines ? static_cast<size_t>(indent + 2) : 0, ' ');
      out += lines ? "{\n" : "{";
      for (size_t k = 0; k < n.items.size(); ++k) {
        if (k > 0) out += lines ? ",\n" : ",";
        out += pad;
        append_json_string(out, n.keys[k], !lines);
        out += lines ? ": " : ":";
        json(out, n.items[k], indent + 2, precision, layout);
      }
      out += lines ? "\n" + std::string(static_cast<size_t>(indent), ' ') + "}" : "}";
      return;
    }
  }
}

}  // namespace

std::string to_yaml(const Node& root, int double_precision) {
  YAML::Emitter e;
  e.SetDoublePrecision(double_precision);
  emit(e, root);
  return e.c_str();
}

std::string to_json(const Node& root, int double_precision, JsonLayout layout) {
  std::string out;
  json(out, root, 0, double_precision, layout);
  return layout == JsonLayout::lines ? out + "\n" : out;
}

}  // namespace camimu::doc
