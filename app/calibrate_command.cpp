// camimu calibrate: options -> CalibrateConfig -> pipeline -> result files + a short summary.
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <string_view>
#include <tuple>

#include <fmt/format.h>

#include "camimu/core/errors.hpp"
#include "camimu/core/log.hpp"
#include "camimu/pipeline/calibrate.hpp"
#include "camimu/pipeline/gates.hpp"
#include "camimu/pipeline/number_options.hpp"
#include "camimu/pipeline/run_job.hpp"
#include "camimu/report/calibration_yaml.hpp"
#include "camimu/report/write_results.hpp"
#include "commands.hpp"
#include "input_options.hpp"
#include "summary.hpp"

namespace camimu::app {
namespace {

struct CalibrateArgs {
  InputArgs input;
  std::string output_dir, estimate;
  std::vector<std::string> exports;
  bool no_report = false, no_residuals_csv = false, allow_degenerate = false;
  bool fix_time_offset = false, fix_rotation = false, fix_gyro_bias = false, fix_translation = false,
       fix_accel_bias = false, fix_clock_drift = false;
  std::optional<std::string> clock_drift;
  std::array<std::optional<double>, std::tuple_size_v<decltype(kNumberOptions)>> numbers;  // kNumberOptions' flags
  QualityGates gates;  // the numeric gates (kGateOptions)
  std::string loss, imu_intrinsics;
};

CalibrateConfig make_config(const CalibrateArgs& a) {
  CalibrateConfig c = config_from(a.input);
  if (!a.output_dir.empty()) c.output_dir = a.output_dir;
  if (!a.estimate.empty()) c.estimate_full = a.estimate == "full";
  for (const auto& e : a.exports) c.exports.push_back(e);
  if (a.no_report) c.report = false;
  if (a.no_residuals_csv) c.residuals_csv = false;
  if (a.allow_degenerate) c.allow_degenerate = true;
  c.solver.fix_time_offset |= a.fix_time_offset;
  if (a.clock_drift) c.clock_drift = *parse_drift_mode(*a.clock_drift);  // CLI::IsMember checked it
  if (a.fix_clock_drift) c.clock_drift = DriftMode::fixed;
  c.solver.fix_rotation |= a.fix_rotation;
  c.solver.fix_gyro_bias |= a.fix_gyro_bias;
  c.solver.fix_translation |= a.fix_translation;
  c.solver.fix_accel_bias |= a.fix_accel_bias;
  for (size_t i = 0; i < kNumberOptions.size(); ++i)
    if (a.numbers[i]) kNumberOptions[i].set(c, *a.numbers[i]);
  if (!a.loss.empty())
    c.solver.loss = robust_loss_from_name(a.loss).value_or(RobustLoss::none);  // CLI11 checked the name
  if (!a.imu_intrinsics.empty()) c.imu_intrinsics = a.imu_intrinsics;          // CLI11 checked the name
  for (const GateOption& o : kGateOptions)
    if (a.gates.*o.limit) c.gates.*o.limit = a.gates.*o.limit;
  return c;
}

}  // namespace

Command add_calibrate_command(CLI::App& app) {
  auto args = std::make_shared<CalibrateArgs>();
  CLI::App* sub = app.add_subcommand("calibrate", "Calibrate a camera (pose source) against an IMU");
  sub->footer(
      "Every option may also come from --config FILE.yaml (see configs/calibrate_example.yaml);\n"
      "command-line options override the config. Outputs in --output-dir: calibration.yaml,\n"
      "camchain-imucam.yaml (Kalibr), residuals.csv and the requested exports, written atomically.\n"
      "Conventions: p_imu = T_imu_cam * p_cam; t_imu = t_cam + time_offset_s.\n"
      "Exit codes: 0 ok, 1 internal error, 2 usage/config/input error, 3 not trustworthy\n"
      "(not converged, or a parameter unobservable), 4 a quality gate failed.");
  add_input_options(sub, args->input);
  // kNumberOptions' flags, in its order: time_offset's here, beside --fix-time-offset, the rest after --imu-intrinsics.
  auto add_numbers = [&](bool time_offset) {
    for (size_t i = 0; i < kNumberOptions.size(); ++i) {
      const NumberOption& o = kNumberOptions[i];
      if ((std::string_view(o.yaml_map) == "time_offset") != time_offset) continue;
      CLI::Option* opt = sub->add_option(o.flag, args->numbers[i], o.help);
      if (o.not_positive) opt->check(CLI::PositiveNumber);
    }
  };
  sub->add_option("--output-dir,-o", args->output_dir, "Directory for the results");
  sub->add_option("--estimate", args->estimate, "full (default) | rotation-only")
      ->check(CLI::IsMember({"full", "rotation-only"}));
  sub->add_option("--export", args->exports, "Extra output format (repeatable)");
  sub->add_flag("--no-report", args->no_report, "Do not write report.html");
  sub->add_flag("--no-residuals-csv", args->no_residuals_csv, "Do not write residuals.csv");
  sub->add_flag("--allow-degenerate", args->allow_degenerate,
                "Exit 0 even when a parameter is unobservable (status stays 'degenerate')");
  add_numbers(true);
  sub->add_flag("--fix-time-offset", args->fix_time_offset, "Hold time_offset_s at its initial value");
  sub->add_option("--clock-drift", args->clock_drift,
                  "auto (default): estimate the clock drift where the recording determines it; estimate; fixed (0)")
      ->check(CLI::IsMember({"auto", "estimate", "fixed"}));
  sub->add_flag("--fix-clock-drift", args->fix_clock_drift, "Hold clock_drift_ppm at 0 (same as --clock-drift fixed)");
  sub->add_flag("--fix-rotation", args->fix_rotation, "Hold R_imu_cam (needs extrinsic.initial_T_imu_cam)");
  sub->add_flag("--fix-gyro-bias", args->fix_gyro_bias, "Hold the gyro bias at its initial value");
  sub->add_flag("--fix-translation", args->fix_translation, "Hold p_imu_cam at its initial value");
  sub->add_flag("--fix-accel-bias", args->fix_accel_bias, "Hold the accelerometer bias at its initial value");
  sub->add_option("--imu-intrinsics", args->imu_intrinsics,
                  "auto (default: the per-axis accelerometer scale where the motion determines it) | scale (per-axis "
                  "scale of both sensors) | scale-misalignment (also the accelerometer's axis misalignment and the "
                  "whole gyro matrix) | none")
      ->check(CLI::IsMember({"none", "scale", "scale-misalignment", "auto"}));
  add_numbers(false);
  sub->add_option("--loss", args->loss, "huber (default) | cauchy | none")
      ->check(CLI::IsMember({"huber", "cauchy", "none"}));
  for (const GateOption& o : kGateOptions) sub->add_option(gate_flag(o), args->gates.*o.limit, o.help);

  auto run = [args]() -> int {
    CalibrateConfig config = make_config(*args);
    validate_calibrate_config(config);
    check_export_formats(config.exports);
    // An untrustworthy result is not written, so it can never replace earlier good results;
    // the summary and the advice still say what was found and why (pipeline/run_job.hpp).
    const JobOutcome o = run_job(config, output_request(config, config.output_dir, true));
    const CalibrationResult& r = o.result;
    for (const auto& w : r.warnings) log::warn(w);
    print_summary(stdout, r, config.output_dir, o.files);
    {  // per-stage times at -v (calibration.yaml has them too, without the write)
      std::string line = "stage times [s]:";
      for (const auto& [stage, seconds] : r.solver.stage_times_s) line += fmt::format(" {} {:.3f},", stage, seconds);
      log::info(line + fmt::format(" write {:.3f}; total {:.3f}", o.write_s, r.solver.time_s + o.write_s));
    }
    for (const auto& a : r.observability.advice) log::warn(a);
    if (o.exit_code == kExitUntrustworthy) {
      log::error(std::string("calibration not trustworthy: status ") + status_name(r.status) + "; nothing written to " +
                 config.output_dir +
                 (r.status == Status::degenerate ? " (use --allow-degenerate to accept and write it)" : ""));
      return o.exit_code;
    }
    for (const auto& g : o.gate_failures) log::error(g);
    return o.exit_code;
  };
  return {sub, run};
}

}  // namespace camimu::app
