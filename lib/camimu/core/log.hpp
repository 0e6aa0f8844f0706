// The one logger: levelled messages on stderr. Library code logs only through it.
#pragma once
#include <sstream>
#include <string>

namespace camimu::log {

// progress: the stage a long run is in (calibrate, inspect). app/main.cpp shows it on a terminal
// (and with -v), not when stderr is a file or pipe (tests, scripts) nor under batch or -q.
enum class Level { debug = 0, info = 1, progress = 2, warn = 3, error = 4, quiet = 5 };

void set_level(Level level);
Level level();
void write(Level level, const std::string& message);

inline void debug(const std::string& m) { write(Level::debug, m); }
inline void info(const std::string& m) { write(Level::info, m); }
inline void progress(const std::string& m) { write(Level::progress, m); }
inline void warn(const std::string& m) { write(Level::warn, m); }
inline void error(const std::string& m) { write(Level::error, m); }

}  // namespace camimu::log
