#!/bin/bash
# Real-SLURM test of `talus submit` (issue 6, docs/cluster.md). Usage: slurm_test.sh TALUS SOURCE_DIR
#
# Brings up a one-node SLURM cluster on localhost (munged, slurmctld, slurmd in the foreground, in the
# background of this script, every path under a mktemp -d directory), then:
#   1. store S, partly local: `talus run` is killed (SIGKILL) right after its first run file is committed,
#      the other running run keeps its checkpoint;
#   2. `talus submit` the rest to SLURM; one array task is cancelled mid-run (scancel JOB_K); `talus submit`
#      again; wait for every job, the dependent collate job included;
#   3. store L: the same campaign with `talus run` alone;
#   4. S and L must hold the same bits for every physical number: `talus summary --format csv` without
#      wall_s, and h5dump of /runs (reals at %.17g) without the wall_s attributes.
# Every daemon (and any process of this private cluster: job steps, tasks) is stopped by PID on exit,
# whatever happens. Exit 0 pass, 1 fail, 77 skipped (SLURM cannot be installed or run here: the reason
# is printed).
set -u
cluster_pids() {   # every process that runs with our slurm.conf: slurmstepd, job scripts, talus tasks
  local p
  for p in /proc/[0-9]*; do
    p=${p#/proc/}
    [ "$p" = "$$" ] && continue
    tr '\0' '\n' 2>/dev/null <"/proc/$p/environ" | grep -qx "SLURM_CONF=$W/slurm.conf" && echo "$p"
  done
}
if [ "${1:-}" = --watchdog ]; then   # slurm_test.sh --watchdog PID DIR: cleans up after a SIGKILLed test
  parent=$2 W=$3
  while kill -0 "$parent" 2>/dev/null; do sleep 1; done
  [ -d "$W" ] || exit 0
  kill -TERM $(cat "$W/daemons" 2>/dev/null) $(cluster_pids) 2>/dev/null
  sleep 5
  kill -KILL $(cat "$W/daemons" 2>/dev/null) $(cluster_pids) 2>/dev/null
  exit 0
fi
TALUS=${1:?usage: slurm_test.sh TALUS SOURCE_DIR}
SRC=${2:?usage: slurm_test.sh TALUS SOURCE_DIR}
BUDGET=${TALUS_SLURM_TEST_BUDGET:-540}   # seconds for the whole test; ctest's TIMEOUT is 900
START=$SECONDS

say() { echo "[slurm_test $((SECONDS - START))s $BASHPID] $*"; }
skip() { say "SKIP: $*"; exit 77; }
W=""
dump_logs() {
  [ -n "$W" ] || return 0
  for f in "$W"/log/*.log "$W"/log/*.out "$W"/s/demo.d/slurm/logs/*.out; do
    [ -f "$f" ] || continue
    echo "---- tail of $f"
    tail -n 25 "$f"
  done
}
fail() { say "FAIL: $*"; dump_logs; exit 1; }
left() { echo $((BUDGET - (SECONDS - START))); }

[ -x "$TALUS" ] || fail "no talus binary at $TALUS"
TALUS=$(readlink -f "$TALUS")
[ -f "$SRC/campaigns/demo.yaml" ] || fail "no $SRC/campaigns/demo.yaml"

# ---- 0. SLURM and munge from Debian's packages ----------------------------------------------------
need=()
for c in munged munge slurmctld slurmd sbatch squeue scancel sinfo; do
  command -v "$c" >/dev/null 2>&1 || PATH=$PATH:/usr/sbin command -v "$c" >/dev/null 2>&1 || need+=("$c")
done
export PATH=$PATH:/usr/sbin
if [ ${#need[@]} -gt 0 ]; then
  [ "$(id -u)" = 0 ] || skip "missing ${need[*]} and not root, so cannot install them: sudo apt-get install slurm-wlm munge"
  command -v apt-get >/dev/null || skip "missing ${need[*]} and no apt-get here to install slurm-wlm munge"
  say "installing slurm-wlm munge (apt-get)"
  apt_install() {
    DEBIAN_FRONTEND=noninteractive timeout 300 apt-get install -y --no-install-recommends slurm-wlm munge \
      >>/tmp/talus-slurm-apt.log 2>&1
  }
  : >/tmp/talus-slurm-apt.log
  if ! apt_install && ! { timeout 300 apt-get update >>/tmp/talus-slurm-apt.log 2>&1 && apt_install; }; then
    tail -n 5 /tmp/talus-slurm-apt.log
    skip "apt-get install slurm-wlm munge failed (log above, /tmp/talus-slurm-apt.log)"
  fi
fi
[ "$(id -u)" = 0 ] || skip "the daemons run with SlurmUser=root here, which needs root (this test ran as $(id -un))"
for c in h5dump awk; do command -v $c >/dev/null || fail "$c is missing (hdf5-tools, gawk/mawk)"; done

# ---- the private cluster: every file under $W, every process stopped by PID --------------------
W=$(mktemp -d /tmp/talus-slurm-test.XXXXXX)
chmod 0755 "$W"
PIDS=()            # daemons, in start order
WATCHDOG=""
cleanup() {
  local rc=$?
  trap - EXIT INT TERM
  if [ "$BASHPID" != "$$" ]; then   # only the script itself stops the cluster, never a subshell of it
    say "subshell exits ($rc): the cluster stays up"
    exit $rc
  fi
  if [ -n "${SLURM_CONF:-}" ] && [ -f "$W/slurm.conf" ]; then
    timeout 10 scancel --full --quiet -u root >/dev/null 2>&1 || true
  fi
  local p pid
  for pid in $(cluster_pids); do
    [ "$pid" = "$WATCHDOG" ] || kill -TERM "$pid" 2>/dev/null
  done
  for ((i = ${#PIDS[@]} - 1; i >= 0; i--)); do kill -TERM "${PIDS[$i]}" 2>/dev/null; done
  for _ in $(seq 1 50); do
    alive=0
    for pid in "${PIDS[@]}" $(cluster_pids); do
      [ "$pid" = "$WATCHDOG" ] && continue
      kill -0 "$pid" 2>/dev/null && alive=1
    done
    [ $alive = 0 ] && break
    sleep 0.2
  done
  for pid in "${PIDS[@]}" $(cluster_pids); do
    [ "$pid" = "$WATCHDOG" ] && continue
    kill -0 "$pid" 2>/dev/null && { say "SIGKILL $pid"; kill -KILL "$pid" 2>/dev/null; }
  done
  for pid in "${PIDS[@]}"; do wait "$pid" 2>/dev/null; done
  [ -n "$WATCHDOG" ] && kill "$WATCHDOG" 2>/dev/null
  if [ $rc = 0 ] && [ -z "${TALUS_SLURM_TEST_KEEP:-}" ]; then rm -rf "$W"; else say "files kept in $W"; fi
  say "stopped every daemon; exit $rc"
  exit $rc
}
trap cleanup EXIT
trap 'exit 1' INT TERM

# A free pair of ports: 6817/6818 unless taken (another cluster, another run of this test).
port_free() { ! (exec 3<>/dev/tcp/127.0.0.1/"$1") 2>/dev/null; }
CTLD_PORT=6817
while ! port_free $CTLD_PORT || ! port_free $((CTLD_PORT + 1)); do
  CTLD_PORT=$((CTLD_PORT + 10))
  [ $CTLD_PORT -gt 7000 ] && skip "no free pair of ports in 6817..7000 on 127.0.0.1"
done
D_PORT=$((CTLD_PORT + 1))

mkdir -p "$W/munge/sock" "$W/state" "$W/spool" "$W/log"
chmod 0711 "$W/munge" "$W/munge/sock"   # munged refuses a socket directory others cannot traverse
dd if=/dev/urandom of="$W/munge/munge.key" bs=1024 count=1 status=none
chmod 0400 "$W/munge/munge.key"
# The watchdog outlives a SIGKILL of this script (ctest's timeout) and then stops what it started.
setsid "$0" --watchdog $$ "$W" </dev/null >/dev/null 2>&1 &
WATCHDOG=$!
SOCK=$W/munge/sock/munge.socket.2
munged -F -f --socket="$SOCK" --key-file="$W/munge/munge.key" --pid-file="$W/munge/munged.pid" \
  --seed-file="$W/munge/munged.seed" --log-file="$W/log/munged.log" >"$W/log/munged.out" 2>&1 &
PIDS+=($!)
echo "${PIDS[*]}" >"$W/daemons"
for _ in $(seq 1 50); do [ -S "$SOCK" ] && break; sleep 0.1; done
munge -S "$SOCK" -n </dev/null | unmunge -S "$SOCK" >/dev/null 2>&1 ||
  { dump_logs; skip "munged does not start or does not answer here (logs above)"; }

HOST=$(hostname -s)
CPUS=$(nproc)
cat >"$W/slurm.conf" <<EOF
# One-node cluster of tests/slurm/slurm_test.sh: no systemd, no cgroups, no accounting daemon.
ClusterName=talustest
SlurmctldHost=$HOST(127.0.0.1)
SlurmUser=root
SlurmdUser=root
SlurmctldPort=$CTLD_PORT
SlurmdPort=$D_PORT
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$SOCK
StateSaveLocation=$W/state
SlurmdSpoolDir=$W/spool
SlurmctldPidFile=$W/slurmctld.pid
SlurmdPidFile=$W/slurmd.pid
SlurmctldLogFile=$W/log/slurmctld.log
SlurmdLogFile=$W/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/filetxt
JobCompLoc=$W/log/jobcomp.txt
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
MpiDefault=none
SwitchType=switch/none
ReturnToService=2
MailProg=/bin/true
KillWait=10
MinJobAge=600
NodeName=$HOST NodeAddr=127.0.0.1 CPUs=$CPUS RealMemory=1000 State=UNKNOWN
PartitionName=debug Nodes=ALL Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF=$W/slurm.conf
unset TALUS_TEST_KILL SLURM_JOB_ID SLURM_ARRAY_JOB_ID SLURM_ARRAY_TASK_ID
slurmctld -D -f "$SLURM_CONF" >"$W/log/slurmctld.out" 2>&1 &
PIDS+=($!)
slurmd -D -f "$SLURM_CONF" >"$W/log/slurmd.out" 2>&1 &
PIDS+=($!)
echo "${PIDS[*]}" >"$W/daemons"

state=""
for _ in $(seq 1 120); do
  state=$(timeout 5 sinfo -h -n "$HOST" -o %t 2>/dev/null | head -n 1)
  [ "$state" = idle ] && break
  sleep 0.5
done
[ "$state" = idle ] || { dump_logs; skip "slurmctld/slurmd did not bring node $HOST to idle in 60 s (state '$state'; logs above)"; }
say "cluster up: node $HOST ($CPUS CPUs) idle, ports $CTLD_PORT/$D_PORT, files in $W"

# ---- the campaign: the demo, lighter (N = 300, a in {1, 4}: 4 runs) ----------------------------
# quiet_tff 15 instead of 3: a column that stands (a = 1, Bo = 30) then still runs ~10 s after its first
# checkpoint, long enough to be cancelled mid-run below (with 3 it ended within 2 s of it: a flaky test).
sed -e 's/^\(  particles:\) *500.*/\1 300\n  quiet_tff: 15/' -e 's/^\(  a:\) *\[[^]]*\]/\1 [1, 4]/' \
  "$SRC/campaigns/demo.yaml" >"$W/demo.yaml"
grep -q '^  particles: 300' "$W/demo.yaml" && grep -q '^  quiet_tff: 15' "$W/demo.yaml" &&
  grep -q '^  a: \[1, 4\]' "$W/demo.yaml" || fail "could not make the light copy of campaigns/demo.yaml"
mkdir -p "$W/s" "$W/l"
S=$W/s/demo.h5
L=$W/l/demo.h5

# ---- 0'. errors of talus submit ------------------------------------------------------------------
out=$("$TALUS" submit "$W/demo.yaml" --store "$S" --partition no-such-partition 2>&1); rc=$?
[ $rc = 2 ] && grep -q "no-such-partition: no such partition" <<<"$out" && grep -q "debug" <<<"$out" ||
  fail "a missing partition: want exit 2 naming it and the partitions, got $rc: $out"
mkdir -p "$W/nosbatch"
out=$(PATH=$W/nosbatch "$TALUS" submit "$W/demo.yaml" --store "$S" 2>&1); rc=$?
[ $rc = 2 ] && grep -q "sbatch is not on PATH" <<<"$out" && grep -q "talus run" <<<"$out" ||
  fail "no sbatch: want exit 2 and the advice, got $rc: $out"
out=$("$TALUS" submit "$W/demo.yaml" --store /proc/demo.h5 2>&1); rc=$?   # root may write anywhere but /proc
[ $rc = 2 ] && grep -q "cannot be written" <<<"$out" || fail "unwritable store: want exit 2, got $rc: $out"
[ -z "$(squeue -h)" ] || fail "a refused submit queued something: $(squeue -h)"
say "submit errors: ok"

# ---- 1. S, partly local: killed right after its first run is committed ------------------------------
TALUS_TEST_KILL=run_file_committed "$TALUS" run "$W/demo.yaml" --store "$S" --jobs 2 >"$W/log/local-part.out" 2>&1
rc=$?
[ $rc = 137 ] || fail "the local part should be killed (137) after its first run file, got $rc: $(tail -n 5 "$W/log/local-part.out")"
nruns=$(ls "$W/s/demo.d/runs/" | grep -c '\.h5$')
nckpt=$(ls "$W/s/demo.d/checkpoints/" 2>/dev/null | grep -c '\.ckpt$')
[ "$nruns" = 1 ] || fail "after the local part: $nruns run files, want 1"
say "local part: 1 run finished, $nckpt checkpoint(s) left"

# ---- 2. the rest under SLURM; cancel one task mid-run; resubmit ------------------------------------
"$TALUS" submit "$W/demo.yaml" --store "$S" --partition debug --time 00:15:00 --max-parallel 2 \
  >"$W/log/submit1.out" 2>&1 || fail "talus submit: $(cat "$W/log/submit1.out")"
cat "$W/log/submit1.out"
jobs_txt=$W/s/demo.d/slurm/jobs.txt
A1=$(awk '$2 == "array" && $3 == 1 {print $1}' "$jobs_txt")
[ -n "$A1" ] || fail "no array job in $jobs_txt"
grep -q -- "--task \"\$SLURM_ARRAY_TASK_ID\" --tasks 3" "$W/s/demo.d/slurm/array.sh" ||
  fail "array.sh does not run 3 tasks: $(tail -n 2 "$W/s/demo.d/slurm/array.sh")"
# Cancel task 1 once its run (line 2 of the frozen list; it had no checkpoint) has checkpointed.
victim=$(sed -n 2p "$W/s/demo.d/slurm/runs-1.txt")
[ -n "$victim" ] || fail "no second run in runs-1.txt"
[ -f "$W/s/demo.d/checkpoints/$victim.ckpt" ] && fail "run $victim has a checkpoint already: the test needs a fresh one"
while [ ! -f "$W/s/demo.d/checkpoints/$victim.ckpt" ]; do
  [ "$(left)" -gt 0 ] || fail "task ${A1}_1 never checkpointed run $victim"
  [ -f "$W/s/demo.d/runs/$victim.h5" ] && fail "run $victim finished before it was seen running"
  sleep 0.2
done
sleep 2
[ -f "$W/s/demo.d/runs/$victim.h5" ] && fail "run $victim finished before it could be cancelled (too fast)"
scancel "${A1}_1" || fail "scancel ${A1}_1"
for _ in $(seq 1 150); do [ -z "$(squeue -h -r -j "$A1" -o %i 2>/dev/null | grep "^${A1}_1\$")" ] && break; sleep 0.2; done
[ -f "$W/s/demo.d/runs/$victim.h5" ] && fail "run $victim finished although its task was cancelled"
[ -f "$W/s/demo.d/checkpoints/$victim.ckpt" ] || fail "the cancelled run $victim left no checkpoint"
for _ in $(seq 1 50); do grep -q "^stopped: " "$W/s/demo.d/slurm/logs/array-${A1}_1.out" && break; sleep 0.2; done
grep -q "^stopped: " "$W/s/demo.d/slurm/logs/array-${A1}_1.out" ||
  fail "task ${A1}_1 did not stop on scancel's SIGTERM (checkpoint, exit 130): $(tail -n 3 "$W/s/demo.d/slurm/logs/array-${A1}_1.out")"
say "cancelled task ${A1}_1 mid-run (run $victim, checkpoint kept)"
"$TALUS" status "$S"

"$TALUS" submit "$W/demo.yaml" --store "$S" --partition debug --time 00:15:00 --max-parallel 2 \
  >"$W/log/submit2.out" 2>&1 || fail "second talus submit: $(cat "$W/log/submit2.out")"
cat "$W/log/submit2.out"
grep -q "$victim" "$W/s/demo.d/slurm/runs-2.txt" || fail "the resubmission does not run the cancelled run $victim"

# Wait until none of the store's jobs is in the queue.
while :; do
  ids=$(awk '{print $1}' "$jobs_txt" | paste -sd, -)
  q=$(squeue -h -r -j "$ids" -o '%i %T' 2>/dev/null)
  [ -z "$q" ] && break
  [ "$(left)" -gt 0 ] || fail "SLURM jobs still queued after ${BUDGET}s: $q"
  sleep 1
done
say "every SLURM job of the store ended"
grep -l "resumed from its checkpoint" "$W"/s/demo.d/slurm/logs/array-*.out >/dev/null ||
  fail "no array task resumed from a checkpoint"
grep -q "collated 4 run file(s)" "$W"/s/demo.d/slurm/logs/collate-*.out ||
  fail "the collate job did not collate the 4 runs: $(cat "$W"/s/demo.d/slurm/logs/collate-*.out 2>&1)"
st=$("$TALUS" status "$S") || fail "talus status $S"
echo "$st"
grep -q "4 runs: .* 0 failed, 0 running, 0 pending" <<<"$st" || fail "not every run finished under SLURM"

# ---- 3. L: the same campaign, locally -----------------------------------------------------------
"$TALUS" run "$W/demo.yaml" --store "$L" --jobs 2 >"$W/log/local.out" 2>&1 ||
  fail "talus run (local): $(tail -n 5 "$W/log/local.out")"
say "local store done"

# ---- 4. the same bits ----------------------------------------------------------------------------
csv_without_timing() {   # talus summary --format csv without the wall-clock column
  "$TALUS" summary "$1" --format csv 2>/dev/null | awk -F, -v OFS=, '
    NR == 1 { for (i = 1; i <= NF; i++) if ($i == "wall_s") w = i }
    { if (w) { for (i = w; i < NF; i++) $i = $(i + 1); NF-- } print }'
}
csv_without_timing "$S" >"$W/s.csv"
csv_without_timing "$L" >"$W/l.csv"
[ "$(wc -l <"$W/s.csv")" = 5 ] || fail "summary of S: want a header and 4 rows: $(cat "$W/s.csv")"
head -n 1 "$W/s.csv" | grep -q wall_s && fail "wall_s was not removed"
diff "$W/s.csv" "$W/l.csv" >"$W/csv.diff" || fail "summary tables differ (SLURM vs local): $(cat "$W/csv.diff")"

runs_dump() {   # every group, dataset and attribute of /runs, reals at 17 digits, without wall_s, written
                # and each run's profile/ (its timings: docs/store.md)
  h5dump -m %.17g -g /runs "$1" | tail -n +2 | awk '
    skip { if ($0 ~ /^ *}$/ && length($0) - length(ltrim($0)) == depth) skip = 0; next }
    /(ATTRIBUTE "(wall_s|written)"|GROUP "profile") \{/ { skip = 1; depth = length($0) - length(ltrim($0)); next }
    { print }
    function ltrim(s) { sub(/^ +/, "", s); return s }'
}
runs_dump "$S" >"$W/s.dump"
runs_dump "$L" >"$W/l.dump"
[ "$(grep -c 'DATASET "x"' "$W/s.dump")" -ge 4 ] || fail "the dump of S lacks the deposits"
grep -q '"wall_s"\|"written"' "$W/s.dump" && fail "wall_s or written was not removed from the dump"
grep -q 'ATTRIBUTE "eta"' "$W/s.dump" || fail "the dump of S lacks the scalars"
diff "$W/s.dump" "$W/l.dump" >"$W/dump.diff" ||
  fail "/runs differ (SLURM vs local), $(wc -l <"$W/dump.diff") diff lines: $(head -n 20 "$W/dump.diff")"
say "PASS: the store run partly locally and under SLURM (a task cancelled, resubmitted) holds the same bits as" \
  "the local one ($(wc -l <"$W/s.dump") lines of /runs, 4 runs)"
exit 0
