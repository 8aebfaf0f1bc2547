#!/usr/bin/env bash
# Runs tools/slurm/submit_render.sh on a real one-node Slurm cluster started for the test and
# checks that the sharded render merges exactly:
#   bash tools/slurm/test_local_cluster.sh [BUILD_DIR]      (ctest -L slurm runs it)
# 1. starts munged (a fresh key, socket, pid and log files in a temporary folder), slurmctld and
#    slurmd on this host (slurm.conf in the same folder: one node with CPUs=$(nproc), no cgroups,
#    no accounting; SLURM_CONF points the client commands at it; free ports picked at random),
# 2. submits the built-in Cornell box (32x24, guided with an 8 spp training budget, render
#    arguments partly in --name=value form, --guiding=on among them, no --backend or --simd, so
#    the script pins --backend cpu --simd sse4) as a training job, 4 shards of 10 spp (ranges
#    0:2, 2:5, 5:7, 7:10) and a merge, waits for them, checks every job COMPLETED under its name
#    (pg-train, pg-shard, pg-merge), the shard files, the per-task logs and the pinned arguments,
# 3. checks the merged EXR against one `render --load-field FIELD --spp 10` bit for bit
#    (compare --exact),
# 4. deletes shard 1 and the image, checks that a dry-run --resubmit finds exactly shard 1 and
#    leaves job.sh alone, that a --resubmit refuses (nothing submitted) while squeue cannot reach
#    the controller, resubmits shard 1 for real and checks the new merge bit for bit again,
# 5. checks that an unguided submission has no training job (dry run),
# 6. render arguments in --name=value form (dry runs): --spp=4 is refused (non-zero, no work
#    dir), --threads=1 is kept under --cpus-per-task 2 and --load-field=F skips training,
# 7. deletes the field: a dry-run --resubmit plans training and every shard,
# and on exit cancels its jobs, stops every daemon it started and removes the folder
# (PG_SLURM_TEST_KEEP=1 keeps it). Every wait has a deadline (PG_SLURM_TEST_TIMEOUT seconds
# in all, default 300); the daemons run under `timeout` too, so they end even if this script is
# killed.
# Exit status: 0 passed, 1 failed, 77 skipped (CTest SKIP_RETURN_CODE): not root, or the Slurm
# or MUNGE programs are missing (Debian: slurm-wlm munge), or a daemon does not start.
# PG_REQUIRE_SLURM=1 (tools/setup.sh sets it when it runs as root, having installed the
# packages) turns those skips into failures.
set -uo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build_dir="$(cd "${1:-$root/build}" 2>/dev/null && pwd)" || {
  echo "slurm test: FAILED: no build dir ${1:-$root/build}"
  exit 1
}
budget="${PG_SLURM_TEST_TIMEOUT:-300}"
started_at="$SECONDS"
tmp=""
daemon_pids=()

say() { echo "slurm test: $*"; }

skip() {
  if [ "${PG_REQUIRE_SLURM:-0}" = 1 ]; then
    say "FAILED: $* (PG_REQUIRE_SLURM=1: no skipping)"
    exit 1
  fi
  say "SKIPPED: $*"
  exit 77
}

