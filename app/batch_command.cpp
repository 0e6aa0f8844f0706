// camimu batch: many calibrations from a manifest (lib/camimu/pipeline/batch.hpp, docs/batch.md).
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <optional>
#include <thread>

#include "camimu/core/log.hpp"
#include "camimu/pipeline/batch.hpp"
#include "camimu/pipeline/gates.hpp"
#include "commands.hpp"

namespace camimu::app {
namespace {

struct BatchArgs {
  std::string manifest, output_dir, shard;
  size_t jobs = 0;  // 0: std::thread::hardware_concurrency()
  bool resume = false;
  BatchGateOverrides gates;  // the numeric gates (kGateOptions)
};

}  // namespace

Command add_batch_command(CLI::App& app) {
  auto args = std::make_shared<BatchArgs>();
  CLI::App* sub = app.add_subcommand("batch", "Calibrate many datasets from a manifest, in parallel");
  sub->footer(
      "Manifest (YAML; docs/batch.md, configs/batch_sample.yaml):\n"
      "  defaults: {...calibrate options, as in a --config file...}      # optional\n"
      "  jobs:\n"
      "    - {name: run1, imu: a/imu0.csv, trajectory: a/traj.tum, ...overrides}\n"
      "imu/trajectory take a path (shorthand for {path: ...}) or the full map; relative paths\n"
      "resolve against the manifest's folder. Results: DIR/<name>/ (as calibrate) + job.yaml,\n"
      "DIR/summary.csv and DIR/summary.md (summary.shard-K-of-N.* with --shard).\n"
      "--shard K/N runs the jobs i (0-based manifest order) with i mod N = K-1; on Slurm\n"
      "use --shard ${SLURM_ARRAY_TASK_ID}/N with #SBATCH --array=1-N (configs/slurm_array.sh).\n"
      "--resume skips a job whose DIR/<name>/ holds results of the same input files (sha256)\n"
      "and the same options (fingerprint in job.yaml); it keeps its previous exit code.\n"
      "Gate options apply to every job and override the manifest's gates.\n"
      "Exit code: 0 when every job exits 0; otherwise the highest job exit code (max), where a\n"
      "job's code is what `camimu calibrate` would return: 1 internal error, 2 input/config\n"
      "error (e.g. a missing file), 3 not trustworthy, 4 a quality gate failed. A manifest error\n"
      "exits 2 before any job runs.");
  sub->add_option("manifest", args->manifest, "Batch manifest (YAML)")->required();
  sub->add_option("--output-dir,-o", args->output_dir, "Directory for DIR/<job>/ and the summary")->required();
  sub->add_option("--jobs,-j", args->jobs, "Calibrations in parallel (default: hardware threads)")
      ->check(CLI::PositiveNumber);
  sub->add_option("--shard", args->shard, "Run only slice K of N (1-based), e.g. 2/4");
  sub->add_flag("--resume", args->resume, "Skip jobs whose results match the current inputs and options");
  for (const GateOption& o : kGateOptions) sub->add_option(gate_flag(o), args->gates.*o.limit, o.help);

  auto run = [args]() -> int {
    BatchOptions opt;
    opt.output_dir = args->output_dir;
    if (!args->shard.empty()) opt.shard = parse_shard(args->shard);
    opt.resume = args->resume;
    opt.threads = args->jobs > 0 ? args->jobs : std::max(1u, std::thread::hardware_concurrency());

    const BatchManifest manifest = load_batch_manifest(args->manifest, args->gates);

    const bool progress = isatty(2) && log::level() < log::Level::error;
    const auto t0 = std::chrono::steady_clock::now();
    if (progress)
      opt.on_job_done = [t0](size_t done, size_t total, const BatchJobOutcome&) {
        const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        const double eta = done > 0 ? elapsed / static_cast<double>(done) * static_cast<double>(total - done) : 0.0;
        std::fprintf(stderr, "camimu batch: %zu/%zu done, ETA %.0f s\n", done, total, eta);
      };
    log::info("batch: " + std::to_string(manifest.jobs.size()) + " jobs in " + args->manifest +
              (opt.shard.given ? ", shard " + std::to_string(opt.shard.k) + "/" + std::to_string(opt.shard.n) : "") +
              ", " + std::to_string(opt.threads) + " worker threads");

    const BatchResult r = run_batch(manifest, opt);
    std::fputs(batch_summary_markdown(r.outcomes).c_str(), stdout);
    std::printf("Summary: %s, %s (%.1f s)\n", r.summary_csv_path.c_str(), r.summary_md_path.c_str(), r.wall_time_s);
    std::fflush(stdout);
    return r.exit_code;
  };
  return {sub, run};
}

}  // namespace camimu::app
