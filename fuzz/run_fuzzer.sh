#!/usr/bin/env bash
# Runs one fuzz target (docs/reliability.md) and prints one line: its executions, the coverage
# libFuzzer reached (cov: edges, ft: features), the corpus size and the crashes it found.
# Usage: fuzz/run_fuzzer.sh BUILD_DIR TARGET SECONDS [RUNS]
#   SECONDS bounds the time (-max_total_time); RUNS, when given, the executions instead (-runs).
# The corpus grows in BUILD_DIR/fuzz-corpus/TARGET from the seeds in BUILD_DIR/fuzz-seeds/TARGET
# (fuzz/make_seeds.py); crashes, timeouts and out-of-memory inputs land in
# BUILD_DIR/fuzz-artifacts/TARGET/; the whole log in BUILD_DIR/fuzz-logs/TARGET.log.
set -uo pipefail
build=$1 target=$2 seconds=$3 runs=${4:-}
src=$(cd "$(dirname "$0")" && pwd)
corpus=$build/fuzz-corpus/$target artifacts=$build/fuzz-artifacts/$target log=$build/fuzz-logs/$target.log
mkdir -p "$corpus" "$artifacts" "$(dirname "$log")"
limit=(-max_total_time="$seconds")
[ -n "$runs" ] && limit=(-runs="$runs")
"$build/fuzz/fuzz_$target" "${limit[@]}" -dict="$src/dict/$target.dict" -timeout=10 \
  -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$artifacts/" \
  "$corpus" "$build/fuzz-seeds/$target" >"$log" 2>&1
rc=$?
execs=$(awk '/stat::number_of_executed_units/ {print $2}' "$log")
status=$(grep -E '^#[0-9]+' "$log" | tail -1 | grep -oE 'cov: [0-9]+ ft: [0-9]+ corp: [0-9]+/[^ ]+')
found=$(find "$artifacts" -type f | wc -l)
printf 'fuzz %-18s executions %-10s %s  exit %d, %d crash/timeout/oom inputs in %s\n' \
  "$target" "${execs:-?}" "${status:-?}" "$rc" "$found" "$artifacts"
exit "$rc"