show_logs() {
  [ -n "$tmp" ] || return 0
  local file
  for file in "$tmp"/work/logs/*.log; do
    [ -f "$file" ] || continue
    echo "---- ${file#"$tmp"/}"
    tail -n 30 "$file"
  done
  # The daemons' logs (their .out files repeat them) and the single render's output.
  for file in "$tmp"/log/*.log "$tmp/log/reference.out"; do
    [ -f "$file" ] || continue
    echo "---- ${file#"$tmp"/} (last 30 lines)"
    tail -n 30 "$file"
  done
}

fail() {
  say "FAILED: $*"
  show_logs
  exit 1
}

remaining() { echo $((budget - (SECONDS - started_at))); }

# Stops a daemon started by start_daemon: TERM to its `timeout` wrapper (which passes it on),
# then KILL to both after 10 s.
stop_daemon() {
  local pid="$1" pidfile="$2" i child=""
  [ -f "$pidfile" ] && child="$(cat "$pidfile" 2>/dev/null)"
  kill -TERM "$pid" 2>/dev/null || return 0
  for ((i = 0; i < 50; i++)); do
    kill -0 "$pid" 2>/dev/null || break
    sleep 0.2
  done
  if kill -0 "$pid" 2>/dev/null; then
    kill -KILL "$pid" 2>/dev/null
    [[ "$child" =~ ^[0-9]+$ ]] && kill -KILL "$child" 2>/dev/null
  fi
  wait "$pid" 2>/dev/null
  return 0
}

cleanup() {
  local status=$?
  trap - EXIT
  if [ -n "$tmp" ] && [ -f "$tmp/slurm.conf" ] && [ ${#daemon_pids[@]} -gt 1 ]; then
    # Cancel whatever is left (a failed or timed-out run), so no job outlives the cluster.
    timeout 10 scancel --quiet --user=root 2>/dev/null
    local i
    for ((i = 0; i < 30; i++)); do
      [ -z "$(timeout 5 squeue -h 2>/dev/null)" ] && break
      sleep 0.5
    done
  fi
  local entry
  for ((i = ${#daemon_pids[@]} - 1; i >= 0; i--)); do
    entry="${daemon_pids[i]}"
    stop_daemon "${entry%%:*}" "${entry#*:}"
  done
  if [ -n "$tmp" ]; then
    if [ "${PG_SLURM_TEST_KEEP:-0}" = 1 ]; then
      say "kept $tmp"
    else
      rm -rf "$tmp"
    fi
  fi
  say "$( [ $status = 0 ] && echo passed || echo "exit status $status") in $((SECONDS - started_at)) s"
  exit $status
}

# Starts "$@" in the background under `timeout` (so it ends even if this script is killed);
# $1: name for the log, $2: the daemon's pid file.
start_daemon() {
  local name="$1" pidfile="$2"
  shift 2
  timeout -k 10 $((budget + 120)) "$@" >"$tmp/log/$name.out" 2>&1 &
  daemon_pids+=("$!:$pidfile")
}

# Waits until "$@" succeeds, at most $1 seconds; returns 1 on timeout.
wait_for() {
  local seconds="$1" i
  shift
  for ((i = 0; i < seconds * 4; i++)); do
    "$@" >/dev/null 2>&1 && return 0
    sleep 0.25
  done
  return 1
}

# --- what the test needs -----------------------------------------------------------------------
[ "$(id -u)" = 0 ] || skip "needs root (slurmd and slurmctld run as root here, SlurmUser=root)"
for program in munged munge unmunge slurmctld slurmd sbatch squeue scontrol scancel sinfo timeout; do
  command -v "$program" >/dev/null ||
    skip "$program not found (Debian packages: slurm-wlm munge; tools/setup.sh installs them)"
done
render="$build_dir/render"
merge="$build_dir/merge"
compare="$build_dir/compare"
for program in "$render" "$merge" "$compare"; do
  [ -x "$program" ] || fail "$program not found: build the project first (or pass BUILD_DIR)"
done
# (The help is read whole first: under pipefail, `--help | grep -q` fails when grep stops reading
# before the program has written everything and the program dies of SIGPIPE.)
help="$("$render" --help 2>&1)"
grep -q -- --sample-range <<<"$help" || fail "$render --help lists no --sample-range"
help="$("$compare" --help 2>&1)"
grep -q -- --exact <<<"$help" || fail "$compare --help lists no --exact"

trap cleanup EXIT
trap 'exit 1' INT TERM HUP
tmp="$(mktemp -d "${TMPDIR:-/tmp}/pg-slurm-test.XXXXXX")" || fail "mktemp failed"
# munged wants every folder above its socket searchable by all.
chmod 755 "$tmp"
mkdir -p "$tmp/munge-key" "$tmp/munge-run" "$tmp/state" "$tmp/spool" "$tmp/log" "$tmp/work"
chmod 700 "$tmp/munge-key"
chmod 755 "$tmp/munge-run"
say "temporary folder $tmp"

# --- munged ------------------------------------------------------------------------------------
socket="$tmp/munge-run/munge.socket"
if ! head -c 128 /dev/urandom >"$tmp/munge-key/munge.key" || ! chmod 400 "$tmp/munge-key/munge.key"; then
  fail "cannot write a munge key in $tmp"
fi
start_daemon munged "$tmp/munge-run/munged.pid" munged --foreground \
  --key-file="$tmp/munge-key/munge.key" --socket="$socket" --pid-file="$tmp/munge-run/munged.pid" \
  --seed-file="$tmp/munge-key/munged.seed" --log-file="$tmp/log/munged.log"
munge_works() { munge -S "$socket" -n | unmunge -S "$socket"; }
wait_for 15 munge_works || { show_logs; skip "munged did not start (log above)"; }

# --- slurmctld and slurmd ------------------------------------------------------------------------
# A port nothing listens on (bash's /dev/tcp: a refused connection means free).
pick_port() {
  local port i
  for ((i = 0; i < 100; i++)); do
    port=$((20000 + RANDOM % 40000))
    [ "$port" != "${1:-}" ] || continue
    if ! (exec 3<>"/dev/tcp/127.0.0.1/$port") 2>/dev/null; then
      echo "$port"
      return 0
    fi
  done
  return 1
}
ctld_port="$(pick_port)" || fail "no free TCP port found"
slurmd_port="$(pick_port "$ctld_port")" || fail "no free TCP port found"
node="$(hostname -s)"
cat >"$tmp/slurm.conf" <<EOF
# One-node cluster of tools/slurm/test_local_cluster.sh (removed when the test ends).
ClusterName=pgtest
SlurmctldHost=$node(127.0.0.1)
SlurmUser=root
SlurmdUser=root
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
AuthType=auth/munge
AuthInfo=socket=$socket
CredType=cred/munge
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/log/slurmctld.log
SlurmdLogFile=$tmp/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/backfill
MpiDefault=none
SwitchType=switch/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MailProg=/bin/true
ReturnToService=2
MinJobAge=900
NodeName=$node NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=pgtest Nodes=$node Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF="$tmp/slurm.conf"
start_daemon slurmctld "$tmp/slurmctld.pid" slurmctld -D -c -f "$SLURM_CONF"
controller_up() { timeout 5 scontrol ping | grep -q 'is UP'; }
wait_for 30 controller_up || { show_logs; skip "slurmctld did not start (logs above)"; }
start_daemon slurmd "$tmp/slurmd.pid" slurmd -D -f "$SLURM_CONF" -N "$node"
node_idle() { [ "$(timeout 5 sinfo -h -n "$node" -o %t)" = idle ]; }
wait_for 30 node_idle || { show_logs; skip "slurmd did not register node $node as idle (logs above)"; }
say "cluster up: node $node, $(nproc) CPUs, ports $ctld_port/$slurmd_port, $((SECONDS - started_at)) s"

# --- helpers on jobs -----------------------------------------------------------------------------
# Waits until none of the comma-separated job ids $1 is queued or running.
wait_jobs() {
  local ids="$1" queued
  while :; do
    queued="$(timeout 10 squeue -h -o '%i %j %T %r' -j "$ids" 2>&1)" ||
      fail "squeue -j $ids failed: $queued"
    [ -n "$queued" ] || return 0
    [ "$(remaining)" -gt 0 ] || fail "jobs still queued or running after ${budget} s:
$queued"
    sleep 0.5
  done
}

# Prints "name state" for every job (every array task) of the comma-separated ids $1.
job_states() {
  local id
  IFS=, read -ra list <<<"$1"
  for id in "${list[@]}"; do
    timeout 10 scontrol show job -o "$id" | sed -E 's/.*JobName=([^ ]*).* JobState=([^ ]*).*/\1 \2/' ||
      fail "scontrol show job $id failed"
  done
}

