// The one logger: levelled messages on stderr. Library code logs only through it.
//
// The level belongs to the calling thread (no process-wide level): the app sets it on its main
// thread, a scope (log::Scoped) changes it for the work it runs, and work the library hands to
// another thread runs at the level of the thread that handed it over (log::carry; parallel.hpp,
// the batch workers and the std::async tasks use it). So one batch job's quieted trial solves
// cannot silence another job's warnings (docs/hardening.md "Threads").
#pragma once
#include <sstream>
#include <string>
#include <utility>

namespace camimu::log {

// progress: the stage a long run is in (calibrate, inspect). app/main.cpp shows it on a terminal
// (and with -v), not when stderr is a file or pipe (tests, scripts) nor under batch or -q.
enum class Level { debug = 0, info = 1, progress = 2, warn = 3, error = 4, quiet = 5 };

// This thread's level (warn on a thread nobody set it on).
void set_level(Level level);
Level level();
void write(Level level, const std::string& message);

// This thread at `level` for the scope's life; the previous level afterwards.
class Scoped {
 public:
  explicit Scoped(Level l) : saved_(level()) { set_level(l); }
  ~Scoped() { set_level(saved_); }
  Scoped(const Scoped&) = delete;
  Scoped& operator=(const Scoped&) = delete;

 private:
  Level saved_;
};

// fn wrapped to run at the calling thread's present level on whichever thread calls it.
template <typename Fn>
auto carry(Fn fn) {
  return [l = level(), fn = std::move(fn)](auto&&... args) mutable -> decltype(auto) {
    const Scoped scope(l);
    return fn(std::forward<decltype(args)>(args)...);
  };
}

inline void debug(const std::string& m) { write(Level::debug, m); }
inline void info(const std::string& m) { write(Level::info, m); }
inline void progress(const std::string& m) { write(Level::progress, m); }
inline void warn(const std::string& m) { write(Level::warn, m); }
inline void error(const std::string& m) { write(Level::error, m); }

}  // namespace camimu::log
