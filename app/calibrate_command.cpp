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
#include "camimu/pipeline/calibrate_options.hpp"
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
  std::string output_dir;
  std::vector<std::string> exports;
  bool fix_clock_drift = false;
  // The flags of pipeline/calibrate_options.hpp's tables, row by row.
  std::array<std::optional<double>, std::tuple_size_v<decltype(kNumberOptions)>> numbers;
  std::array<bool, std::tuple_size_v<decltype(kSwitchOptions)>> switches{};
  std::array<std::optional<std::string>, std::tuple_size_v<decltype(kChoiceOptions)>> choices;
  QualityGates gates;  // the numeric gates (kGateOptions)
};

CalibrateConfig make_config(const CalibrateArgs& a) {
  CalibrateConfig c = config_from(a.input);
  if (!a.output_dir.empty()) c.output_dir = a.output_dir;
  for (const auto& e : a.exports) c.exports.push_back(e);
  for (size_t i = 0; i < kSwitchOptions.size(); ++i)
    if (a.switches[i]) kSwitchOptions[i].set(c, kSwitchOptions[i].flag_sets);
  for (size_t i = 0; i < kChoiceOptions.size(); ++i)
    if (a.choices[i]) kChoiceOptions[i].set(c, *a.choices[i]);  // CLI::IsMember checked the word
  if (a.fix_clock_drift) c.clock_drift = DriftMode::fixed;
  for (size_t i = 0; i < kNumberOptions.size(); ++i)
    if (a.numbers[i]) kNumberOptions[i].set(c, *a.numbers[i]);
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
  sub->add_option("--output-dir,-o", args->output_dir, "Directory for the results");
  sub->add_option("--export", args->exports, "Extra output format (repeatable)");
  // The tables' flags (pipeline/calibrate_options.hpp), row by row.
  for (size_t i = 0; i < kChoiceOptions.size(); ++i)
    sub->add_option(kChoiceOptions[i].flag, args->choices[i], kChoiceOptions[i].help)
        ->check(CLI::IsMember(choice_words(kChoiceOptions[i])));
  sub->add_flag("--fix-clock-drift", args->fix_clock_drift, "Hold clock_drift_ppm at 0 (same as --clock-drift fixed)");
  for (size_t i = 0; i < kSwitchOptions.size(); ++i)
    sub->add_flag(kSwitchOptions[i].flag, args->switches[i], kSwitchOptions[i].help);
  for (size_t i = 0; i < kNumberOptions.size(); ++i) {
    const NumberOption& o = kNumberOptions[i];
    CLI::Option* opt = sub->add_option(o.flag, args->numbers[i], o.help);
    if (o.not_positive) opt->check(CLI::PositiveNumber);
  }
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