# Checks the jobs of $1 (ids) against the expected sorted "name state" lines $2.
check_states() {
  local states
  states="$(job_states "$1" | sort)"
  [ "$states" = "$2" ] || fail "job states of $1:
$states
expected:
$2"
}

recorded_ids() { awk -v role="$1" '$3 == role { print $4 }' "$tmp/work/jobs.txt" | tail -n 1; }

submit="$root/tools/slurm/submit_render.sh"
render_args=(--res=32x24 --threads 1 --seed=7 --guiding=on --guide-train-spp 8)
# What submit_render.sh records for them: normalised, with the backend and SIMD level pinned.
recorded_args="render_args=( --res 32x24 --threads 1 --seed 7 --guiding on --guide-train-spp 8 --backend cpu --simd sse4 )"
cd "$tmp" || fail "cannot enter $tmp"

# --- 2. train, 4 shards, merge -------------------------------------------------------------------
output="$(timeout 60 bash "$submit" --shards 4 --spp 10 --workdir "$tmp/work" --render "$render" \
  --merge "$merge" --png "$tmp/work/image.png" -- "${render_args[@]}" 2>&1)" ||
  fail "submit_render.sh failed:
$output"
echo "$output"
train_id="$(recorded_ids train)" shard_id="$(recorded_ids shard)" merge_id="$(recorded_ids merge)"
if [ -z "$train_id" ] || [ -z "$shard_id" ] || [ -z "$merge_id" ]; then
  fail "work/jobs.txt does not record a train, a shard and a merge job"
