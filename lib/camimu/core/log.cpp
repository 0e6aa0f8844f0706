#include "camimu/core/log.hpp"

#include <atomic>
#include <cstdio>
#include <mutex>

namespace camimu::log {
namespace {
std::atomic<int> g_level{static_cast<int>(Level::warn)};
std::mutex g_mutex;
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

void set_level(Level l) { g_level = static_cast<int>(l); }
Level level() { return static_cast<Level>(g_level.load()); }

void write(Level l, const std::string& message) {
  if (static_cast<int>(l) < g_level.load()) return;
  std::lock_guard<std::mutex> lock(g_mutex);
  std::fprintf(stderr, "camimu: %s%s\n", prefix(l), message.c_str());
}

}  // namespace camimu::log
