#!/usr/bin/env bash
# Runs configs/slurm_array.sh on a real one-node Slurm started here (munged, slurmctld, slurmd, all
# private to a temp dir: own munge key and socket, own slurm.conf, free ports), and checks that
#   (a) every manifest job ran exactly once across the array tasks,
#   (b) the shard summaries merged as the script's comment says equal a local `camimu batch` run,
#   (c) resubmitting the same array (--resume) skips every job and re-runs none.
# Usage: slurm_array_test.sh CAMIMU_BINARY SOURCE_DIR
# Exit 77 (ctest: skipped) without slurm-wlm/munge or when the daemons cannot start; with CI=true
# a start failure is exit 1, so CI cannot skip silently once the packages are installed.
set -euo pipefail

BIN=$(readlink -f "${1:?usage: $0 CAMIMU_BINARY SOURCE_DIR}")
SRC=$(readlink -f "${2:?usage: $0 CAMIMU_BINARY SOURCE_DIR}")
NJOBS=7    # manifest jobs; with NSHARDS=3 the shards hold 3, 2 and 2 jobs
NSHARDS=3  # array size = shard count

skip() { echo "Slurm.ArrayRunsEveryJobOnce skipped: $*"; exit 77; }
fail() { echo "Slurm.ArrayRunsEveryJobOnce FAILED: $*" >&2; exit 1; }
cannot_start() {
  [ "${CI:-}" = true ] && fail "CI=true and Slurm is installed, but $*"
  skip "$*"
}

for c in munged munge mungekey slurmctld slurmd sbatch sinfo scancel; do
  command -v "$c" >/dev/null 2>&1 || skip "'$c' not found (apt-get install slurm-wlm munge)"
done
[ "$(id -u)" = 0 ] || cannot_start "the test must run as root to start slurmctld/slurmd (SlurmUser=root)"

