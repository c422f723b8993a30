#!/usr/bin/env bash
# Builds the libFuzzer harnesses (preset fuzz: clang, ASan + UBSan) and runs each for a fixed
# time with the seed corpora of the repository:
#   tests/fuzz/run_fuzzers.sh [SECONDS_PER_FUZZER] [FUZZER ...]
# Default 20 s each, every fuzzer, mutation seed 1 (a CI run repeats the sequence checked
# here, from the same seed corpora). Corpora grow in build/fuzz/corpus/NAME (kept between runs);
# a crash, hang (10 s per input) or memory beyond 2 GB stops the fuzzer, leaves its reproducer
# in build/fuzz/findings/NAME/ and makes the script exit 1. Prints one line per fuzzer:
# executions, corpus size, result.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/../.."

seconds="${1:-20}"
shift || true
all=(carmen native tum relations pgm world scenario slam_config)
fuzzers=("${@:-${all[@]}}")
[ ${#fuzzers[@]} -eq 0 ] && fuzzers=("${all[@]}")

if [ ! -f build/fuzz/build.ninja ]; then
  cmake --preset fuzz >/dev/null
fi
cmake --build build/fuzz --target all_fuzzers >/dev/null

# Seed corpora: every fixture of the input kind the harness reads.
seeds() {
  case "$1" in
    carmen) ls tests/data/invalid/*.clf* tests/data/hostile/logs/*.clf 2>/dev/null
            ls tests/fuzz/seeds/*.clf 2>/dev/null || true ;;
    native) ls tests/data/eval/crisp.log tests/data/invalid/native_* tests/data/hostile/logs/*.log 2>/dev/null
            ls tests/fuzz/seeds/*.log 2>/dev/null || true ;;
    tum) ls tests/data/eval/*.tum tests/data/invalid/tum_* tests/data/hostile/trajectories/*.tum 2>/dev/null || true ;;
    relations) ls tests/data/eval/*.relations tests/data/invalid/*.relations tests/data/hostile/relations/* 2>/dev/null || true ;;
    pgm) ls tests/data/eval/*.pgm tests/data/invalid/pgm_* tests/data/hostile/maps/*.pgm 2>/dev/null || true ;;
    world) ls worlds/*.yaml tests/data/invalid_worlds/*.yaml tests/data/hostile/worlds/*.yaml 2>/dev/null || true ;;
    scenario) ls scenarios/*.yaml tests/data/invalid_scenarios/*.yaml tests/data/hostile/scenarios/*.yaml 2>/dev/null || true ;;
    slam_config) ls tests/data/hostile/configs/*.yaml tests/fuzz/seeds/*.config.yaml 2>/dev/null || true ;;
  esac
}

status=0
export ASAN_OPTIONS=detect_leaks=1:allocator_may_return_null=0
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
for name in "${fuzzers[@]}"; do
  corpus="build/fuzz/corpus/$name"
  findings="build/fuzz/findings/$name"
  mkdir -p "$corpus" "$findings"
  while read -r seed; do
    [ -f "$seed" ] && cp -n "$seed" "$corpus/seed_$(basename "$seed")" 2>/dev/null || true
  done < <(seeds "$name")
  log="build/fuzz/$name.log"
  if build/fuzz/bin/fuzz_"$name" "$corpus" -max_total_time="$seconds" -seed=1 -timeout=10 \
       -rss_limit_mb=2048 -max_len=65536 -print_final_stats=1 \
       -artifact_prefix="$findings/" >"$log" 2>&1; then
    result=ok
  else
    result="FOUND (see $log and $findings)"
    status=1
  fi
  runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo "?")
  echo "fuzz_$name: $runs executions in ${seconds} s, corpus $(ls "$corpus" | wc -l) files: $result"
done
exit $status
