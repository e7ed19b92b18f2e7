#!/usr/bin/env bash
# The libFuzzer harnesses (tests/fuzz): builds them with clang (AddressSanitizer +
# UndefinedBehaviorSanitizer) in a build folder of their own and runs each for SECONDS,
# one after the other (one core), starting from its seed corpus tests/fuzz/corpus/<name>.
#   scripts/fuzz.sh [SECONDS] [HARNESS...]     (default: 20 s, every harness)
# Prints per harness the executions per second, the coverage libFuzzer's last status
# line gives (cov: edges, ft: features), the corpus size and the findings (crash, leak,
# timeout, out-of-memory), whose inputs are kept in BUILD/findings/<name>/. Exit 1 on any
# finding. New inputs go to BUILD/corpus/<name>, never into the repository: a finding
# becomes a regression file by copying it into tests/fuzz/corpus/<name>/ (the ordinary
# build replays those in ctest, Fuzz.*).
# MAGCHAIN_FUZZ_BUILD: the build folder (default build-fuzz); CXX: the compiler
# (default clang++-14).
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-20}
shift || true
all=(fuzz_scenario_loader fuzz_state_stream fuzz_checkpoint_file fuzz_step_command fuzz_serve_http fuzz_live_input)
harnesses=("$@")
[ ${#harnesses[@]} -gt 0 ] || harnesses=("${all[@]}")
dir=${MAGCHAIN_FUZZ_BUILD:-build-fuzz}
compiler=${CXX:-clang++-14}
case "$compiler" in *clang*) ;; *) compiler=clang++-14 ;; esac

start=$SECONDS
# -O1 -g1: the sanitizers' usual level, with file:line in reports. No MPI, tests, benchmarks.
cmake -S . -B "$dir" -G "Unix Makefiles" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER="$compiler" \
  "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1" -DMAGCHAIN_FUZZ=ON -DMAGCHAIN_TESTS=OFF -DMAGCHAIN_BENCH=OFF \
  -DMAGCHAIN_MPI=OFF >/dev/null
cmake --build "$dir" -j "$(nproc)" --target "${harnesses[@]}" >"$dir/fuzz-build.log" 2>&1 ||
  { tail -n 40 "$dir/fuzz-build.log"; echo "fuzz.sh: the build failed ($dir/fuzz-build.log)" >&2; exit 2; }
echo "fuzz.sh: harnesses built in $((SECONDS - start)) s; ${seconds} s each"

found=0
printf '%-22s %10s %8s %8s %8s %s\n' harness exec/s cov ft corpus findings
for h in "${harnesses[@]}"; do
  work="$dir/corpus/$h" findings="$dir/findings/$h" log="$dir/logs/$h.log"
  mkdir -p "$work" "$findings" "$(dirname "$log")"
  rm -f "$findings"/*
  # -timeout: one input taking longer is a hang; -rss_limit_mb / -malloc_limit_mb: an
  # input that makes the program ask for more than 2 GB is a finding (a bound missing).
  status=0
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    "$dir/tests/fuzz/$h" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=2048 \
    -print_final_stats=1 -artifact_prefix="$findings/" "$work" "tests/fuzz/corpus/$h" >"$log" 2>&1 || status=$?
  last=$(grep -E '^#[0-9]+.*cov: ' "$log" | tail -n 1 || true)
  cov=$(sed -nE 's/.* cov: ([0-9]+).*/\1/p' <<<"$last")
  ft=$(sed -nE 's/.* ft: ([0-9]+).*/\1/p' <<<"$last")
  units=$(sed -nE 's/.* corp: ([0-9]+)\/.*/\1/p' <<<"$last")
  execs=$(sed -nE 's/^stat::average_exec_per_sec: *([0-9]+).*/\1/p' "$log" | tail -n 1)
  kinds=$(find "$findings" -type f -printf '%f\n' | sed -E 's/-.*//' | sort | uniq -c | awk '{printf "%s%s %s", sep, $1, $2; sep=", "}')
  if [ -n "$kinds" ] || [ "$status" -ne 0 ]; then
    found=1
    [ -n "$kinds" ] || kinds="libFuzzer exit $status"
    kinds="$kinds (see $log)"
  else
    kinds=none
  fi
  printf '%-22s %10s %8s %8s %8s %s\n' "$h" "${execs:-?}" "${cov:-?}" "${ft:-?}" "${units:-?}" "$kinds"
done
echo "fuzz.sh: done in $((SECONDS - start)) s"
exit "$found"
