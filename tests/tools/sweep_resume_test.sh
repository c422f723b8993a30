#!/usr/bin/env bash
# Resuming `dpslam sweep` (issue 14):  sweep_resume_test.sh DPSLAM SWEEP.yaml OUT
# 1. An uninterrupted sweep; run again, it runs nothing and rewrites the same results.csv.
# 2. A sweep stopped with SIGINT, and one killed with SIGKILL, once its first run is complete;
#    no run of theirs is left running, and restarted, each ends with the results.csv of (1).
# 3. A run whose `dpslam run` process is killed is recorded as crashed (signal 9, with its
#    stderr) without stopping the others; the sweep exits 4; the restart runs it again.
# results.csv is compared without the measured columns (wall_s, cpu_s, peak_memory_mb,
# map_wall_s, map_cpu_s), which differ between any two runs.
set -uo pipefail
dpslam=$1
sweep=$2
out=$3
rm -rf "$out"
mkdir -p "$out"

fail() {
  echo "FAILED: $*"
  exit 1
}

# results.csv without the measured columns.
stable_results() {
  awk -F, 'NR == 1 {
             for (i = 1; i <= NF; i++) keep[i] = ($i !~ /^(wall_s|cpu_s|peak_memory_mb|map_wall_s|map_cpu_s)$/)
           }
           {
             line = ""
             for (i = 1; i <= NF; i++) if (keep[i]) line = line (line == "" ? "" : ",") $i
             print line
           }' "$1/results.csv"
}

outcomes() { find "$1/runs" -name outcome.json 2>/dev/null | wc -l; }

# Waits until no process of ours works on folder $1 any more (workers of a killed sweep get
# SIGTERM from the kernel when their parent dies and stop their runs).
wait_for_no_workers() {
  for _ in $(seq 1 200); do
    pgrep -f -- "--run-index [0-9]+ $1( |$)" >/dev/null || pgrep -f -- " -o $1/runs/" >/dev/null || return 0
    sleep 0.1
  done
  pgrep -af -- "$1" || true
  fail "processes still work on $1 after its sweep stopped"
}

"$dpslam" sweep "$sweep" -o "$out/whole" --jobs 2 -q
code=$?
[ "$code" -eq 0 ] || [ "$code" -eq 3 ] || fail "the uninterrupted sweep exited $code"
total=$(outcomes "$out/whole")
[ "$total" -ge 2 ] || fail "the sweep has $total runs; the test needs at least 2"
stable_results "$out/whole" >"$out/whole.csv"
before=$(stat -c %Y "$out"/whole/runs/*/*/*/metrics.json | sort | md5sum)
again=$("$dpslam" sweep "$sweep" -o "$out/whole" --jobs 2)
echo "$again" | grep -q "(ran 0, $total were already complete)" || fail "a second sweep ran again: $again"
after=$(stat -c %Y "$out"/whole/runs/*/*/*/metrics.json | sort | md5sum)
[ "$before" = "$after" ] || fail "a second sweep rewrote run outputs"
cmp <(stable_results "$out/whole") "$out/whole.csv" || fail "re-aggregating changed results.csv"
echo "resume: a finished sweep run again only re-aggregates"

for signal in INT KILL; do
  dir="$out/$signal"
  "$dpslam" sweep "$sweep" -o "$dir" --jobs 1 -q &
  pid=$!
  until [ "$(outcomes "$dir")" -ge 1 ]; do
    kill -0 "$pid" 2>/dev/null || fail "the sweep ended before it could be stopped"
    sleep 0.05
  done
  kill -"$signal" "$pid"
  wait "$pid"
  code=$?
  wait_for_no_workers "$dir"
  done_before=$(outcomes "$dir")
  [ "$done_before" -lt "$total" ] || fail "SIG$signal came too late: every run was complete"
  [ "$signal" = KILL ] || [ "$code" -eq 130 ] || fail "SIGINT: the sweep exited $code, not 130"
  "$dpslam" sweep "$sweep" -o "$dir" --jobs 2 -q
  code=$?
  [ "$code" -eq 0 ] || [ "$code" -eq 3 ] || fail "the restart after SIG$signal exited $code"
  cmp <(stable_results "$dir") "$out/whole.csv" || fail "SIG$signal + restart: results.csv differs"
  echo "resume: SIG$signal after $done_before of $total runs, restarted: same results.csv"
done

dir="$out/crash"
"$dpslam" sweep "$sweep" -o "$dir" --jobs 1 -q &
pid=$!
victim=""
until [ -n "$victim" ]; do
  kill -0 "$pid" 2>/dev/null || fail "the sweep ended before a run could be killed"
  victim=$(pgrep -f -- " run $dir/runs/.* -o $dir/runs/" | head -n 1)
  sleep 0.05
done
kill -KILL "$victim"
wait "$pid"
code=$?
[ "$code" -eq 4 ] || fail "a sweep with a crashed run exited $code, not 4"
grep -l '"status": "crashed"' "$dir"/runs/*/*/*/outcome.json >/dev/null || fail "no run recorded as crashed"
grep -q '"signal": 9' "$dir"/runs/*/*/*/outcome.json || fail "the crash's signal is not recorded"
[ "$(grep -c ',crashed,' "$dir/results.csv")" -eq 1 ] || fail "results.csv does not list the crash"
[ "$(grep -c ',ok,\|,bounds_failed,' "$dir/results.csv")" -eq $((total - 1)) ] ||
  fail "the other runs did not all complete"
"$dpslam" sweep "$sweep" -o "$dir" --jobs 2 -q
code=$?
[ "$code" -eq 0 ] || [ "$code" -eq 3 ] || fail "the restart after the crash exited $code"
cmp <(stable_results "$dir") "$out/whole.csv" || fail "crash + restart: results.csv differs"
echo "resume: a crashed run is recorded, the others complete, and a restart runs it again"