T=$(mktemp -d /tmp/camimu-slurm.XXXXXX)
PIDS=()  # daemons this test started, stopped in reverse order
cleanup() {
  local rc=$?
  set +e
  # Cancel anything still queued or running on this test's own controller (never another cluster).
  [ -f "$T/slurm.conf" ] && SLURM_CONF=$T/slurm.conf scancel --quiet --user=root >/dev/null 2>&1
  local i
  for ((i = ${#PIDS[@]} - 1; i >= 0; i--)); do kill "${PIDS[i]}" 2>/dev/null; done
  for ((i = ${#PIDS[@]} - 1; i >= 0; i--)); do
    local n=0
    while kill -0 "${PIDS[i]}" 2>/dev/null && [ $n -lt 50 ]; do sleep 0.1; n=$((n + 1)); done
    kill -9 "${PIDS[i]}" 2>/dev/null
    wait "${PIDS[i]}" 2>/dev/null
  done
  if [ $rc -ne 0 ] && [ $rc -ne 77 ]; then  # show the daemons' logs on failure
    for f in "$T"/log/*.log; do [ -f "$f" ] && { echo "--- $f (last 20 lines)"; tail -n 20 "$f"; }; done >&2
  fi
  rm -rf "$T"
  exit $rc
}
trap cleanup EXIT
trap 'exit 1' INT TERM HUP

mkdir -p "$T"/munge "$T"/state "$T"/spool "$T"/log "$T"/run "$T"/work
chmod 0700 "$T"/munge

# --- munge: a private key and socket, so a system munged (if any) is neither used nor disturbed.
mungekey --create --keyfile="$T/munge/munge.key" >/dev/null 2>&1 ||
  dd if=/dev/urandom of="$T/munge/munge.key" bs=1024 count=1 status=none
chmod 0400 "$T/munge/munge.key"
SOCK=$T/munge/munge.socket
munged --foreground --force --key-file="$T/munge/munge.key" --socket="$SOCK" \
  --pid-file="$T/run/munged.pid" --seed-file="$T/munge/munged.seed" \
  --log-file="$T/log/munged.log" </dev/null >"$T/log/munged.out" 2>&1 &
PIDS+=($!)
# Bounded waits below poll for a state; they never assume how long anything takes.
wait_for() {  # wait_for WHAT CMD...: up to 60 s for CMD to succeed
  local what=$1 n=0
  shift
  until "$@" >/dev/null 2>&1; do
    n=$((n + 1))
    [ $n -le 120 ] || return 1
    kill -0 "${PIDS[-1]}" 2>/dev/null || { echo "$what exited" >&2; return 1; }
    sleep 0.5
  done
}
munge_ok() { munge -n -S "$SOCK" | unmunge -S "$SOCK"; }
wait_for munged munge_ok || cannot_start "munged did not start ($(tail -n 1 "$T/log/munged.out" "$T/log/munged.log" 2>/dev/null | tr '\n' ' '))"

# --- slurm.conf: one node (this machine), ports that nothing listens on.
port_free() {
  if command -v ss >/dev/null 2>&1; then
    [ -z "$(ss -Htan "( sport = :$1 )" 2>/dev/null)" ]
  else
    ! (exec 3<>"/dev/tcp/127.0.0.1/$1") 2>/dev/null
  fi
}
pick_port() {
  local p=$((20000 + RANDOM % 30000))
  until port_free $p && [ "$p" != "${2:-}" ]; do p=$((20000 + RANDOM % 30000)); done
  echo $p
}
CTLD_PORT=$(pick_port)
SLURMD_PORT=$(pick_port "" "$CTLD_PORT")
H=$(hostname -s)
NCPU=$(nproc)
MEM_MB=$(awk '/^MemAvailable:/ {print int($2 / 1024 * 0.9)}' /proc/meminfo)
[ "${MEM_MB:-0}" -ge "$((NCPU * 1024))" ] || MEM_MB=$((NCPU * 1024))  # the script asks 1G per CPU
cat >"$T/slurm.conf" <<EOF
ClusterName=camimutest
SlurmctldHost=$H(127.0.0.1)
SlurmctldPort=$CTLD_PORT
SlurmdPort=$SLURMD_PORT
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$SOCK
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
MpiDefault=none
ReturnToService=2
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
StateSaveLocation=$T/state
SlurmdSpoolDir=$T/spool
SlurmctldPidFile=$T/run/slurmctld.pid
SlurmdPidFile=$T/run/slurmd.pid
SlurmctldLogFile=$T/log/slurmctld.log
SlurmdLogFile=$T/log/slurmd.log
NodeName=$H NodeAddr=127.0.0.1 CPUs=$NCPU RealMemory=$MEM_MB State=UNKNOWN
PartitionName=camimutest Nodes=$H Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF=$T/slurm.conf

slurmctld -D -f "$SLURM_CONF" </dev/null >"$T/log/slurmctld.out" 2>&1 &
PIDS+=($!)
wait_for slurmctld scontrol ping || cannot_start "slurmctld did not start ($(tail -n 1 "$T/log/slurmctld.log" 2>/dev/null))"
slurmd -D -f "$SLURM_CONF" -N "$H" </dev/null >"$T/log/slurmd.out" 2>&1 &
PIDS+=($!)
node_idle() { [ "$(sinfo -h -n "$H" -o %t)" = idle ]; }
wait_for slurmd node_idle || cannot_start "node $H not idle in sinfo: $(sinfo -h -n "$H" -o '%t %E' 2>&1) ($(tail -n 1 "$T/log/slurmd.log" 2>/dev/null))"
echo "Slurm up: node $H idle, $NCPU CPUs, ports $CTLD_PORT/$SLURMD_PORT, in $T"

# --- the manifest: NJOBS short simulations (10 s of data, well under a second per job).
W=$T/work
cd "$W"
printf 'preset: full\nduration_s: 10\n' >sim.yaml
echo "jobs:" >manifest.yaml
for i in $(seq 1 $NJOBS); do
  "$BIN" simulate --config sim.yaml --seed "$i" --output-dir "data/sim$i" >/dev/null
  echo "  - {name: sim$i, imu: data/sim$i/imu.csv, trajectory: data/sim$i/trajectory.tum}" >>manifest.yaml
done

# --- the script as shipped, scaled down: NSHARDS tasks, 1 CPU each, this build's binary.
bin_sed=$(printf '%s' "$BIN" | sed 's/[&|\\]/\\&/g')
sed -e "s|^#SBATCH --array=1-100\$|#SBATCH --array=1-$NSHARDS|" \
    -e "s|--cpus-per-task=4\$|--cpus-per-task=1|" \
    -e "s|^camimu batch |\"$bin_sed\" batch |" \
    -e "s|}/100\"|}/$NSHARDS\"|" \
    -e "s|-of-100\\.csv|-of-$NSHARDS.csv|" \
    "$SRC/configs/slurm_array.sh" >slurm_array.sh
grep -q "^#SBATCH --array=1-$NSHARDS\$" slurm_array.sh &&
  grep -q -- "--cpus-per-task=1\$" slurm_array.sh &&
  grep -qF "\"$BIN\" batch manifest.yaml" slurm_array.sh &&
  grep -qF "}/$NSHARDS\"" slurm_array.sh ||
  fail "configs/slurm_array.sh no longer has the lines this test adapts (--array=1-100, --cpus-per-task=4, 'camimu batch', /100)"

# Submit as the script and docs/batch.md say: from the manifest's folder, logs/ made first (Slurm
# opens --output=logs/... before the script runs; without the folder every task fails unlogged).
submit() {  # prints the array job id; sbatch --wait exits with the highest task exit code
  local out rc=0
  out=$(sbatch --parsable --wait slurm_array.sh) || rc=$?
  [ $rc -eq 0 ] || fail "sbatch --wait exited $rc (array job ${out%%;*}); logs: $(cat logs/* 2>/dev/null | tail -n 20)"
  echo "${out%%;*}"
}
mkdir -p logs
JOB1=$(submit)

# (a) every job ran exactly once: NSHARDS shard summaries, each with the jobs i mod N = K-1, every
# name exactly once overall, NJOBS rows in total, one results folder per job and none else.
shopt -s nullglob
f=(out/summary.shard-*-of-$NSHARDS.csv)
[ ${#f[@]} -eq $NSHARDS ] || fail "expected $NSHARDS shard summaries, found: ${f[*]:-none}"
rows() { for x in "$@"; do tail -n +2 "$x"; done; }
names=$(rows "${f[@]}" | cut -d, -f1 | sort)
[ "$names" = "$(seq 1 $NJOBS | sed 's/^/sim/' | sort)" ] ||
  fail "jobs across the shards are not each job exactly once: $(echo "$names" | uniq -c | tr '\n' ' ')"
for k in $(seq 1 $NSHARDS); do
  want=$(for i in $(seq 1 $NJOBS); do if [ $(((i - 1) % NSHARDS)) -eq $((k - 1)) ]; then echo sim$i; fi; done)
  got=$(rows "out/summary.shard-$k-of-$NSHARDS.csv" | cut -d, -f1)
  [ "$got" = "$want" ] || fail "shard $k ran [$(echo $got)], expected [$(echo $want)]"
  [ -e "logs/camimu-${JOB1}_$k.out" ] || fail "no Slurm log logs/camimu-${JOB1}_$k.out"
done
dirs=$(find out -mindepth 1 -maxdepth 1 -type d -printf '%f\n' | sort)
[ "$dirs" = "$names" ] || fail "out/ job folders [$(echo $dirs)] differ from the jobs [$(echo $names)]"
for n in $names; do [ -f "out/$n/calibration.yaml" ] && [ -f "out/$n/job.yaml" ] || fail "out/$n has no results"; done
notok=$(rows "${f[@]}" | awk -F, '$2 != "ok" { print $1 ": " $2 }')
[ -z "$notok" ] || fail "jobs did not end ok: $notok"

# (b) merge exactly as the script's comment says, then compare with a local run of the same
# manifest. Dropped column: wall_time_s (each job's measured run time, differs run to run). Every
# other column is compared: the jobs are deterministic (single-threaded solver, no clocks in the
# results), so name, status, exit code, the estimates, sigmas and residuals are identical, and
# message is empty for ok jobs. Rows are sorted by name (merged rows come grouped by shard).
# The merge command is taken from the script's comment itself (the "#   f=(out/summary.shard-..." line).
merge=$(sed -n 's/^#   \(f=(out\/summary\.shard-.*> out\/summary\.csv\)$/\1/p' slurm_array.sh)
[ -n "$merge" ] || fail "no merge command (#   f=(out/summary.shard-... > out/summary.csv) in configs/slurm_array.sh"
eval "$merge"
"$BIN" batch manifest.yaml --output-dir local -q >/dev/null
normalize() {  # drop wall_time_s, header first, rows sorted by name
  awk -F, -v OFS=, 'NR == 1 { n = NF; for (i = 1; i <= NF; i++) if ($i == "wall_time_s") drop = i
                               if (!drop) { print "no wall_time_s column" > "/dev/stderr"; exit 1 } }
                    NF != n { print FILENAME ":" NR ": " NF " fields, header has " n > "/dev/stderr"; exit 1 }
                    { s = ""; for (i = 1; i <= NF; i++) if (i != drop) s = s (s == "" ? "" : OFS) $i
                      print (NR == 1 ? "0" : "1") "\t" s }' "$1" | sort -t $'\t' -k1,1 -k2 | cut -f2-
}
normalize out/summary.csv >merged.norm
normalize local/summary.csv >local.norm
diff merged.norm local.norm >&2 || fail "merged shard summaries differ from a local run (diff above)"

# (c) resubmit the same array: --resume must skip every job and run none again. Job results get an
# old mtime first; a re-run would remove and rewrite them (docs/batch.md), giving a new one.
mkdir first && cp "${f[@]}" first/
find out -mindepth 2 \( -name job.yaml -o -name calibration.yaml \) -exec touch -d '2001-01-01 00:00:00' {} +
JOB2=$(submit)
f=(out/summary.shard-*-of-$NSHARDS.csv)
[ ${#f[@]} -eq $NSHARDS ] || fail "resubmission: expected $NSHARDS shard summaries, found ${#f[@]}"
[ "$(rows "${f[@]}" | cut -d, -f1 | sort)" = "$names" ] || fail "resubmission: jobs differ from the first run"
notskipped=$(rows "${f[@]}" | awk -F, '$2 != "skipped (resume)" { print $1 ": " $2 }')
[ -z "$notskipped" ] || fail "resubmission (job $JOB2) re-ran jobs instead of skipping: $notskipped"
rewritten=$(find out -mindepth 2 \( -name job.yaml -o -name calibration.yaml \) -newermt '2001-01-02')
[ -z "$rewritten" ] || fail "resubmission rewrote results: $rewritten"

echo "Slurm.ArrayRunsEveryJobOnce: $NJOBS jobs over $NSHARDS array tasks (jobs $JOB1, $JOB2): each ran once," \
  "merged summary = local run, resubmission skipped all"
