#!/usr/bin/env bash
# One entry point for the README's two commands (the project's contract):
#   bash tools/setup.sh render   install what is missing, build, render the default scene with
#                                guiding on the Vulkan path (lavapipe without a GPU)
#   bash tools/setup.sh test     install what is missing, build, run the whole test suite:
#                                the Release build's tests, the same tests built with clang's
#                                AddressSanitizer + UndefinedBehaviorSanitizer, and every fuzz
#                                target over its committed corpus (regression only)
#   bash tools/setup.sh evaluate [pg_evaluate arguments]
#                                the same set-up plus python3-matplotlib, then the evaluation
#                                program and its plots (hours with the default arguments)
# PG_SKIP_SANITIZERS=1 runs only the Release tests (a quick local loop; CI runs everything).
# Installing is idempotent and fast when nothing is missing: only packages that dpkg does not
# report as installed are handed to apt-get.
set -euo pipefail

mode="${1:-render}"
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build_dir="${PG_BUILD_DIR:-$root/build}"
jobs="$(nproc 2>/dev/null || echo 2)"

packages=(
  g++ cmake ninja-build pkg-config
  libembree-dev libtbb-dev libglm-dev libopenexr-dev libimath-dev libpugixml-dev
  libtinyobjloader-dev libgtest-dev libstb-dev libjpeg62-turbo-dev zlib1g-dev
  clang libclang-rt-14-dev
  mesa-vulkan-drivers libvulkan-dev glslang-tools vulkan-validationlayers spirv-tools vulkan-tools
  slurm-wlm munge
)
# slurm-wlm and munge: tools/slurm/ and its test (which starts its own munged, slurmctld and
# slurmd in a temporary folder). Their install starts nothing that can fail: without a
# configured /etc/slurm/slurm.conf the slurmd and slurmctld services do not start (systemd
# ConditionPathExists, the init scripts exit 0), and in a container without an init system
# invoke-rc.d starts no service at all (munge included).

