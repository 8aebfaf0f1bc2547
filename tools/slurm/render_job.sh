#!/usr/bin/env bash
# shellcheck disable=SC2154  # the variables of WORKDIR/manifest.sh, sourced below
# One job of a sharded render that tools/slurm/submit_render.sh submits. submit_render.sh copies
# this file into the work dir as job.sh and submits it as
#   sbatch ... WORKDIR/job.sh train WORKDIR   render --save-field WORKDIR/field.pgf --spp 0
#   sbatch ... WORKDIR/job.sh shard WORKDIR   (an array task) render --load-field ... --sample-range A:B
#   sbatch ... WORKDIR/job.sh merge WORKDIR   merge every shard into the image
# Everything it needs comes from WORKDIR/manifest.sh, which submit_render.sh wrote. Each output
# is written under a .partial name and renamed when its program succeeded, so a file that exists
# is complete (the resubmission of missing shards relies on that).
set -euo pipefail

if [ $# -ne 2 ]; then
  echo "render_job.sh: usage: render_job.sh train|shard|merge WORKDIR (submitted by submit_render.sh)" >&2
  exit 2
fi
role="$1"
workdir="$2"
if [ ! -f "$workdir/manifest.sh" ]; then
  echo "render_job.sh: $workdir/manifest.sh not found (is the work dir on a file system this node sees?)" >&2
  exit 2
fi
# render merge spp shards guided field out_exr out_png render_args: see submit_render.sh.
# shellcheck source=/dev/null
source "$workdir/manifest.sh"

# Sample range of shard K of $shards over $spp samples: [K*spp/shards, (K+1)*spp/shards), so the
# ranges are disjoint, cover 0..spp-1 and differ in size by at most one (submit_render.sh uses
# the same formula).
shard_begin() { echo $(( $1 * spp / shards )); }
shard_end() { echo $(( ($1 + 1) * spp / shards )); }
shard_file() { echo "$workdir/shards/shard_$(shard_begin "$1")_$(shard_end "$1").exr"; }

# Prints the command (shell-quoted) to the job log, then runs it.
run_logged() {
  printf '%s: %s' "$role" "$(date '+%F %T')" >&2
  printf ' %q' "$@" >&2
  printf '\n' >&2
  "$@"
}

echo "$role: job ${SLURM_JOB_ID:-?} on $(hostname), work dir $workdir" >&2
case "$role" in
  train)
    partial="${field%.pgf}.partial.pgf"
    run_logged "$render" "${render_args[@]}" --save-field "$partial" --spp 0
    mv -f "$partial" "$field"
    echo "train: wrote $field" >&2
    ;;
  shard)
    if [ -z "${SLURM_ARRAY_TASK_ID:-}" ]; then
      echo "render_job.sh: shard: SLURM_ARRAY_TASK_ID is not set (submit the shard job with --array)" >&2
      exit 2
    fi
    k="$SLURM_ARRAY_TASK_ID"
    if [ "$k" -lt 0 ] || [ "$k" -ge "$shards" ]; then
      echo "render_job.sh: shard: array task $k is outside 0..$((shards - 1))" >&2
      exit 2
    fi
    begin="$(shard_begin "$k")"
    end="$(shard_end "$k")"
    out="$(shard_file "$k")"
    partial="${out%.exr}.partial.exr"
    field_args=()
    if [ "$guided" = 1 ]; then
      if [ ! -f "$field" ]; then
        echo "render_job.sh: shard $k: the guiding field $field does not exist (did the training job fail? see $workdir/logs/)" >&2
        exit 1
      fi
      field_args=(--load-field "$field")
    fi
    mkdir -p "$workdir/shards"
    run_logged "$render" "${render_args[@]}" "${field_args[@]}" --sample-range "$begin:$end" \
      --out "$partial"
    mv -f "$partial" "$out"
    echo "shard $k: wrote samples $begin..$((end - 1)) to $out" >&2
    ;;
  merge)
    files=()
    missing=()
    for ((k = 0; k < shards; k++)); do
      file="$(shard_file "$k")"
      files+=("$file")
      [ -f "$file" ] || missing+=("shard $k ($file)")
    done
    if [ ${#missing[@]} -gt 0 ]; then
      echo "render_job.sh: merge: missing ${missing[*]}; resubmit with: submit_render.sh --resubmit $workdir" >&2
      exit 1
    fi
    partial_exr="${out_exr%.exr}.partial.exr"
    png_args=()
    if [ -n "$out_png" ]; then
      partial_png="${out_png%.png}.partial.png"
      png_args=(--png "$partial_png")
    fi
    run_logged "$merge" --out "$partial_exr" "${png_args[@]}" "${files[@]}"
    mv -f "$partial_exr" "$out_exr"
    [ -z "$out_png" ] || mv -f "$partial_png" "$out_png"
    echo "merge: wrote $out_exr${out_png:+ and $out_png}" >&2
    ;;
  *)
    echo "render_job.sh: unknown role '$role' (train, shard or merge)" >&2
    exit 2
    ;;
esac
