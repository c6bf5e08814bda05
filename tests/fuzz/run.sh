#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The libFuzzer harnesses (docs/robustness.md, "Fuzzing").
# Usage: tests/fuzz/run.sh [SECONDS_PER_HARNESS [HARNESS...]]   (default 60, all five)
#
# Installs what is missing (tests/install-deps.sh, then clang-14 via tests/fuzz/install-deps.sh),
# configures a separate clang build (build-fuzz/, FUZZ_BUILD_DIR to change) with
# -DACS_BUILD_FUZZ=ON, builds the harnesses (-j2, JOBS to change), runs each once over its
# committed seed corpus (ctest -L fuzz), then fuzzes each for the given time with one job from
# a copy of its seed corpus in a temporary directory (new corpus entries and any crash files
# stay there, never in the repository). Prints executions and coverage per harness; exits
# non-zero if a harness failed or found anything.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
seconds=${1:-60}
[ $# -gt 0 ] && shift
all=(fuzz_controller_step fuzz_planner fuzz_executive fuzz_task_config fuzz_scenario_loader)
if [ $# -gt 0 ]; then
  harnesses=("$@")
else
  harnesses=("${all[@]}")
fi
build=${FUZZ_BUILD_DIR:-$root/build-fuzz}
jobs=${JOBS:-2}
t_start=$(date +%s)

"$root/tests/install-deps.sh"
"$root/tests/fuzz/install-deps.sh"

if [ ! -f "$build/CMakeCache.txt" ]; then
  CC=clang-14 CXX=clang++-14 cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DACS_BUILD_FUZZ=ON -DACS_BUILD_TESTS=OFF -DACS_BUILD_BENCH=OFF -DACS_BUILD_TARGET_TESTS=OFF
else
  cmake -S "$root" -B "$build" >/dev/null
fi
cmake --build "$build" -j "$jobs" --target fuzz_all
t_built=$(date +%s)

export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}

# Regression: every committed seed (crashes found earlier included) once.
rc=0
ctest --test-dir "$build" -L fuzz --output-on-failure || rc=1

work=$(mktemp -d /tmp/acs-fuzz.XXXXXX)
summary=()
for h in "${harnesses[@]}"; do
  bin="$build/tests/fuzz/$h"
  dir="$work/$h"
  mkdir -p "$dir/corpus"
  cp "$root/tests/fuzz/corpus/$h/"* "$dir/corpus/"
  args=(-max_total_time="$seconds" -timeout=25 -rss_limit_mb=2048 -print_final_stats=1
        -artifact_prefix="$dir/")
  case "$h" in
    fuzz_task_config) args+=(-dict="$root/tests/fuzz/task_config.dict") ;;
    fuzz_scenario_loader) args+=(-dict="$root/tests/fuzz/scenario.dict") ;;
  esac
  echo "fuzz: $h for ${seconds} s (log $dir/log)"
  h_rc=0
  (cd "$dir" && "$bin" "${args[@]}" "$dir/corpus" >"$dir/log" 2>&1) || h_rc=$?
  last=$(grep -E '^#[0-9]+' "$dir/log" | tail -n 1 || true)
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$dir/log" | tail -n 1)
  cov=$(sed -n 's/.* cov: \([0-9]*\).*/\1/p' <<<"$last")
  ft=$(sed -n 's/.* ft: \([0-9]*\).*/\1/p' <<<"$last")
  rate=$(sed -n 's/.* exec\/s: \([0-9]*\).*/\1/p' <<<"$last")
  found=$(find "$dir" -maxdepth 1 -type f \( -name 'crash-*' -o -name 'leak-*' -o -name 'timeout-*' -o -name 'oom-*' -o -name 'slow-unit-*' \) | wc -l)
  verdict=ok
  if [ "$h_rc" -ne 0 ] || [ "$found" -ne 0 ]; then
    verdict="FAILED (exit $h_rc, $found artifact(s) in $dir)"
    grep -E 'FUZZ PROPERTY|ERROR:|runtime error|SUMMARY' "$dir/log" | head -n 5 >&2 || true
    rc=1
  fi
  summary+=("$(printf '%-24s %10s execs %8s exec/s  cov %6s  ft %6s  %s' "$h" "${execs:-?}" "${rate:-?}" "${cov:-?}" "${ft:-?}" "$verdict")")
done
t_end=$(date +%s)

echo
echo "fuzz summary (${seconds} s per harness; corpora and logs in $work):"
printf '  %s\n' "${summary[@]}"
echo "fuzz: build $((t_built - t_start)) s, regression and fuzzing $((t_end - t_built)) s, total $((t_end - t_start)) s"
exit "$rc"
