#!/usr/bin/env bash
# Benchmark of rendering in pieces (issue #12; README "Rendering on a cluster"): what training
# once and splitting the render into sample-range shards costs on top of one render, measured
# side by side on this machine, and a check that the merge is the single render bit for bit.
#
#   bash tools/bench_shards.sh [--build DIR] [--scene SCENE.xml] [--spp N] [--shards K]
#                              [--backend cpu|vulkan|auto] [--threads T] [-- render options]
#
# Runs, one after the other: the training job (render --save-field --spp 0), one render of all
# N samples with the field (--load-field --spp N), K shards of about N / K samples each, the
# merge, and `compare --exact` of the merged image against the single one. Prints a table:
# wall time of each step, per-shard start-up (a shard's process wall time minus its render
# phase, from --stats), and the overhead of sharding as a fraction of the single render:
#   (sum of shard wall times + merge - single render wall time) / single render wall time,
# with the single render timed before and after the shards (their spread is the noise).
# Defaults: the built-in Cornell box (256x256), 256 spp, 4 shards, the CPU path, all threads,
# guiding with the renderer's default training budget.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="$root/build"
scene=()
spp=256
shards=4
backend=cpu
threads=0
extra=()
while [ $# -gt 0 ]; do
  case "$1" in
    --build) build="$2"; shift 2 ;;
    --scene) scene=("$2"); shift 2 ;;
    --spp) spp="$2"; shift 2 ;;
    --shards) shards="$2"; shift 2 ;;
    --backend) backend="$2"; shift 2 ;;
    --threads) threads="$2"; shift 2 ;;
    --) shift; extra=("$@"); break ;;
    -h|--help) sed -n 2,17p "${BASH_SOURCE[0]}"; exit 0 ;;
    *) echo "bench_shards: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
for program in render merge compare; do
  [ -x "$build/$program" ] || { echo "bench_shards: $build/$program not built" >&2; exit 1; }
done
if [ "$shards" -lt 1 ] || [ "$spp" -lt "$shards" ]; then
  echo "bench_shards: need 1 <= shards <= spp (got $shards shards, $spp spp)" >&2
  exit 2
fi

work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
common=("${scene[@]}" --backend "$backend" --threads "$threads" --guiding on "${extra[@]}")
now() { date +%s.%N; }
# Runs a command, prints its wall seconds.
timed() {
  local start end
  start=$(now)
  "$@" > "$work/last.log" 2>&1 || { cat "$work/last.log" >&2; exit 1; }
  end=$(now)
  calc "$end - $start"
}
# Arithmetic (awk: part of every Debian system).
calc() { awk "BEGIN { printf \"%.6f\", $1 }"; }
# The renderer's own wall time in a --stats file (backend set-up, training if any, rendering).
render_seconds() { sed -n 's/.*"wall_seconds": *\([0-9.eE+-]*\).*/\1/p' "$1" | head -1; }

train_s=$(timed "$build/render" "${common[@]}" --spp 0 --save-field "$work/field.pgf")
single_s=$(timed "$build/render" "${common[@]}" --load-field "$work/field.pgf" --spp "$spp" \
  --out "$work/single.exr" --stats "$work/single.json")
single_render_s=$(render_seconds "$work/single.json")
shard_sum=0
startup_sum=0
shard_files=()
for ((k = 0; k < shards; ++k)); do
  begin=$((k * spp / shards))
  end=$(((k + 1) * spp / shards))
  s=$(timed "$build/render" "${common[@]}" --load-field "$work/field.pgf" \
    --sample-range "$begin:$end" --out "$work/shard$k.exr" --stats "$work/shard$k.json")
  r=$(render_seconds "$work/shard$k.json")
  shard_sum=$(calc "$shard_sum + $s")
  startup_sum=$(calc "$startup_sum + $s - $r")
  shard_files+=("$work/shard$k.exr")
done
merge_s=$(timed "$build/merge" --out "$work/merged.exr" "${shard_files[@]}")
# The fixed cost of one shard (process start, scene and field load, backend set-up: for the
# Vulkan path the device, pipelines, BVH and field upload; the EXR write): a 1-sample shard
# minus one pass of the single render.
one_s=$(timed "$build/render" "${common[@]}" --load-field "$work/field.pgf" --sample-range 0:1 \
  --out "$work/one.exr")
# The single render again, after the shards: the spread of the two is the machine's noise.
single2_s=$(timed "$build/render" "${common[@]}" --load-field "$work/field.pgf" --spp "$spp" \
  --out "$work/single2.exr")
single_mean_s=$(calc "($single_s + $single2_s) / 2")
if "$build/compare" --exact "$work/merged.exr" "$work/single.exr" > "$work/compare.log"; then
  identical=yes
else
  identical="NO ($(cat "$work/compare.log" | head -1))"
fi
field_kib=$(( $(stat -c %s "$work/field.pgf") / 1024 ))
shard_kib=$(( $(stat -c %s "$work/shard0.exr") / 1024 ))

cpu="$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ *//') ($(nproc) cores)"
printf 'bench_shards: %s, %s spp in %s shards, backend %s, on %s\n' \
  "${scene[*]:-built-in Cornell box}" "$spp" "$shards" "$backend" "$cpu"
printf '| step | wall s | note |\n|---|---|---|\n'
printf '| train (--save-field --spp 0) | %.2f | field %s KiB |\n' "$train_s" "$field_kib"
printf '| single render (--load-field --spp %s) | %.2f | renderer wall %.2f s; again after the shards: %.2f s |\n' \
  "$spp" "$single_s" "$single_render_s" "$single2_s"
printf '| %s shards, sum | %.2f | of which outside the renderer (process start, scene and field load, EXR write): %.2f s per shard |\n' \
  "$shards" "$shard_sum" "$(calc "$startup_sum / $shards")"
printf '| fixed cost of a shard | %.2f | a 1-spp shard (%.2f s) minus one pass of the single render; %.2f%% of the single render |\n' \
  "$(calc "$one_s - $single_mean_s / $spp")" "$one_s" "$(calc "100 * ($one_s - $single_mean_s / $spp) / $single_mean_s")"
printf '| merge | %.2f | shard EXR %s KiB each |\n' "$merge_s" "$shard_kib"
printf '| sharding overhead | %.1f%% | (shards + merge - single) / single, single: the mean of both runs |\n' \
  "$(calc "100 * ($shard_sum + $merge_s - $single_mean_s) / $single_mean_s")"
printf '| merged == single, bit for bit | %s | |\n' "$identical"
