#!/usr/bin/env bash
# The largest stable dt_factor, by bisection, for k_n in KNS and with / without damping (docs/stability.md).
#
#   bench/stability.sh                                 # all four cases, 2 at a time
#   KNS="1e10" RESTITUTIONS="0.45" ITER=6 bench/stability.sh
#
# A run is `talus simulate --set particles=$N --set dt_factor=X --set max_tff=$MAX_TFF` (N = 200, a = 1,
# Bo = 0 by default, settling included); it is "unstable" when the stability guard stops it (status
# failed (unstable), with its message), else stable (at rest, stable or timed out at max_tff; a run that
# failed to settle or lost a grain with the guard quiet is counted stable and listed as such).
# Without damping = restitution 1 (gamma = 0; note tau_c, and so dt at a given dt_factor, is then 3 %
# shorter: tau_c = pi sqrt(m0/kn) / sqrt(1 - beta^2)).
# Output: one line per run and a summary, under build/bench/stability/.
set -uo pipefail
cd "$(dirname "$0")/.."
TALUS=${TALUS:-build/study/talus}
N=${N:-200}
MAX_TFF=${MAX_TFF:-5}
ITER=${ITER:-6}
LO=${LO:-0.05}      # assumed stable (checked)
HI=${HI:-1.0}       # assumed unstable (checked)
KNS=${KNS:-"1e10 1e9"}
RESTITUTIONS=${RESTITUTIONS:-"0.45 1"}
EXTRA=${EXTRA:-}    # more --set options, e.g. EXTRA="--set bo=30"
OUT=build/bench/stability
mkdir -p "$OUT"

run_one() {  # kn e dt -> prints "stable|unstable|<other> message"
  local kn=$1 e=$2 dt=$3 f=$OUT/kn$1-e$2-dt$3
  OMP_WAIT_POLICY=passive "$TALUS" simulate --threads 1 --set particles="$N" --set kn="$kn" --set restitution="$e" \
    --set dt_factor="$dt" --set max_tff="$MAX_TFF" $EXTRA --out "$f.h5" >"$f.log" 2>&1
  local status
  status=$(tr '\r' '\n' <"$f.log" | grep -o -m1 -E '(done|failed) \((at_rest|stable|max_time|unstable|lost_particles|settle_failed)\)' || echo "error")
  local msg
  msg=$(grep -m1 -o 'the run failed: .*' "$f.log" | cut -c17- || true)
  rm -f "$f.h5"
  case "$status" in
    "failed (unstable)") echo "unstable $msg" ;;
    done*|"failed (max_time)") echo "stable $status" ;;
    # The guard stayed quiet, but the run failed otherwise: counted as stable for the guard, and listed.
    "failed (settle_failed)"|"failed (lost_particles)") echo "stable(guard quiet) $status $msg" ;;
    *) echo "other $status $msg" ;;
  esac
}

bisect() {  # kn e
  local kn=$1 e=$2 lo=$LO hi=$HI r
  r=$(run_one "$kn" "$e" "$lo"); echo "kn=$kn e=$e dt_factor=$lo: $r" >>"$OUT/runs$TAG.txt"
  [[ $r == stable* ]] || { echo "kn=$kn e=$e: dt_factor $lo is already not stable: $r" >>"$OUT/summary$TAG.txt"; return; }
  r=$(run_one "$kn" "$e" "$hi"); echo "kn=$kn e=$e dt_factor=$hi: $r" >>"$OUT/runs$TAG.txt"
  [[ $r == stable* ]] && { echo "kn=$kn e=$e: dt_factor $hi is still stable" >>"$OUT/summary$TAG.txt"; return; }
  local last_msg="$r"
  for _ in $(seq "$ITER"); do
    local mid
    mid=$(awk -v a="$lo" -v b="$hi" 'BEGIN{ printf "%.4g", sqrt(a*b) }')   # geometric bisection
    r=$(run_one "$kn" "$e" "$mid"); echo "kn=$kn e=$e dt_factor=$mid: $r" >>"$OUT/runs$TAG.txt"
    if [[ $r == stable* ]]; then lo=$mid; else hi=$mid; last_msg="$r"; fi
  done
  echo "kn=$kn e=$e: largest stable dt_factor in [$lo, $hi); just past it: $last_msg" >>"$OUT/summary$TAG.txt"
}

TAG=${TAG:-}
: >"$OUT/runs$TAG.txt"; : >"$OUT/summary$TAG.txt"
JOBS=${JOBS:-2}
for kn in $KNS; do
  for e in $RESTITUTIONS; do
    bisect "$kn" "$e" &
    while [ "$(jobs -rp | wc -l)" -ge "$JOBS" ]; do wait -n; done
  done
done
wait
cat "$OUT/runs$TAG.txt"; echo; cat "$OUT/summary$TAG.txt"
