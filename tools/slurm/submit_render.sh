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
# The render arguments (after --) are the scene and render's options (see render --help); the
# script adds --spp, --sample-range, --out, --save-field and --load-field itself and refuses
# them there (and --png, --time, --stats), except --load-field FIELD, which uses an existing
# field and skips the training job.
#
# Resubmission (after a shard failed; uses only what WORKDIR/manifest.sh recorded):
#   --resubmit WORKDIR    rerun the shards whose EXR is missing (and the training job first
#                         if the field is missing), then the merge
#   --shard LIST          with --resubmit: rerun exactly these shards, e.g. 3 or 1,4-6
#   --partition, --time, --sbatch-arg, --dry-run apply to the resubmitted jobs (partition and
#   time replace the recorded ones, sbatch arguments are added).
# It refuses while a job of the work dir is still pending or running (scancel it first).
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
  cp "$job_script_source" "$workdir/job.sh"

  if [ "$dry_run" = 0 ] && [ -f "$workdir/jobs.txt" ]; then
    recorded="$(awk '{print $4}' "$workdir/jobs.txt" | paste -sd, -)"
    active="$(squeue -h -o '%i %j %T' -j "$recorded" 2>/dev/null || true)"
    if [ -n "$active" ]; then
      die "jobs of $workdir are still queued or running; wait or scancel them first:
$active"
    fi
  fi

  train=0
  if [ "$guided" = 1 ] && [ ! -f "$field" ]; then
    [ "$field_given" = 0 ] || die "the guiding field $field given with --load-field no longer exists"
    train=1
  fi
  selected=()
  if [ -n "$shard_list" ]; then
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
  array="$(IFS=,; echo "${selected[*]}")"
  for k in "${selected[@]}"; do
    echo "$me: shard $k (samples $(shard_begin "$k")..$(( $(shard_end "$k") - 1 ))) will be rerendered"
  done
  [ ${#selected[@]} -gt 0 ] || echo "$me: every shard exists; only the merge will run"
  [ "$train" = 0 ] || echo "$me: the guiding field $field is missing; the training job runs first"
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

guided=0 field_given=0 field="" has_threads=0
kept=()
for ((i = 0; i < ${#render_args[@]}; i++)); do
  arg="${render_args[i]}"
  next="${render_args[i + 1]:-}"
  case "$arg" in
    --spp|--spp=*) die "render argument $arg: give the total with --spp N before --" ;;
    --out|--out=*|--png|--png=*) die "render argument $arg: give the merged image with --out/--png before --" ;;
    --sample-range|--sample-range=*|--save-field|--save-field=*)
      die "render argument $arg: the script sets it for each job" ;;
    --time|--time=*) die "render argument $arg: a time-limited render is not reproducible, so shards of it cannot merge exactly; use --spp" ;;
    --stats|--stats=*) die "render argument $arg: shards would overwrite one statistics file; per-job output is in the logs" ;;
    -h|--help) die "render argument $arg: see render --help" ;;
    --load-field)
      [ -n "$next" ] || die "render argument --load-field needs a file"
      field="$(absolute "$next")" field_given=1
      [ -f "$field" ] || die "render argument --load-field: no such file: $next"
      i=$((i + 1))
      continue ;;
    --guiding)
      [ "$next" != on ] || guided=1
      [ "$next" != off ] || guided=0 ;;
    --threads) has_threads=1 ;;
  esac
  kept+=("$arg")
done
render_args=("${kept[@]}")
if [ "$field_given" = 1 ] && [ "$guided" = 0 ]; then
  die "render argument --load-field needs --guiding on"
fi
if [ -n "$cpus" ] && [ "$has_threads" = 0 ]; then
  render_args+=(--threads "$cpus")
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
