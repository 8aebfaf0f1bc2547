#!/usr/bin/env bash
# Builds the libFuzzer targets (clang, ASan + UBSan) and runs them.
#   bash tools/run_fuzzers.sh SECONDS [TARGET ...]   fuzz each target for SECONDS (grows a
#                                                     working corpus under out/fuzz/<target>/)
#   bash tools/run_fuzzers.sh regression [TARGET ...] run every committed seed and regression
#                                                     input once (what CI does)
# Limits are the issue's: more than 1 s for one input is a hang, more than 2 GB an OOM.
# Findings land in out/fuzz/<target>/ as crash-*/timeout-*/oom-* files; a fixed finding is
# copied into tools/fuzz/regressions/<target>/ and gets a unit test.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build_dir="${PG_FUZZ_BUILD_DIR:-$root/build-fuzz}"
mode="${1:?usage: run_fuzzers.sh SECONDS|regression [TARGET ...]}"
shift
all_targets=(fuzz_mitsuba_xml fuzz_obj fuzz_ply fuzz_serialized fuzz_image fuzz_pgs fuzz_pgq fuzz_field)
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=("${all_targets[@]}")

cmake -S "$root" -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ -DPG_FUZZ=ON -DPG_BUILD_TESTS=OFF >/dev/null
cmake --build "$build_dir" --parallel "$(nproc)" --target "${targets[@]}"

export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:allocator_may_return_null=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
limits=(-timeout=1 -rss_limit_mb=2048 -malloc_limit_mb=2048)

status=0
for target in "${targets[@]}"; do
  seeds="$root/tools/fuzz/corpus/$target"
  regressions="$root/tools/fuzz/regressions/$target"
  inputs=("$seeds")
  [ -d "$regressions" ] && inputs+=("$regressions")
  if [ "$mode" = regression ]; then
    if "$build_dir/$target" "${limits[@]}" -runs=0 "${inputs[@]}" > "$build_dir/$target.regression.log" 2>&1; then
      echo "fuzz regression passed: $target ($(find "${inputs[@]}" -type f | wc -l) inputs)"
    else
      echo "fuzz regression FAILED: $target (log: $build_dir/$target.regression.log)"
      tail -n 30 "$build_dir/$target.regression.log"
      status=1
    fi
  else
    work="$root/out/fuzz/$target"
    mkdir -p "$work/corpus"
    echo "== $target: fuzzing for $mode s (corpus $work/corpus)"
    if ! "$build_dir/$target" "${limits[@]}" -max_total_time="$mode" -print_final_stats=1 \
        -artifact_prefix="$work/" "$work/corpus" "${inputs[@]}" > "$work/log.txt" 2>&1; then
      echo "   FINDING: see $work/log.txt"
      status=1
    fi
    grep -E '^stat::number_of_executed_units|^stat::peak_rss_mb|^stat::new_units_added' "$work/log.txt" | sed 's/^/   /' || true
  fi
done
exit $status
