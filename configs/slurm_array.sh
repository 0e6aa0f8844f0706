#!/bin/bash
# camimu batch on a Slurm cluster: one array task per shard, every job in exactly one shard.
#   mkdir -p logs && sbatch configs/slurm_array.sh     (from the folder holding manifest.yaml)
# logs/ must exist before sbatch: Slurm opens --output/--error before this script runs, and without
# the folder every task fails at once with no log at all (seen on Slurm 22.05).
# Task K runs the manifest's jobs i (0-based) with i mod 100 = K-1 and writes out/<job>/ plus
# out/summary.shard-K-of-100.csv/.md. --resume makes a re-submitted array (after a node failure,
# a timeout or a changed manifest) redo only the jobs whose inputs or options changed or that
# have no finished result; the others are reported as "skipped (resume)".
#SBATCH --job-name=camimu-batch
#SBATCH --array=1-100
#SBATCH --cpus-per-task=4
#SBATCH --mem-per-cpu=1G
#SBATCH --time=01:00:00
#SBATCH --output=logs/camimu-%A_%a.out
#SBATCH --error=logs/camimu-%A_%a.err
set -u
mkdir -p out

# Each calibration is single-threaded (solver.threads defaults to 1); the task's CPUs run jobs in parallel.
camimu batch manifest.yaml --output-dir out \
  --shard "${SLURM_ARRAY_TASK_ID}/100" --resume --jobs "${SLURM_CPUS_PER_TASK:-1}" -q
status=$?
# Exit code of this task: 0 all jobs ok, else the highest job code (2 input, 3 untrustworthy, 4 gate).
exit $status

# Merge after the whole array has finished, e.g. with a dependent job
#   sbatch --dependency=afterany:<array job id> --wrap 'bash merge.sh'
# where merging the shard summaries is one header plus every shard's rows (bash, not sh: an array):
#   f=(out/summary.shard-*-of-100.csv); { head -n1 "${f[0]}"; for x in "${f[@]}"; do tail -n +2 "$x"; done; } > out/summary.csv
# (rows come grouped by shard; sort by name, or re-run `camimu batch manifest.yaml --output-dir out
# --resume` once without --shard: every finished job is skipped and summary.csv/.md list all jobs
# in manifest order).
