#!/usr/bin/env bash
# Two threads against the machine's own ceiling for two (issue 5), in one command:
#
#   bench/thread_scaling.sh   (or: make bench-threads)   N=10000 STEPS=3000 ROUNDS=3 BO=20 by default
#
# Each round, back to back, with `talus bench` on the same settled column:
#   alone0, alone1  one thread pinned to vCPU 0, then to vCPU 1, the other vCPU idle;
#   copies          two one-thread copies at once, one pinned to each vCPU: their summed rate is the
#                   most two threads could give if they shared nothing (no barrier, no common data),
#                   on this machine at this moment (other tenants' load moves it from run to run);
#   threads2        one run on two threads.
# It prints each round's particle-steps per second and three ratios:
#   threads2 / best alone   the speed-up the issue's bar (1.8x) is set on;
#   copies / best alone     the ceiling: what the cores give two independent runs;
#   threads2 / copies       the part of that ceiling the threads reach;
# and the medians of the first and last over the rounds, and over those where the two vCPUs ran alike.
# Nothing else runs: pause campaigns first (kill -STOP), or the numbers measure them.
set -euo pipefail
cd "$(dirname "$0")/.."
N=${N:-10000}
STEPS=${STEPS:-3000}
ROUNDS=${ROUNDS:-3}
BO=${BO:-20}
TALUS=${TALUS:-build/study/talus}
# libgomp's default policy spins a while before sleeping at a barrier: the figure for a core of its
# own. OMP_WAIT_POLICY=passive sleeps at once, and each barrier then costs a futex wake (~14 us here).
POLICY=${OMP_WAIT_POLICY-}
[ -x "$TALUS" ] || { echo "no $TALUS: run make build" >&2; exit 1; }
[ "$(nproc)" -ge 2 ] || { echo "thread_scaling: needs two vCPUs (this machine has $(nproc))" >&2; exit 1; }
command -v taskset >/dev/null || { echo "thread_scaling: needs taskset (Debian package util-linux)" >&2; exit 1; }
bench=("$TALUS" bench --particles "$N" --steps "$STEPS" --bo "$BO")
rate() { sed -n 's/^ *\([0-9.e+]*\) particle-steps\/s.*/\1/p' "$1"; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"${bench[@]}" --threads 1 >/dev/null  # settles the column into the cache once, untimed
echo "talus bench, N = $N, $STEPS steps, Bo = $BO, OMP_WAIT_POLICY=${POLICY:-(libgomp default)}," \
  "GOMP_SPINCOUNT=${GOMP_SPINCOUNT:-(libgomp default)}; $(nproc) vCPUs"
printf '%-6s %11s %11s %11s %11s   %9s %9s %9s\n' round alone0 alone1 copies threads2 'thr/alone' 'cop/alone' 'thr/cop'
for r in $(seq "$ROUNDS"); do
  taskset -c 0 "${bench[@]}" --threads 1 >"$tmp/a0"
  taskset -c 1 "${bench[@]}" --threads 1 >"$tmp/a1"
  taskset -c 0 "${bench[@]}" --threads 1 >"$tmp/c0" &
  copy0=$!
  taskset -c 1 "${bench[@]}" --threads 1 >"$tmp/c1"
  wait "$copy0"  # its own status: a failed copy must stop the script, not count as 0
  env ${POLICY:+OMP_WAIT_POLICY=$POLICY} "${bench[@]}" --threads 2 >"$tmp/t2"
  for f in a0 a1 c0 c1 t2; do
    [ -n "$(rate "$tmp/$f")" ] || { echo "thread_scaling: no rate in the output of run $f:" >&2; cat "$tmp/$f" >&2; exit 1; }
  done
  awk -v r="$r" -v a0="$(rate "$tmp/a0")" -v a1="$(rate "$tmp/a1")" -v c0="$(rate "$tmp/c0")" \
    -v c1="$(rate "$tmp/c1")" -v t2="$(rate "$tmp/t2")" 'BEGIN {
      a = a0 > a1 ? a0 : a1; c = c0 + c1;
      printf "%-6s %11.4g %11.4g %11.4g %11.4g   %9.2f %9.2f %9.2f\n", r, a0, a1, c, t2, t2 / a, c / a, t2 / c }' |
    tee -a "$tmp/rounds"
done
# The medians: over all rounds, and over the rounds where the vCPUs ran within 7 % of each other alone (a
# chosen filter for "alike": with speeds a ratio r apart the ceiling is 1 + 1/r the faster, under 1.8 past
# r = 1.25, and the alone runs come seconds before the two-thread one, which the VM's speeds outrun).
awk 'function median(v, n,   i, j, t) {
       for (i = 2; i <= n; ++i) for (j = i; j > 1 && v[j - 1] > v[j]; --j) { t = v[j]; v[j] = v[j - 1]; v[j - 1] = t }
       return n % 2 ? v[(n + 1) / 2] : (v[n / 2] + v[n / 2 + 1]) / 2 }
     { ++n; ta[n] = $6; tc[n] = $8
       if (($2 > $3 ? $2 / $3 : $3 / $2) <= 1.07) { ++m; ea[m] = $6; ec[m] = $8 } }
     END {
       printf "median of %d rounds: thr/alone %.2f, thr/cop %.2f\n", n, median(ta, n), median(tc, n)
       if (m) printf "median of the %d rounds with the vCPUs within 7 %%: thr/alone %.2f, thr/cop %.2f\n", m, median(ea, m), median(ec, m)
       else print "no round had the vCPUs within 7 % of each other" }' "$tmp/rounds"
echo "the last two-thread run in full (per-thread phase times; 'wait' is the wait at the split barrier, before the boundary pairs):"
sed 's/^/  /' "$tmp/t2"
