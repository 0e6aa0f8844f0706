#include "camimu/core/log.hpp"

#include <cstdio>
#include <mutex>

namespace camimu::log {
namespace {
thread_local Level t_level = Level::warn;
std::mutex g_mutex;  // one message at a time on stderr
const char* prefix(Level l) {
  switch (l) {
    case Level::debug: return "debug: ";
    case Level::info: return "";
    case Level::warn: return "warning: ";
    case Level::error: return "error: ";
    default: return "";
  }
}
}  // namespace

void set_level(Level l) { t_level = l; }
Level level() { return t_level; }

void write(Level l, const std::string& message) {
  if (static_cast<int>(l) < static_cast<int>(t_level)) return;
  std::lock_guard<std::mutex> lock(g_mutex);
  std::fprintf(stderr, "camimu: %s%s\n", prefix(l), message.c_str());
}

}  // namespace camimu::log
