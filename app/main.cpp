// camimu entry point: parses the command line, runs one subcommand, maps errors to exit codes.
#include <CLI/CLI.hpp>
#include <malloc.h>
#include <unistd.h>

#include <climits>

#include <iostream>
#include <vector>

#include "camimu/core/errors.hpp"
#include "camimu/core/log.hpp"
#include "camimu/core/version.hpp"
#include "commands.hpp"

namespace {
const char* kDescription = R"(camimu: camera-IMU calibration from recorded files (no target, no ROS).

Conventions:
  T_a_b maps frame-b coordinates into frame a: p_a = T_a_b * p_b. T_imu_cam is the camera pose in
  the IMU frame. Quaternions are Hamilton, written with their order (q_imu_cam_xyzw).
  time_offset_s: t_imu = t_cam + time_offset_s (Kalibr's timeshift_cam_imu). A coarse clock-base
  difference is reported separately as clock_offset_s.
  scale: metric = scale * trajectory units.

Exit codes:
  0 calibrated   1 internal error   2 usage, config or input error
  3 calibration not trustworthy (not converged, or a parameter unobservable)
  4 a requested quality gate failed)";
}  // namespace

int main(int argc, char** argv) {
  // Keep freed memory in the process: a run makes and frees buffers of 0.1-0.5 GB several times
  // on long recordings (the IMU samples' vector as it grows, each interval set, the alignment's
  // gyro orientation). glibc maps each such buffer from the kernel and unmaps it when freed, so every
  // 4 KiB page faults again when the next buffer touches it. Without mmap for the main arena and
  // without trimming, the next buffer reuses the freed pages. Measured (docs/performance.md, tenth
  // round): 1 h at 1 kHz 3.83 -> 3.30 s (system time 1.20 -> 0.54 s), peak 1 019 476 ->
  // 1 041 364 KB; MH_01 0.14-0.15 s either way (three runs each). Threads' arenas (batch) still
  // map their largest buffers. Results cannot change: only where memory comes from does.
  mallopt(M_MMAP_MAX, 0);
  mallopt(M_TRIM_THRESHOLD, INT_MAX);
  using namespace camimu::app;
  using camimu::kExitInput, camimu::kExitUntrustworthy, camimu::kExitInternal;
  CLI::App app{kDescription, "camimu"};
  app.set_version_flag("--version", std::string("camimu ") + camimu::kVersion);
  app.require_subcommand(1);
  int verbosity = 0;
  bool quiet = false;
  app.add_flag("-v,--verbose", verbosity, "More log output on stderr (-vv for debug)")->configurable(false);
  app.add_flag("-q,--quiet", quiet, "Only errors on stderr");

  std::vector<Command> commands = {add_calibrate_command(app), add_inspect_command(app), add_simulate_command(app),
                                   add_batch_command(app)};
  for (auto& c : commands) {
    c.sub->add_flag("-v,--verbose", verbosity, "More log output on stderr (-vv for debug)");
    c.sub->add_flag("-q,--quiet", quiet, "Only errors on stderr");
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : kExitInput;
  }
  using camimu::log::Level;
  // The stage names of a long run (log::progress) show on a terminal, or with -v. Not when stderr
  // is a file or a pipe (tests, scripts), nor for batch, whose jobs run in parallel and which
  // prints a line per finished job instead.
  const bool progress = isatty(STDERR_FILENO) != 0 && !app.got_subcommand("batch");
  camimu::log::set_level(quiet            ? Level::error
                         : verbosity >= 2 ? Level::debug
                         : verbosity == 1 ? Level::info
                         : progress       ? Level::progress
                                          : Level::warn);
  try {
    for (auto& c : commands) {
      if (c.sub->parsed()) return c.run();
    }
    return kExitInput;
  } catch (const camimu::InputError& e) {
    camimu::log::error(e.what());
    return kExitInput;
  } catch (const camimu::UsageError& e) {
    camimu::log::error(e.what());
    return kExitInput;
  } catch (const camimu::CalibrationError& e) {
    camimu::log::error(std::string("calibration not trustworthy: ") + e.what());
    return kExitUntrustworthy;
  } catch (const std::exception& e) {
    camimu::log::error(std::string("internal error: ") + e.what());
    return kExitInternal;
  }
}