fi
echo "$output" | grep -q "squeue -j $train_id,$shard_id,$merge_id" ||
  fail "submit_render.sh did not print the squeue command for jobs $train_id,$shard_id,$merge_id"
wait_jobs "$train_id,$shard_id,$merge_id"
check_states "$train_id,$shard_id,$merge_id" "pg-merge COMPLETED
pg-shard COMPLETED
pg-shard COMPLETED
pg-shard COMPLETED
pg-shard COMPLETED
pg-train COMPLETED"
say "train, 4 shards and merge COMPLETED at $((SECONDS - started_at)) s"
for file in field.pgf image.exr image.png shards/shard_0_2.exr shards/shard_2_5.exr \
  shards/shard_5_7.exr shards/shard_7_10.exr "logs/train_$train_id.log" \
  "logs/merge_$merge_id.log" "logs/shard_${shard_id}_0.log" "logs/shard_${shard_id}_3.log"; do
  [ -s "$tmp/work/$file" ] || fail "work/$file is missing or empty"
done
[ "$(find "$tmp/work/shards" -name '*.exr' | wc -l)" = 4 ] || fail "work/shards holds other files than the 4 shards"
grep -qxF -- "$recorded_args" "$tmp/work/manifest.sh" || fail "work/manifest.sh does not record
$recorded_args:
$(grep render_args "$tmp/work/manifest.sh")"
echo "$output" | grep -q "note: added --backend cpu" || fail "no note on the added --backend cpu"
echo "$output" | grep -q "note: added --simd sse4" || fail "no note on the added --simd sse4"

# --- 3. the merged image against one render of all samples ---------------------------------------
timeout 120 "$render" "${render_args[@]}" --backend cpu --simd sse4 --load-field "$tmp/work/field.pgf" --spp 10 \
  --out "$tmp/reference.exr" >"$tmp/log/reference.out" 2>&1 ||
  fail "the single render failed: $(cat "$tmp/log/reference.out")"
result="$(timeout 60 "$compare" --exact "$tmp/work/image.exr" "$tmp/reference.exr" 2>&1)" ||
  fail "merged image differs from one render --load-field --spp 10: $result"
say "merged image == single render, bit for bit"

# --- 4. resubmission of one shard ---------------------------------------------------------------
rm -f "$tmp/work/shards/shard_2_5.exr" "$tmp/work/image.exr" "$tmp/work/image.png"
jobs_before="$(wc -l <"$tmp/work/jobs.txt")"
echo "# stale" >>"$tmp/work/job.sh"  # a resubmission that submits nothing must not replace it
output="$(timeout 60 bash "$submit" --resubmit "$tmp/work" --dry-run 2>&1)" ||
  fail "submit_render.sh --resubmit --dry-run failed:
$output"
echo "$output" | grep -q "shard 1 (samples 2..4) will be rerendered" ||
  fail "--resubmit --dry-run did not find the missing shard 1:
$output"
[ "$(echo "$output" | grep -c 'will be rerendered')" = 1 ] ||
  fail "--resubmit --dry-run would rerender more than shard 1:
$output"
[ "$(wc -l <"$tmp/work/jobs.txt")" = "$jobs_before" ] || fail "--dry-run submitted jobs"
# A controller nobody listens on: squeue fails, so the resubmission must refuse. (The short
# MessageTimeout spares the 9 s the client otherwise spends retrying the refused connection.)
dead_port="$(pick_port "$ctld_port")" || fail "no free TCP port found"
sed "s/^SlurmctldPort=.*/SlurmctldPort=$dead_port/" "$SLURM_CONF" >"$tmp/dead.conf"
echo "MessageTimeout=1" >>"$tmp/dead.conf"
output="$(SLURM_CONF="$tmp/dead.conf" timeout 120 bash "$submit" --resubmit "$tmp/work" 2>&1)" &&
  fail "--resubmit went ahead while squeue could not reach the controller:
$output"
echo "$output" | grep -q "cannot tell whether jobs of .* are still queued or running" ||
  fail "--resubmit without a controller did not say why it refused:
