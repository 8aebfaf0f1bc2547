#!/usr/bin/env bash
# The Vulkan path on a real GPU, in one short run (for a machine lent with a GPU, e.g. the
# device tool of the tool library; the project never needs one):
#   1. lists the Vulkan devices and stops if none is a hardware GPU (lavapipe does not count),
#   2. builds the Release tree (no package installation: the machine may have no network),
#   3. runs the Vulkan consistency tests on the GPU (tests pick a discrete GPU first) with the
#      validation layer when it is installed,
#   4. runs bench_vulkan on the GPU: paths/s against the CPU path on the same scenes.
# Everything it prints also goes to ${OUT:-out}/gpu_check.log.
#   bash tools/gpu_check.sh [extra bench_vulkan arguments]
set -uo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
out="${OUT:-$root/out}"
build_dir="${PG_BUILD_DIR:-$root/build-gpu}"
mkdir -p "$out"
log="$out/gpu_check.log"
exec > >(tee "$log") 2>&1

echo "== Vulkan devices"
if ! command -v vulkaninfo >/dev/null; then
  echo "gpu_check: vulkaninfo not found (Debian: vulkan-tools); continuing, the tests list the devices"
else
  vulkaninfo --summary 2>/dev/null | grep -E "deviceName|deviceType|driverName|apiVersion" || true
  if ! vulkaninfo --summary 2>/dev/null | grep -qE "PHYSICAL_DEVICE_TYPE_(DISCRETE|INTEGRATED)_GPU"; then
    echo "gpu_check: no hardware GPU among the Vulkan devices; nothing to check here"
    exit 3
  fi
fi

echo "== Build ($build_dir)"
cmake -S "$root" -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null || exit 1
cmake --build "$build_dir" --parallel "$(nproc)" --target vulkan_tests bench_vulkan render || exit 1

echo "== Vulkan consistency tests on the GPU"
status=0
(cd "$build_dir" && PG_REQUIRE_VULKAN=1 ./vulkan_tests --gtest_brief=1) || status=1

echo "== bench_vulkan on the GPU"
"$build_dir/bench_vulkan" --res 256x192 --spp 16 --train-spp 16 "$@" || status=1

echo "== The default scene, guided, on the GPU"
"$build_dir/render" --guiding on --out "$out/gpu-cornell-box.exr" --png "$out/gpu-cornell-box.png" \
  --stats "$out/gpu-cornell-box.json" || status=1
exit $status
