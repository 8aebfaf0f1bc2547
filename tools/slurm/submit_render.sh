#!/usr/bin/env bash
# Renders one image as a Slurm job array: train the guiding field once, render the samples in
# shards, merge the shards exactly (the merged image is bit-identical to one
# `render --load-field FIELD --spp N` run with the same arguments).
#
#   tools/slurm/submit_render.sh --shards K --spp N [options] -- [render arguments...]
#   tools/slurm/submit_render.sh --resubmit WORKDIR [--shard LIST] [options]
#
# Submits (sbatch, each job depending on the one before with afterok; a job whose dependency
# failed is cancelled, not left pending):
#   pg-train  render ARGS --save-field WORKDIR/field.pgf --spp 0
#             only with --guiding on and without --load-field in the render arguments
#   pg-shard  a job array --array=0-(K-1): task k renders samples [k*N/K, (k+1)*N/K) of every
#             pixel, render ARGS [--load-field FIELD] --sample-range A:B
#             --out WORKDIR/shards/shard_A_B.exr (ranges disjoint, covering 0..N-1, sizes
#             differing by at most one)
#   pg-merge  merge --out WORKDIR/image.exr [--png ...] WORKDIR/shards/shard_*.exr
# and prints the job ids and the command to watch them. Logs: WORKDIR/logs/train_%j.log,
# shard_%A_%a.log, merge_%j.log. WORKDIR/manifest.sh records the submission (programs, render
# arguments, spp, shards, outputs, sbatch options); WORKDIR/jobs.txt every job id submitted.
# The work dir, the programs and the scene must be on a file system every node sees.
#
# Options (submission):
#   --shards K            number of shards (array tasks), 1..N (required)
#   --spp N               total samples per pixel (required)
#   --workdir DIR         work dir, must not hold an earlier submission (default:
#                         ./pg-render-YYYYmmdd-HHMMSS)
#   --out F.exr           merged image (default: WORKDIR/image.exr)
#   --png F.png           also write an sRGB preview PNG of the merged image
#   --render PATH         render program (default: build/render of this checkout)
#   --merge PATH          merge program (default: build/merge of this checkout)
#   --partition P         sbatch --partition for every job
#   --time T              sbatch --time for every job (e.g. 2:00:00)
#   --cpus-per-task C     sbatch --cpus-per-task for the training and shard jobs; render gets
#                         --threads C unless the render arguments set --threads
#   --job-name PREFIX     job names PREFIX-train, PREFIX-shard, PREFIX-merge (default: pg)
#   --sbatch-arg ARG      one more sbatch argument for every job, e.g. --sbatch-arg=--account=X
#                         (repeatable)
#   --dry-run             write the work dir and print the sbatch commands, submit nothing
#                         (--resubmit WORKDIR submits it later)
#   -h, --help            this help
# The render arguments (after --) are the scene and render's options (see render --help), in
# either form render accepts: --name value or --name=value (-D name=value and -Dname=value are
# scene parameters and pass as they are). The script adds --spp, --sample-range, --out,
# --save-field and --load-field itself and refuses them there, in both forms (and --png, --time,
# --total-time, the time budgets of training, --stats), except --load-field FIELD, which uses an
# existing field and skips the training job.
# Every shard must render on the same backend, device and SIMD level (merge refuses shards that
# differ), so the script pins them in the recorded render arguments:
#   --backend             cpu unless the render arguments set it (with a note); --backend auto
#                         is refused (it may pick another backend on another node); pass
#                         --backend vulkan --device NAME for the Vulkan path (without --device
#                         each node picks its own, with a note)
#   --simd                sse4 unless the render arguments set it (with a note): the default,
#                         the widest level each node has, may differ between nodes
#
# Resubmission (after a shard failed; uses only what WORKDIR/manifest.sh recorded):
#   --resubmit WORKDIR    rerun the shards whose EXR is missing, then the merge; when the
#                         trained field is missing, the training job runs first and EVERY shard
#                         is rendered again (a retrained field need not equal the first one, and
#                         merge refuses shards of different fields); the old shards are moved to
#                         WORKDIR/shards-old-field-DATE/
#   --shard LIST          with --resubmit: rerun exactly these shards, e.g. 3 or 1,4-6
#   --partition, --time, --sbatch-arg, --dry-run apply to the resubmitted jobs (partition and
#   time replace the recorded ones, sbatch arguments are added).
# It refuses while a job of the work dir is still pending or running (scancel it first), and
# when squeue fails (it cannot tell then; with --dry-run that is a warning).
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
job_script_source="$root/tools/slurm/render_job.sh"
me="submit_render"

