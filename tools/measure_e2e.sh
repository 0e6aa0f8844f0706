#!/usr/bin/env bash
# End-to-end wall time and peak RSS of `camimu calibrate` and `camimu inspect` (median of RUNS
# runs, /usr/bin/time).
# Builds nothing. Usage:
#   tools/measure_e2e.sh ./build-bench/app/camimu
# Cases:
#   mh01_full      MH_01_easy imu0 + cam0_groundtruth.tum, --estimate full
#   mh01_rotation  same, --estimate rotation-only
#   mh01_inspect   `camimu inspect` on the same files, layout guessed (issue 19's target: < 2 s)
#   sim1h_full     1 h, 1 kHz IMU / 30 Hz camera, preset full (written once to $SIM_DIR by `camimu simulate`)
# Environment: RUNS (5), TIMEOUT_S per run (300), EUROC_DIR (/work/shared/data/euroc),
#   SIM_DIR (/tmp/camimu_e2e_sim1h), OUT_DIR (/tmp/camimu_e2e_out), SKIP_SIM=1 to skip the 1-hour case,
#   CALIB_ARGS extra arguments for every calibrate run.
# A run that hits the timeout is reported as ">TIMEOUT_S"; a non-zero exit code is shown with the results.
set -euo pipefail

if [[ $# -lt 1 || ! -x "$1" ]]; then
  echo "usage: $0 PATH/TO/camimu" >&2
  exit 2
fi
CAMIMU=$(realpath "$1")
RUNS=${RUNS:-5}
TIMEOUT_S=${TIMEOUT_S:-300}
EUROC_DIR=${EUROC_DIR:-/work/shared/data/euroc}
SIM_DIR=${SIM_DIR:-/tmp/camimu_e2e_sim1h}
OUT_DIR=${OUT_DIR:-/tmp/camimu_e2e_out}
TIME=/usr/bin/time
[[ -x $TIME ]] || { echo "$TIME not found (apt-get install time)" >&2; exit 2; }

MH_IMU=$EUROC_DIR/MH_01_easy/mav0/imu0/data.csv
MH_TRAJ=$EUROC_DIR/MH_01_easy/cam0_groundtruth.tum

median() { sort -g | awk '{v[NR]=$1} END {if (NR==0) {print "nan"} else if (NR%2) {print v[(NR+1)/2]} else {print (v[NR/2]+v[NR/2+1])/2}}'; }

# measure NAME ARGS...: runs `camimu calibrate ARGS` RUNS times; prints one result line.
# NAME ending in _inspect runs `camimu inspect ARGS` instead (no output directory).
measure() {
  local name=$1
  shift
  local command=(calibrate) output=(-o)
  if [[ $name == *_inspect ]]; then command=(inspect); output=(); fi
  local walls=() rss=() codes=() timeouts=0
  for ((i = 1; i <= RUNS; i++)); do
    local tf out rc=0
    tf=$(mktemp)
    out=$OUT_DIR/$name
    rm -rf "$out"
    [[ ${#output[@]} -gt 0 ]] && output=(-o "$out")
    $TIME -f "%e %M" -o "$tf" timeout "$TIMEOUT_S" "$CAMIMU" "${command[@]}" "$@" "${output[@]}" ${CALIB_ARGS:-} \
      >"$OUT_DIR/$name.stdout" 2>"$OUT_DIR/$name.stderr" || rc=$?
    # /usr/bin/time writes "Command exited with non-zero status N" first on failure; the last line is ours.
    w=nan m=0
    read -r w m < <(tail -n 1 "$tf") || true
    rm -f "$tf"
    if [[ $rc -eq 124 ]]; then
      timeouts=$((timeouts + 1))
      echo "  $name run $i: timed out after ${TIMEOUT_S} s" >&2
      break  # further runs would time out too
    fi
    walls+=("$w")
    rss+=("$m")
    codes+=("$rc")
    echo "  $name run $i: ${w} s, $((m / 1024)) MiB, exit $rc" >&2
  done
  if [[ ${#walls[@]} -eq 0 ]]; then
    printf '%-15s %12s %14s %6s  %s\n' "$name" ">${TIMEOUT_S}" "-" "0" "timed out"
    return
  fi
  local mw mr
  mw=$(printf '%s\n' "${walls[@]}" | median)
  mr=$(printf '%s\n' "${rss[@]}" | median)
  printf '%-15s %12s %14.1f %6d  exit codes: %s%s\n' "$name" "$mw" "$(awk -v k="$mr" 'BEGIN {print k / 1024}')" \
    "${#walls[@]}" "${codes[*]}" "$([[ $timeouts -gt 0 ]] && echo ", $timeouts timed out")"
}

mkdir -p "$OUT_DIR"
echo "camimu: $CAMIMU ($("$CAMIMU" --version 2>/dev/null || true))"
echo "host: $(nproc) cores, load average: $(cut -d' ' -f1-3 /proc/loadavg)"
echo "runs per case: $RUNS, timeout per run: ${TIMEOUT_S} s"

results=()
if [[ -f $MH_IMU && -f $MH_TRAJ ]]; then
  results+=("$(measure mh01_full --imu "$MH_IMU" --trajectory "$MH_TRAJ" --estimate full)")
  results+=("$(measure mh01_rotation --imu "$MH_IMU" --trajectory "$MH_TRAJ" --estimate rotation-only)")
  results+=("$(CALIB_ARGS= measure mh01_inspect --imu "$MH_IMU" --trajectory "$MH_TRAJ")")
else
  echo "MH_01_easy not found under $EUROC_DIR: skipping the EuRoC cases" >&2
fi

if [[ ${SKIP_SIM:-0} != 1 ]]; then
  if [[ ! -f $SIM_DIR/.complete ]]; then
    rm -rf "$SIM_DIR"
    mkdir -p "$SIM_DIR"
    cat >"$SIM_DIR.yaml" <<'EOF'
preset: full
duration_s: 3600
imu:
  rate_hz: 1000
camera:
  rate_hz: 30
EOF
    echo "simulating 1 h @ 1 kHz / 30 Hz into $SIM_DIR (not timed) ..." >&2
    "$CAMIMU" simulate --config "$SIM_DIR.yaml" --output-dir "$SIM_DIR" >/dev/null
    touch "$SIM_DIR/.complete"
  fi
  results+=("$(measure sim1h_full --imu "$SIM_DIR/imu.csv" --trajectory "$SIM_DIR/trajectory.tum" --estimate full)")
fi

echo
printf '%-15s %12s %14s %6s  %s\n' "case" "median_wall_s" "median_rss_MiB" "runs" "notes"
printf '%s\n' "${results[@]}"
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)"
