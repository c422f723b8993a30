#!/usr/bin/env bash
# The Slurm engine of `dpslam sweep` against a real single-node Slurm (issue 14):
#   slurm_sweep_test.sh DPSLAM SWEEP.yaml OUT
# writes a minimal slurm.conf for this host under OUT, starts munged, slurmctld and slurmd on
# private sockets and ports, submits the sweep with `--engine slurm`, waits for the job array,
# collects it, runs the same sweep with the local engine, and checks that every run folder has
# the same files and a byte-identical metrics.json. When the daemons are not installed or do
# not start, it says why and exits 77 (ctest SKIP_RETURN_CODE): a skip, never a pass.
set -uo pipefail
dpslam=$1
sweep=$2
out=$3

skip() {
  echo "SKIPPED: $*"
  exit 77
}
fail() {
  echo "FAILED: $*"
  exit 1
}

for tool in munged mungekey slurmctld slurmd sbatch squeue sinfo; do
  command -v "$tool" >/dev/null 2>&1 || skip "$tool is not installed (Debian: apt-get install slurm-wlm munge)"
done
[ "$(id -u)" -eq 0 ] || skip "starting munged, slurmctld and slurmd as this test does needs root"

rm -rf "$out"
mkdir -p "$out"/{etc,state,spool,log,run}
out=$(cd "$out" && pwd)
host=$(hostname -s)
cpus=$(nproc)
memory_mb=$(awk '/MemTotal/ {print int($2 / 1024 / 2)}' /proc/meminfo)
# Ports of our own (not the default 6817/6818), from the process id, so that two runs of this
# test or a system Slurm do not meet.
ctld_port=$((20000 + ($$ % 20000)))
slurmd_port=$((ctld_port + 1))

pids=()
cleanup() {
  for pid in "${pids[@]}"; do kill "$pid" 2>/dev/null; done
  for pid in "${pids[@]}"; do wait "$pid" 2>/dev/null; done
}
trap cleanup EXIT

mungekey --create --keyfile="$out/etc/munge.key" --force >/dev/null 2>&1 ||
  skip "mungekey could not create a key"
chmod 0400 "$out/etc/munge.key"
munged --foreground --force --socket="$out/run/munge.socket" --key-file="$out/etc/munge.key" \
  --pid-file="$out/run/munged.pid" --log-file="$out/log/munged.log" \
  --seed-file="$out/run/munged.seed" >/dev/null 2>&1 &
pids+=($!)

cat >"$out/etc/slurm.conf" <<EOF
ClusterName=dpslamtest
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
AuthType=auth/munge
AuthInfo=socket=$out/run/munge.socket
CredType=cred/munge
SlurmUser=root
SlurmdUser=root
StateSaveLocation=$out/state
SlurmdSpoolDir=$out/spool/%n
SlurmctldPidFile=$out/run/slurmctld.pid
SlurmdPidFile=$out/run/slurmd.pid
SlurmctldLogFile=$out/log/slurmctld.log
SlurmdLogFile=$out/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
MpiDefault=none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
JobCompType=jobcomp/none
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$memory_mb State=UNKNOWN
PartitionName=test Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF="$out/etc/slurm.conf"

tail_logs() {
  for log in "$out"/log/*.log; do
    echo "--- $log"
    tail -n 15 "$log"
  done
}

slurmctld -D -c -f "$SLURM_CONF" >"$out/log/slurmctld.out" 2>&1 &
pids+=($!)
slurmd -D -f "$SLURM_CONF" >"$out/log/slurmd.out" 2>&1 &
pids+=($!)

# The node must come up idle; if it does not within a minute the daemons cannot run here.
state=""
for _ in $(seq 1 120); do
  state=$(sinfo -h -n "$host" -o %t 2>/dev/null | head -n 1)
  [ "$state" = "idle" ] && break
  sleep 0.5
done
if [ "$state" != "idle" ]; then
  tail_logs
  skip "the Slurm daemons did not bring node $host up (state '${state:-none}'); logs above"
fi
echo "slurm: node $host idle (ports $ctld_port/$slurmd_port)"

# The batch script must run the very program under test.
"$dpslam" sweep "$sweep" -o "$out/slurm" --engine slurm --array-throttle 2 ||
  fail "submitting the sweep failed"
job=$(sed -n 1p "$out/slurm/slurm/sbatch.out")
[ -n "$job" ] || fail "sbatch gave no job id"
echo "slurm: job $job submitted"
while [ -n "$(squeue -h -j "$job" 2>/dev/null)" ]; do sleep 1; done
echo "slurm: job $job done"

"$dpslam" sweep --collect "$out/slurm"
collect_code=$?
[ "$collect_code" -eq 0 ] || [ "$collect_code" -eq 3 ] || {
  cat "$out"/slurm/slurm/task-*.out
  fail "collect exited $collect_code: not every array task completed its run"
}

"$dpslam" sweep "$sweep" -o "$out/local" --jobs 2 -q
local_code=$?
[ "$local_code" -eq "$collect_code" ] || fail "local sweep exited $local_code, Slurm $collect_code"

runs=0
for run in "$out"/local/runs/*/*/seed-*; do
  rel=${run#"$out/local/"}
  [ -f "$out/slurm/$rel/metrics.json" ] || fail "$rel: no metrics.json from Slurm"
  cmp "$run/metrics.json" "$out/slurm/$rel/metrics.json" || fail "$rel: metrics.json differs"
  diff <(cd "$run" && ls -A | sort) <(cd "$out/slurm/$rel" && ls -A | sort) ||
    fail "$rel: the run folders hold different files"
  runs=$((runs + 1))
done
[ "$runs" -gt 0 ] || fail "no run folders"
echo "slurm: $runs run folders identical to the local engine's (metrics.json byte for byte)"
