#!/usr/bin/env bash
# How the kernel's cost grows with the column (docs/performance.md, "How the cost grows"):
#
#   bench/scaling.sh            (or: make bench-scaling)
#   NS="1000 10000 100000" THREADS="1 2" BO=0 CACHE=.cache/bench bench/scaling.sh
#
# For each N, `talus bench` on the standard column of N mobile grains (a ~ 1), settled once and cached
# (the first call settles it: its time is printed, and the cost of settling grows about as N^1.25), then
# timed on each thread count. Each figure is one call; the steps are set so that a call times about
# TARGET particle-steps (2e7 by default: ~0.5 s at 4e7 particle-steps/s). It prints, for each N and thread
# count: particle-steps per second, pairs per grain, the step's working set (bytes per grain and in all,
# from the sizes of what the step reads and writes, below) and the cache level it fits in (this machine's
# sizes, from /sys), and the process's peak memory (/usr/bin/time -f %M). The table also goes to
# $OUT/scaling.tsv (OUT=build/bench by default), which analysis/plots/bench_scaling.py plots.
#
# The step's working set, one thread: per particle (mobile grains and the walls' and floor's spheres) its
# packed line (64 B), its force sum (32 B), what the gather reads (mass, radius, 1/m, 1/I, the position at
# the last rebuild, the angle: 56 B); per pair its two slots (8 B) and its spring and bond, read from one
# copy and written to the other (18 B). Several threads add a second copy of the lines (each thread's
# force sums cover its own particles only). Immobile spheres are counted as grains' share: the walls and floor of the standard column
# number about 6 % of its grains at N = 10 000, in proportion to sqrt(N) (its width and height).
set -euo pipefail
cd "$(dirname "$0")/.."
NS=${NS:-"1000 10000 100000 1000000"}
THREADS=${THREADS:-"1 2"}
BO=${BO:-0}
TARGET=${TARGET:-20000000}
TALUS=${TALUS:-build/study/talus}
CACHE=${CACHE:-.cache/bench}
OUT=${OUT:-build/bench}         # where the table and the calls' logs go
PIN=${PIN:-}                   # e.g. PIN=1: one-thread calls pinned to that vCPU (taskset)
[ -x "$TALUS" ] || { echo "no $TALUS: run make build" >&2; exit 1; }
[ -x /usr/bin/time ] || { echo "bench/scaling.sh: needs /usr/bin/time (Debian package time)" >&2; exit 1; }
mkdir -p "$OUT"
TSV=$OUT/scaling.tsv

cache_kib() {  # level: the data cache size of cpu0 at that level, in KiB (0 if unknown)
  local d
  for d in /sys/devices/system/cpu/cpu0/cache/index*; do
    [ "$(cat "$d/level")" = "$1" ] && [ "$(cat "$d/type")" != Instruction ] && { sed 's/K$//' "$d/size"; return; }
  done
  echo 0
}
L1=$(cache_kib 1) L2=$(cache_kib 2) L3=$(cache_kib 3)
echo "== bench/scaling.sh: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs), L1d $L1 KiB, L2 $L2 KiB, L3 $L3 KiB; load $(cut -d' ' -f1-3 /proc/loadavg)"
printf 'N\tthreads\tsteps\tparticle_steps_per_s\tpairs_per_grain\tbytes_per_grain\tworking_set_bytes\tfits_in\tpeak_kib\tsettle_s\n' >"$TSV"

for n in $NS; do
  steps=$(awk -v t="$TARGET" -v n="$n" 'BEGIN{ s = int(t / n); print (s < 20) ? 20 : s }')
  # settle (or load) the column once, outside the timed calls
  settle=$("$TALUS" bench --particles "$n" --steps 1 --threads 1 --bo "$BO" --cache "$CACHE" |
           sed -n 's/^ *settling: \([0-9.]*\) s.*/\1/p')
  [ -n "$settle" ] && echo "   N = $n: settled in $settle s (now cached in $CACHE)"
  for t in $THREADS; do
    cmd=("$TALUS" bench --particles "$n" --steps "$steps" --threads "$t" --bo "$BO" --cache "$CACHE")
    [ -n "$PIN" ] && [ "$t" = 1 ] && cmd=(taskset -c "$PIN" "${cmd[@]}")
    [ "$t" != 1 ] && cmd=(env GOMP_SPINCOUNT="${GOMP_SPINCOUNT:-5000}" "${cmd[@]}")
    log=$OUT/scaling-N$n-t$t.log
    /usr/bin/time -f 'PEAK_KIB %M' "${cmd[@]}" >"$log" 2>&1
    rate=$(sed -n 's/^ *\([0-9.e+]*\) particle-steps\/s.*/\1/p' "$log")
    pairs=$(sed -n 's/.*s), \([0-9.]*\) pairs\/particle.*/\1/p' "$log")
    peak=$(sed -n 's/^PEAK_KIB \([0-9]*\)/\1/p' "$log")
    awk -v n="$n" -v t="$t" -v s="$steps" -v r="$rate" -v pp="$pairs" -v pk="$peak" -v st="${settle:-}" \
        -v l1="$L1" -v l2="$L2" -v l3="$L3" 'BEGIN{
      walls = 0.062 * sqrt(1e4 / n)                 # immobile spheres per grain (see the header)
      per_particle = 152 + ((t > 1) ? 64 : 0)
      b = per_particle * (1 + walls) + 26 * pp
      ws = b * n
      kib = ws / 1024
      fit = (kib <= l1) ? "L1" : (kib <= l2) ? "L2" : (kib <= l3) ? "L3" : "memory"
      printf "%d\t%d\t%d\t%s\t%s\t%.0f\t%.0f\t%s\t%s\t%s\n", n, t, s, r, pp, b, ws, fit, pk, st
    }' >>"$TSV"
  done
done

echo
awk -F'\t' 'NR == 1 { printf "%9s %7s %7s %14s %7s %7s %11s %7s %11s %9s\n", "N", "threads", "steps",
                       "p-steps/s", "pairs", "B/grain", "working set", "fits", "peak MiB", "settle s"; next }
            { printf "%9d %7d %7d %14.4g %7.2f %7.0f %9.1f MiB %7s %11.1f %9s\n", $1, $2, $3, $4, $5, $6,
                     $7 / 1048576, $8, $9 / 1024, ($10 == "") ? "cached" : $10 }' "$TSV"
echo "table: $TSV; plot: /usr/bin/python3 analysis/plots/bench_scaling.py $TSV"