install_missing_packages() {
  local missing=()
  for package in "${packages[@]}"; do
    if ! dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed"; then
      missing+=("$package")
    fi
  done
  if [ ${#missing[@]} -eq 0 ]; then
    return
  fi
  echo "setup: installing missing Debian packages: ${missing[*]}" >&2
  local sudo=""
  if [ "$(id -u)" -ne 0 ]; then
    sudo="sudo"
  fi
  export DEBIAN_FRONTEND=noninteractive
  $sudo apt-get update -qq
  $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
}

build() {
  cmake -S "$root" -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
  cmake --build "$build_dir" --parallel "$jobs"
}

# The lavapipe driver and the Khronos validation layer as installed by the packages above
# (space-separated paths; empty when missing), for LD_PRELOAD in the sanitizer run.
vulkan_sanitizer_preload() {
  local libraries=() entry path
  for entry in mesa-vulkan-drivers:libvulkan_lvp.so vulkan-validationlayers:libVkLayer_khronos_validation.so; do
    path="$(dpkg -L "${entry%%:*}" 2>/dev/null | grep -m1 "/${entry#*:}\$" || true)"
    [ -n "$path" ] && libraries+=("$path")
  done
  echo "${libraries[*]}"
}

# Runs ctest in $1, appending its output to $summary_log for the closing line.
run_ctest() {
  (cd "$1" && ctest --output-on-failure --parallel "$jobs" "${@:2}") 2>&1 | tee -a "$summary_log"
  return "${PIPESTATUS[0]}"
}

# Release tests, then sanitizer tests, then fuzz regression; one closing 'N passed, N failed'.
run_all_tests() {
  summary_log="$(mktemp)"
  local status=0
  # The packages above include a Vulkan driver (lavapipe), so the Vulkan tests must run here:
  # with this set they fail instead of skipping when no device can be created.
  export PG_REQUIRE_VULKAN="${PG_REQUIRE_VULKAN:-1}"
  # The same for the Slurm test where it can run (as root, the packages above installed): it
  # fails instead of skipping when its daemons do not start.
  if [ "$(id -u)" -eq 0 ]; then
    export PG_REQUIRE_SLURM="${PG_REQUIRE_SLURM:-1}"
  fi
  echo "== Release tests" >&2
  run_ctest "$build_dir" "$@" || status=1
  if [ "${PG_SKIP_SANITIZERS:-0}" != 1 ]; then
    local asan_dir="${PG_ASAN_BUILD_DIR:-$root/build-asan}"
    echo "== AddressSanitizer + UndefinedBehaviorSanitizer tests (clang)" >&2
    cmake -S "$root" -B "$asan_dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
      -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ -DPG_SANITIZE=ON >/dev/null
    cmake --build "$asan_dir" --parallel "$jobs"
    ASAN_OPTIONS="detect_leaks=1:abort_on_error=1" UBSAN_OPTIONS="print_stacktrace=1" \
      run_ctest "$asan_dir" -LE '^(vulkan|slurm)$' "$@" || status=1
    # (The Slurm test runs once, above: it drives the same render and merge code that
    # frontend/render_shards_test covers here.)
    # The Vulkan tests: the loader dlcloses the driver and the validation layer in
    # vkDestroyInstance, after which LeakSanitizer can neither see what their globals still
    # reference nor name their frames; preloading keeps them mapped until exit, and
    # tools/lsan.supp suppresses the validation layer's own leak (nothing of ours).
    LD_PRELOAD="$(vulkan_sanitizer_preload)" LSAN_OPTIONS="suppressions=$root/tools/lsan.supp" \
      ASAN_OPTIONS="detect_leaks=1:abort_on_error=1" UBSAN_OPTIONS="print_stacktrace=1" \
      run_ctest "$asan_dir" -L '^vulkan$' "$@" || status=1
    echo "== Fuzz targets over their corpora (regression)" >&2
    PG_FUZZ_BUILD_DIR="${PG_FUZZ_BUILD_DIR:-$root/build-fuzz}" \
      bash "$root/tools/run_fuzzers.sh" regression 2>&1 | tee -a "$summary_log" || status=1
  fi
  local passed failed skipped
  # ctest's result lines: 'N/M Test #K: NAME ....   STATUS   T sec'. The status is read at the
  # end of the line, not anywhere in it (a test may be named ...FailedCompilation...): every
  # result that is neither Passed nor ***Skipped (***Failed, ***Timeout, ***Exception, Not Run)
  # is a failure.
  local results
  results="$(grep -E '^ *[0-9]+/[0-9]+ Test +#[0-9]+: ' "$summary_log" || true)"
  passed=$(grep -cE ' Passed +[0-9.]+ sec$' <<<"$results" || true)
  skipped=$(grep -cE ' \*\*\*Skipped +[0-9.]+ sec$' <<<"$results" || true)
  failed=$(grep -vE ' (Passed|\*\*\*Skipped) +[0-9.]+ sec$' <<<"$results" | grep -c . || true)
  local fuzz_passed fuzz_failed
  fuzz_passed=$(grep -c '^fuzz regression passed' "$summary_log" || true)
  fuzz_failed=$(grep -c '^fuzz regression FAILED' "$summary_log" || true)
  rm -f "$summary_log"
  local closing="test: $((passed + fuzz_passed)) passed, $((failed + fuzz_failed)) failed"
  [ "$skipped" = 0 ] || closing+=", $skipped skipped"
  echo "$closing"
  return $status
}

case "$mode" in
  render)
    install_missing_packages
    build
    mkdir -p "$root/out"
    # The default scene with guiding on, on the Vulkan path (lavapipe where there is no GPU).
    "$build_dir/render" --guiding on --out "$root/out/cornell-box.exr" \
      --png "$root/out/cornell-box.png" "${@:2}"
    ;;
  test)
    install_missing_packages
    build
    run_all_tests "${@:2}"
    ;;
  evaluate)
    # The evaluation program (README "Evaluating the speed/accuracy trade"): pg_evaluate with
    # the given arguments (default: the Fig. 8 ladder on the default scene, the three guiding
    # scenes and the shared ones, equal spp and three time budgets), then the PNG/SVG plots.
    packages+=(python3-matplotlib)
    install_missing_packages
    build
    if [ $# -gt 1 ]; then
      evaluate_arguments=("${@:2}")
    else
      evaluate_arguments=(--out "$root/out/evaluation" --set ladder --modes spp,time --spp 32
        --time 5,10,20 --width 128 --seeds 2 builtin "$root"/scenes/guiding/*.xml)
      for scene in cornell-box/scene.xml veach-mis/scene.xml torus/scene.xml \
                   matpreview/matpreview.xml; do
        [ -f "$root/../shared/scenes/$scene" ] && evaluate_arguments+=("$root/../shared/scenes/$scene")
      done
    fi
    "$build_dir/pg_evaluate" "${evaluate_arguments[@]}"
    out_dir="evaluation"  # pg_evaluate's default, relative to the working folder
    for ((i = 0; i < ${#evaluate_arguments[@]}; ++i)); do
      [ "${evaluate_arguments[$i]}" = "--out" ] && out_dir="${evaluate_arguments[$((i + 1))]}"
    done
    /usr/bin/python3 "$root/tools/plot_trade.py" "$out_dir/results.csv"
    ;;
  *)
    echo "usage: bash tools/setup.sh render|test|evaluate [extra arguments]" >&2
    exit 2
    ;;
esac