$output"
[ "$(wc -l <"$tmp/work/jobs.txt")" = "$jobs_before" ] || fail "--resubmit without a controller submitted jobs"
[ "$(tail -n 1 "$tmp/work/job.sh")" = "# stale" ] || fail "a resubmission that submitted nothing replaced job.sh"
say "resubmit refused while squeue failed, at $((SECONDS - started_at)) s"
output="$(timeout 60 bash "$submit" --resubmit "$tmp/work" --shard 1 2>&1)" ||
  fail "submit_render.sh --resubmit --shard 1 failed:
$output"
echo "$output"
shard_id="$(recorded_ids shard)" merge_id="$(recorded_ids merge)"
[ "$(wc -l <"$tmp/work/jobs.txt")" = $((jobs_before + 2)) ] ||
  fail "--resubmit --shard 1 did not submit exactly a shard and a merge job"
wait_jobs "$shard_id,$merge_id"
check_states "$shard_id,$merge_id" "pg-merge COMPLETED
pg-shard COMPLETED"
[ -s "$tmp/work/logs/shard_${shard_id}_1.log" ] || fail "no log logs/shard_${shard_id}_1.log"
result="$(timeout 60 "$compare" --exact "$tmp/work/image.exr" "$tmp/reference.exr" 2>&1)" ||
  fail "image merged after resubmitting shard 1 differs from the single render: $result"
say "resubmitted shard 1 and merged again: == single render, bit for bit"

# --- 5. unguided: no training job ----------------------------------------------------------------
output="$(timeout 60 bash "$submit" --dry-run --shards 2 --spp 4 --workdir "$tmp/unguided" \
  --render "$render" --merge "$merge" -- --res 32x24 --backend cpu 2>&1)" ||
  fail "unguided dry run failed:
$output"
if echo "$output" | grep -q "pg-train"; then
  fail "an unguided submission has a training job:
$output"
fi
echo "$output" | grep -q -- "--array=0-1" || fail "unguided dry run has no array 0-1:
$output"
say "unguided submission: no training job"

# --- 6. render arguments in --name=value form (dry runs) ------------------------------------------
output="$(timeout 60 bash "$submit" --dry-run --shards 2 --spp 4 --workdir "$tmp/refused" \
  --render "$render" --merge "$merge" -- --res=32x24 --spp=4 2>&1)" &&
  fail "render argument --spp=4 was not refused:
$output"
echo "$output" | grep -q -- "render argument --spp=4: give the total with --spp N before --" ||
  fail "render argument --spp=4 refused without the reason:
$output"
[ ! -e "$tmp/refused" ] || fail "a refused submission wrote its work dir"
output="$(timeout 60 bash "$submit" --dry-run --shards 2 --spp 4 --cpus-per-task 2 \
  --workdir "$tmp/loaded" --render "$render" --merge "$merge" -- --res=32x24 --threads=1 \
  --guiding=on --load-field="$tmp/work/field.pgf" 2>&1)" ||
  fail "dry run with --threads=1 --load-field=F failed:
$output"
if echo "$output" | grep -q "pg-train"; then
  fail "a submission with --load-field=F has a training job:
$output"
fi
grep -qxF "render_args=( --res 32x24 --threads 1 --guiding on --backend cpu --simd sse4 )" \
  "$tmp/loaded/manifest.sh" || fail "--threads=1 --load-field=F recorded wrong render arguments:
$(grep render_args "$tmp/loaded/manifest.sh")"
grep -qxF "field=$tmp/work/field.pgf" "$tmp/loaded/manifest.sh" ||
  fail "--load-field=F did not record the field: $(grep '^field=' "$tmp/loaded/manifest.sh")"
say "--spp=4 refused; --threads=1 kept, --load-field=F used"

# --- 7. the field lost: a resubmission retrains and renders every shard ---------------------------
rm -f "$tmp/work/field.pgf"
output="$(timeout 60 bash "$submit" --resubmit "$tmp/work" --shard 2 --dry-run 2>&1)" ||
  fail "--resubmit --dry-run without the field failed:
$output"
echo "$output" | grep -q "every shard is rendered again" ||
  fail "--resubmit without the field does not say it renders every shard again:
$output"
echo "$output" | grep -q -- "--array=0-3 " || fail "--resubmit without the field does not render all 4 shards:
$output"
echo "$output" | grep -q "pg-train" || fail "--resubmit without the field has no training job:
$output"
[ "$(find "$tmp/work/shards" -name '*.exr' | wc -l)" = 4 ] || fail "a dry run moved the old shards"
say "lost field: training and all 4 shards planned"