die() {
  echo "$me: $*" >&2
  exit 2
}

usage() {
  sed -n '2,/^set -euo pipefail/p' "${BASH_SOURCE[0]}" | sed '$d' | sed 's/^# \{0,1\}//'
}

absolute() {
  case "$1" in
    /*) echo "$1" ;;
    *) echo "$PWD/$1" ;;
  esac
}

# Writes NAME=( 'quoted' 'items' ) for a bash array (an empty one too).
quoted_array() {
  local name="$1"
  shift
  printf '%s=(' "$name"
  [ $# -eq 0 ] || printf ' %q' "$@"
  printf ' )\n'
}

is_count() { [[ "$1" =~ ^[0-9]+$ ]] && [ "$((10#$1))" -ge 1 ]; }

# --- options --------------------------------------------------------------------------------
shards="" spp="" workdir="" out_exr="" out_png="" render="" merge="" partition="" time_limit=""
cpus="" job_prefix="pg" resubmit="" shard_list="" dry_run=0
extra_sbatch=()
render_args=()
need_value() { [ $# -ge 2 ] || die "$1 needs a value (see --help)"; }
while [ $# -gt 0 ]; do
  case "$1" in
    --) shift; render_args=("$@"); break ;;
    -h|--help) usage; exit 0 ;;
    --dry-run) dry_run=1; shift ;;
    --*=*) opt="${1%%=*}"; value="${1#*=}"; shift; set -- "$opt" "$value" "$@"; continue ;;
    --shards|--spp|--workdir|--out|--png|--render|--merge|--partition|--time|--cpus-per-task|\
    --job-name|--sbatch-arg|--resubmit|--shard)
      need_value "$@"
      case "$1" in
        --shards) shards="$2" ;;
        --spp) spp="$2" ;;
        --workdir) workdir="$2" ;;
        --out) out_exr="$2" ;;
        --png) out_png="$2" ;;
        --render) render="$2" ;;
        --merge) merge="$2" ;;
        --partition) partition="$2" ;;
        --time) time_limit="$2" ;;
        --cpus-per-task) cpus="$2" ;;
        --job-name) job_prefix="$2" ;;
        --sbatch-arg) extra_sbatch+=("$2") ;;
        --resubmit) resubmit="$2" ;;
        --shard) shard_list="$2" ;;
      esac
      shift 2 ;;
    *) die "unknown option '$1' (render arguments go after --; see --help)" ;;
  esac
done

# --- the Slurm side ---------------------------------------------------------------------------
if [ "$dry_run" = 0 ] && ! command -v sbatch >/dev/null; then
  die "sbatch not found: run this on a Slurm submit host (Debian: slurm-client), or use --dry-run"
fi

# Submits one job; prints its id. $1: role, $2: dependency job id or "", rest: sbatch options.
submit_job() {
  local role="$1" dependency="$2"
  shift 2
  local command=(sbatch --parsable --job-name="$job_prefix-$role" --chdir="$submit_dir"
    --kill-on-invalid-dep=yes)
  [ -z "$dependency" ] || command+=(--dependency="afterok:$dependency")
  [ -z "$partition" ] || command+=(--partition="$partition")
  [ -z "$time_limit" ] || command+=(--time="$time_limit")
  [ -z "$cpus" ] || [ "$role" = merge ] || command+=(--cpus-per-task="$cpus")
  command+=("${sbatch_args[@]}" "$@" "$workdir/job.sh" "$role" "$workdir")
  if [ "$dry_run" = 1 ]; then
    printf '%s:' "dry run" >&2
    printf ' %q' "${command[@]}" >&2
    printf '\n' >&2
    echo "DRYRUN-$role"
    return
  fi
  local output
  if ! output="$("${command[@]}")"; then
    die "sbatch failed for the $role job (command: ${command[*]})"
  fi
  local id="${output%%;*}"
  [[ "$id" =~ ^[0-9]+$ ]] || die "sbatch printed '$output' for the $role job, not a job id"
  echo "$(date '+%F %T') $role $id" >>"$workdir/jobs.txt"
  echo "$id"
}

shard_begin() { echo $(( $1 * spp / shards )); }
shard_end() { echo $(( ($1 + 1) * spp / shards )); }
shard_file() { echo "$workdir/shards/shard_$(shard_begin "$1")_$(shard_end "$1").exr"; }

# Submits training (when $1 = 1), the shards in array spec $2 and the merge; prints the ids.
submit_all() {
  local train="$1" array="$2" train_id="" shard_id="" merge_id="" ids=()
  if [ "$train" = 1 ]; then
    train_id="$(submit_job train "" --output="$workdir/logs/train_%j.log")"
    ids+=("$train_id")
  fi
  if [ -n "$array" ]; then
    shard_id="$(submit_job shard "$train_id" --array="$array" \
      --output="$workdir/logs/shard_%A_%a.log")"
    ids+=("$shard_id")
  fi
  merge_id="$(submit_job merge "${shard_id:-$train_id}" --output="$workdir/logs/merge_%j.log")"
  ids+=("$merge_id")
  echo "$me: work dir $workdir"
  [ -z "$train_id" ] || echo "  $job_prefix-train  job $train_id  -> $field"
  [ -z "$shard_id" ] || echo "  $job_prefix-shard  job ${shard_id}_[$array]  $shards shards of $spp spp -> $workdir/shards/"
  echo "  $job_prefix-merge  job $merge_id  -> $out_exr${out_png:+ and $out_png}"
  local joined
  joined="$(IFS=,; echo "${ids[*]}")"
  echo "watch:    squeue -j $joined    (when done: sacct -j $joined, where accounting is on)"
  echo "logs:     $workdir/logs/"
  echo "resubmit: $root/tools/slurm/submit_render.sh --resubmit $workdir [--shard K]"
  [ "$dry_run" = 0 ] || echo "$me: dry run, nothing was submitted"
}

# Expands an array spec like 1,4-6 to the shard numbers, one a line, checking each.
expand_shard_list() {
  local part first last k
  IFS=, read -ra parts <<<"$1"
  [ ${#parts[@]} -gt 0 ] || die "--shard: empty list"
  for part in "${parts[@]}"; do
    if [[ "$part" =~ ^([0-9]+)-([0-9]+)$ ]]; then
      first="$((10#${BASH_REMATCH[1]}))" last="$((10#${BASH_REMATCH[2]}))"
    elif [[ "$part" =~ ^[0-9]+$ ]]; then
      first="$((10#$part))" last="$first"
    else
      die "--shard: '$part' is not a shard number or a range A-B (e.g. --shard 3 or --shard 1,4-6)"
    fi
    [ "$first" -le "$last" ] || die "--shard: range $part is empty"
    [ "$last" -lt "$shards" ] || die "--shard: shard $last does not exist (the submission has shards 0..$((shards - 1)))"
    for ((k = first; k <= last; k++)); do echo "$k"; done
  done
}

# Writes the sorted shard numbers given one a line as an array spec of ranges: 0-3,5,7-8.
array_spec() {
  awk 'NF { if (NR > 1 && $1 == last + 1) { last = $1; next }
            if (NR > 1) spec = spec (spec == "" ? "" : ",") (first == last ? first : first "-" last)
            first = last = $1 }
       END { if (NR > 0) spec = spec (spec == "" ? "" : ",") (first == last ? first : first "-" last)
             print spec }'
}

# --- resubmission ---------------------------------------------------------------------------
if [ -n "$resubmit" ]; then
  [ ${#render_args[@]} -eq 0 ] || die "--resubmit takes no render arguments: it reruns what $resubmit/manifest.sh recorded"
  for entry in shards:--shards spp:--spp workdir:--workdir out_exr:--out out_png:--png \
    render:--render merge:--merge cpus:--cpus-per-task job_prefix:--job-name; do
    option="${entry%%:*}"
    [ -z "${!option}" ] || [ "$option:${!option}" = job_prefix:pg ] ||
      die "--resubmit reuses the recorded settings; ${entry#*:} cannot change them"
  done
  workdir="$(cd "$resubmit" 2>/dev/null && pwd)" || die "--resubmit: no such work dir: $resubmit"
  [ -f "$workdir/manifest.sh" ] || die "--resubmit: $workdir/manifest.sh not found (not a work dir of submit_render.sh)"
  override_partition="$partition" override_time="$time_limit" override_sbatch=("${extra_sbatch[@]}")
  # shellcheck source=/dev/null
  source "$workdir/manifest.sh"
  [ -z "$override_partition" ] || partition="$override_partition"
  [ -z "$override_time" ] || time_limit="$override_time"
  sbatch_args+=("${override_sbatch[@]}")

  # First of all: no job of the work dir may still be queued or running. squeue lists every job
  # and the ids are matched here (squeue -j fails for ids the controller has forgotten, which
  # would look like an unreachable controller); a failing squeue refuses the resubmission.
  if [ -f "$workdir/jobs.txt" ]; then
    recorded="$(awk '{print $4}' "$workdir/jobs.txt" | paste -sd, -)"
    listing="" squeue_error=""
    if ! command -v squeue >/dev/null; then
      squeue_error="squeue not found"
    elif ! listing="$(timeout 120 squeue -h -a -o '%F %A %i %j %T' 2>&1)"; then
      squeue_error="squeue failed: $listing"
    fi
    if [ -n "$squeue_error" ]; then
      [ "$dry_run" = 1 ] || die "cannot tell whether jobs of $workdir ($recorded) are still queued or running, so nothing was resubmitted: $squeue_error
(is the Slurm controller reachable? check with: scontrol ping)"
      echo "$me: warning: cannot tell whether jobs of $workdir are still queued or running ($squeue_error); a real --resubmit refuses until squeue works" >&2
    else
      active="$(awk -v ids="$recorded" '
        BEGIN { n = split(ids, list, ","); for (j = 1; j <= n; j++) wanted[list[j]] = 1 }
        ($1 in wanted) || ($2 in wanted) { print $3, $4, $5 }' <<<"$listing")"
      if [ -n "$active" ]; then
        die "jobs of $workdir are still queued or running; wait or scancel them first:
$active"
      fi
    fi
  fi

  train=0
  if [ "$guided" = 1 ] && [ ! -f "$field" ]; then
    [ "$field_given" = 0 ] || die "the guiding field $field given with --load-field no longer exists"
    train=1
  fi
  selected=() old_shards=()
  if [ "$train" = 1 ]; then
    # A retrained field need not equal the first (the thread count of the fit, the node, ...),
    # and merge refuses shards of different fields: every shard is rendered again.
    for ((k = 0; k < shards; k++)); do
      selected+=("$k")
      [ ! -f "$(shard_file "$k")" ] || old_shards+=("$(shard_file "$k")")
    done
    echo "$me: the guiding field $field is missing; the training job runs first, and every shard" \
      "is rendered again with the new field (shards of another field do not merge)${shard_list:+, not only --shard $shard_list}"
  elif [ -n "$shard_list" ]; then
    expanded="$(expand_shard_list "$shard_list" | sort -nu)"
    mapfile -t selected <<<"$expanded"
  else
    for ((k = 0; k < shards; k++)); do
      [ -f "$(shard_file "$k")" ] || selected+=("$k")
    done
  fi
  if [ ${#selected[@]} -eq 0 ] && [ "$train" = 0 ] && [ -f "$out_exr" ]; then
    echo "$me: nothing to resubmit: every shard and $out_exr exist (--shard K reruns shard K)"
    exit 0
  fi
  if [ ${#old_shards[@]} -gt 0 ]; then
    old_dir="$workdir/shards-old-field-$(date +%Y%m%d-%H%M%S)"
    if [ "$dry_run" = 1 ]; then
      echo "$me: would move the ${#old_shards[@]} shards of the old field to $old_dir/"
    else
      mkdir -p "$old_dir"
      mv -f "${old_shards[@]}" "$old_dir/"
      echo "$me: moved the ${#old_shards[@]} shards of the old field to $old_dir/"
    fi
  fi
  # The current job script, copied only for a real submission (a dry run changes nothing).
  if [ "$dry_run" = 0 ]; then
    cp "$job_script_source" "$workdir/job.sh"
    chmod +x "$workdir/job.sh"
  fi
  array=""
  [ ${#selected[@]} -eq 0 ] || array="$(printf '%s\n' "${selected[@]}" | array_spec)"
  for k in "${selected[@]}"; do
    echo "$me: shard $k (samples $(shard_begin "$k")..$(( $(shard_end "$k") - 1 ))) will be rerendered"
  done
  [ ${#selected[@]} -gt 0 ] || echo "$me: every shard exists; only the merge will run"
  submit_all "$train" "$array"
  exit 0
fi

# --- a new submission -------------------------------------------------------------------------
[ -z "$shard_list" ] || die "--shard only goes with --resubmit WORKDIR"
[ -n "$shards" ] || die "--shards K is required (see --help)"
[ -n "$spp" ] || die "--spp N is required (see --help)"
is_count "$shards" || die "--shards: '$shards' is not a positive integer"
is_count "$spp" || die "--spp: '$spp' is not a positive integer"
shards="$((10#$shards))" spp="$((10#$spp))"
[ "$shards" -le "$spp" ] || die "--shards $shards is more than --spp $spp: every shard needs at least one sample"
[ -z "$cpus" ] || is_count "$cpus" || die "--cpus-per-task: '$cpus' is not a positive integer"

render="$(absolute "${render:-$root/build/render}")"
merge="$(absolute "${merge:-$root/build/merge}")"
[ -x "$render" ] || die "render program not found or not executable: $render (build it, or pass --render PATH)"
[ -x "$merge" ] || die "merge program not found or not executable: $merge (build it, or pass --merge PATH)"

# Reads the render arguments the way render does: -D takes the next argument, -Dname=value is
# one, every other --name takes a value, as the next argument or after '=' (normalised here to
# --name value, so both forms are inspected alike).
guided=0 field_given=0 field="" has_threads=0 backend="" device="" simd=""
kept=()
count=${#render_args[@]}
i=0
while [ "$i" -lt "$count" ]; do
  arg="${render_args[i]}"
  case "$arg" in
    -h|--help|--help=*) die "render argument $arg: see render --help" ;;
    -D)
      [ $((i + 1)) -lt "$count" ] || die "render argument -D needs name=value after it"
      kept+=(-D "${render_args[i + 1]}")
      i=$((i + 2))
      continue ;;
    -D?*) kept+=("$arg"); i=$((i + 1)); continue ;;
    --*=*) name="${arg%%=*}" value="${arg#*=}"; i=$((i + 1)) ;;
    --*)
      [ $((i + 1)) -lt "$count" ] || die "render argument $arg needs a value after it (see render --help)"
      name="$arg" value="${render_args[i + 1]}"
      i=$((i + 2)) ;;
    *) kept+=("$arg"); i=$((i + 1)); continue ;;  # the scene (render judges anything else)
  esac
  case "$name" in
    --spp) die "render argument $arg: give the total with --spp N before --" ;;
    --out|--png) die "render argument $arg: give the merged image with --out/--png before --" ;;
    --sample-range|--save-field) die "render argument $arg: the script sets it for each job" ;;
    --time|--total-time|--guide-train-share) die "render argument $arg: a time-limited render is not reproducible, so shards of it cannot merge exactly; use --spp" ;;
    --guide-train-time) die "render argument $arg: every job must know the field's training spp; use --guide-train-spp, or train with render --guide-train-time S --save-field F first and pass --load-field F with the --guide-train-spp it prints" ;;
    --stats) die "render argument $arg: shards would overwrite one statistics file; per-job output is in the logs" ;;
    --load-field)
      [ -n "$value" ] || die "render argument --load-field needs a file"
      field="$(absolute "$value")" field_given=1
      [ -f "$field" ] || die "render argument --load-field: no such file: $value"
      continue ;;
    --guiding)
      case "$value" in
        on) guided=1 ;;
        off) guided=0 ;;
        *) die "render argument $arg: --guiding expects on or off" ;;
      esac ;;
    --threads) has_threads=1 ;;
    --backend)
      case "$value" in
        cpu|vulkan) backend="$value" ;;
        auto) die "render argument $arg: auto may pick another backend on another node, and merge refuses shards of different backends; pass --backend cpu or --backend vulkan --device NAME" ;;
        *) die "render argument $arg: --backend expects cpu or vulkan" ;;
      esac ;;
    --device) device="$value" ;;
    --simd)
      case "$value" in
        scalar|sse4|avx2) simd="$value" ;;
        *) die "render argument $arg: --simd expects scalar, sse4 or avx2" ;;
      esac ;;
  esac
  kept+=("$name" "$value")
done
render_args=("${kept[@]}")
if [ "$field_given" = 1 ] && [ "$guided" = 0 ]; then
  die "render argument --load-field needs --guiding on"
fi
if [ -n "$cpus" ] && [ "$has_threads" = 0 ]; then
  render_args+=(--threads "$cpus")
fi
# Pin the backend and the SIMD level: shards of different ones do not merge.
if [ -z "$backend" ]; then
  render_args+=(--backend cpu)
  echo "$me: note: added --backend cpu: every shard must run on the same backend and device" \
    "(for the Vulkan path pass --backend vulkan --device NAME in the render arguments)"
elif [ "$backend" = vulkan ] && [ -z "$device" ]; then
  echo "$me: note: --backend vulkan without --device: each node picks its own device, and merge" \
    "refuses shards of different devices; pass --device NAME unless every node has the same GPU"
fi
if [ -z "$simd" ]; then
  render_args+=(--simd sse4)
  echo "$me: note: added --simd sse4: every shard must use the same SIMD level, and the widest a" \
    "node has may differ between nodes (pass --simd avx2 where every node has AVX2)"
fi

workdir="$(absolute "${workdir:-pg-render-$(date +%Y%m%d-%H%M%S)}")"
if [ -e "$workdir/manifest.sh" ]; then
  die "$workdir already holds a submission (manifest.sh); pass another --workdir, or --resubmit $workdir"
fi
mkdir -p "$workdir/logs" "$workdir/shards"
workdir="$(cd "$workdir" && pwd)"
[ "$guided" = 0 ] || [ "$field_given" = 1 ] || field="$workdir/field.pgf"
out_exr="$(absolute "${out_exr:-$workdir/image.exr}")"
[[ "$out_exr" == *.exr ]] || die "--out: '$out_exr' does not end in .exr"
[ -z "$out_png" ] || out_png="$(absolute "$out_png")"
[ -z "$out_png" ] || [[ "$out_png" == *.png ]] || die "--png: '$out_png' does not end in .png"
submit_dir="$PWD"
sbatch_args=("${extra_sbatch[@]}")

{
  echo "# Written by tools/slurm/submit_render.sh on $(date '+%F %T'); read by job.sh and --resubmit."
  printf 'render=%q\nmerge=%q\n' "$render" "$merge"
  printf 'spp=%q\nshards=%q\n' "$spp" "$shards"
  printf 'guided=%q\nfield=%q\nfield_given=%q\n' "$guided" "$field" "$field_given"
  printf 'out_exr=%q\nout_png=%q\n' "$out_exr" "$out_png"
  printf 'submit_dir=%q\njob_prefix=%q\n' "$submit_dir" "$job_prefix"
  printf 'partition=%q\ntime_limit=%q\ncpus=%q\n' "$partition" "$time_limit" "$cpus"
  quoted_array render_args "${render_args[@]}"
  quoted_array sbatch_args "${sbatch_args[@]}"
} >"$workdir/manifest.sh"
cp "$job_script_source" "$workdir/job.sh"
chmod +x "$workdir/job.sh"

train=0
[ "$guided" = 0 ] || [ "$field_given" = 1 ] || train=1
submit_all "$train" "0-$((shards - 1))"
