#!/usr/bin/env bash
# Interleaved wall-time comparison of two camimu binaries on the shared MH_01 ground-truth case
# (full calibration, default options): N runs each, alternating, then the median of each.
# Usage: tools/any_rig/bench_pair.sh BIN_A BIN_B [N] [SHARED_DATA_DIR]
set -euo pipefail
A=$1 B=$2 N=${3:-11} D=${4:-$(cd "$(dirname "$0")/../../.." && pwd)/shared/data}
MH=$D/euroc/MH_01_easy
out=$(mktemp -d)
run() { local s e; s=$(date +%s.%N); "$1" calibrate --imu "$MH/mav0/imu0/data.csv" --trajectory "$MH/cam0_groundtruth.tum" \
  --trajectory-format tum --output-dir "$out/o" -q >/dev/null 2>&1 || true; e=$(date +%s.%N); echo "$e - $s" | bc; }
ta=() tb=()
for i in $(seq "$N"); do ta+=("$(run "$A")"); tb+=("$(run "$B")"); done
med() { printf '%s\n' "$@" | sort -n | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'; }
ma=$(med "${ta[@]}") mb=$(med "${tb[@]}")
echo "A $A median ${ma} s; B $B median ${mb} s; B/A $(echo "scale=3; $mb / $ma" | bc)"
rm -rf "$out"
