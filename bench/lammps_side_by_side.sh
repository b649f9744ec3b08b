#!/usr/bin/env bash
# Talus and LAMMPS side by side on the Talus bench scene (issue 5).
#
#   bench/lammps_side_by_side.sh            (or: make bench)
#   N=10000 STEPS=2000 REPEAT=2 THREADS="1 2" bench/lammps_side_by_side.sh
#   BASELINE=/path/to/an/older/talus bench/lammps_side_by_side.sh   (or: make bench BASELINE=...)
#
# 1. installs Debian's lammps (and openmpi-bin for mpirun) when missing (apt-get as root, else prints
#    the command);
# 2. exports the Talus standard scene (N mobile spheres, a ~ 1, settled by Talus, released: right wall
#    removed) to a LAMMPS data file with bench/export_scene (built by CMake in the same
#    build as $TALUS);
# 3. checks the LAMMPS contact law by restitution runs: an m0 grain on an immobile sphere (must give
#    0.45 within 1 %) and two free m0 grains (closed form of the law 0.311), at four phases of the
#    first contact step;
# 4. times the first STEPS steps after release at Bo = 0 in Talus (`talus bench --bo 0`) and in LAMMPS
#    (`pair_style granular` = the Talus law; `pair_style gran/hooke/history`, which scales damping by
#    the effective mass and so is not the same law, timed anyway), on 1 and 2 threads / MPI ranks,
#    back to back, REPEAT times, keeping each configuration's best; prints particle-steps per second
#    (mobile particles x steps / loop time) and the ratios. With BASELINE, a second Talus binary is timed
#    in the same rounds, on the same cached column, and its ratios are printed beside the first's.
# Outputs go to build/bench/ (gitignored). Nothing here changes Talus.
set -euo pipefail
cd "$(dirname "$0")/.."

N=${N:-10000}
STEPS=${STEPS:-2000}
REPEAT=${REPEAT:-2}
THREADS=${THREADS:-"1 2"}
TALUS=${TALUS:-build/study/talus}
BASELINE=${BASELINE:-}
BUILD_DIR=$(dirname "$(dirname "$TALUS")")   # the build of that binary, which builds bench/export_scene too
OUT=build/bench
CACHE=.cache/bench            # where `talus bench` keeps its settled columns (its default --cache)
# On a machine shared with other jobs, busy-polling MPI ranks lose their core to the other jobs and
# the 2-rank figure collapses; yielding when idle is LAMMPS's better figure there. Override if the
# machine is yours alone (LAMMPS_MPI_OPTS="").
LAMMPS_MPI_OPTS=${LAMMPS_MPI_OPTS---mca mpi_yield_when_idle 1}
# The same holds for Talus's OpenMP threads: libgomp's default spins at barriers, and with both cores
# busy with other jobs the 2-thread run falls 30x below the 1-thread one. A bounded spin
# (GOMP_SPINCOUNT=5000, then sleep) is the counterpart of mpi_yield_when_idle: as fast as the default on
# free cores, no slower than OMP_WAIT_POLICY=passive on shared ones (docs/notes/performance-log.md).
# TALUS_GOMP_SPINCOUNT="" for libgomp's default; TALUS_GOMP_SPINCOUNT= TALUS_OMP_WAIT_POLICY=passive for the
# older setting (libgomp reads OMP_WAIT_POLICY only when GOMP_SPINCOUNT is unset).
TALUS_GOMP_SPINCOUNT=${TALUS_GOMP_SPINCOUNT-5000}
TALUS_OMP_WAIT_POLICY=${TALUS_OMP_WAIT_POLICY-}
mkdir -p "$OUT"

# ---- 1. LAMMPS ----------------------------------------------------------------------------------
need=()
command -v lmp >/dev/null || need+=(lammps)
command -v mpirun >/dev/null || need+=(openmpi-bin)
if ((${#need[@]})); then
  if [ "$(id -u)" = 0 ]; then
    DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends "${need[@]}"
  else
    echo "LAMMPS is missing: run   sudo apt-get install -y --no-install-recommends ${need[*]}" >&2
    exit 1
  fi
fi
MPIRUN=(mpirun --oversubscribe)
[ "$(id -u)" = 0 ] && MPIRUN+=(--allow-run-as-root)
LMP_VERSION=$(lmp -h 2>/dev/null | sed -n 's/^Large-scale Atomic\/Molecular Massively Parallel Simulator - \(.*\)$/\1/p' | head -1)

[ -x "$TALUS" ] || { echo "no $TALUS: run make build" >&2; exit 1; }
[ -z "$BASELINE" ] || [ -x "$BASELINE" ] || { echo "BASELINE=$BASELINE is not an executable" >&2; exit 1; }

# ---- 2. the scene -------------------------------------------------------------------------------
echo "== settling (or loading) the Talus standard column, N = $N"
"$TALUS" bench --particles "$N" --steps 1 --threads 1 --bo 0 --cache "$CACHE" | sed -n 1,2p
cmake --build "$BUILD_DIR" --target export_scene >/dev/null
EXPORTER=$BUILD_DIR/bench/export_scene
"$EXPORTER" --particles "$N" --bo 0 --cache "$CACHE" --out "$OUT/scene"
VARS=$OUT/scene.vars
DATA=$OUT/scene.data

# ---- 3. restitution check -----------------------------------------------------------------------
echo "== restitution check of the LAMMPS setup (approach speed 1 m/s, dt = tau_c/100, 4 phases of the first contact step)"
check_ok=1
for style in granular hooke_history; do
  for frozen in 1 0; do
    es=()
    for phase in 0 0.25 0.5 0.75; do
      e=$(lmp -log none -var vars "$VARS" -var style $style -var frozen $frozen -var phase $phase \
            -in bench/lammps/restitution.in 2>&1 | sed -n 's/^RESTITUTION.* e=\([^ ]*\).*/\1/p')
      es+=("$e")
    done
    read -r lo hi <<<"$(printf '%s\n' "${es[@]}" | sort -g | sed -n '1p;$p' | tr '\n' ' ')"
    if [ $frozen = 1 ]; then what="m0 on an immobile sphere (target 0.45 within 1 %)"; target=0.45
    else what="two free m0 grains (closed form 0.3111)"; target=0.3111; fi
    verdict=$(awk -v lo="$lo" -v hi="$hi" -v t="$target" -v fr=$frozen 'BEGIN{
      d1=(lo-t)/t; d2=(hi-t)/t; if (d1<0) d1=-d1; if (d2<0) d2=-d2; d=(d1>d2)?d1:d2;
      if (fr == 1) printf "%s (worst %.2f %%)", (d<=0.01)?"within 1 %":"OFF by more than 1 %", 100*d;
      else printf "worst %.2f %% from the closed form", 100*d}')
    printf '  %-14s %-52s e = %.4f .. %.4f  %s\n' "$style" "$what" "$lo" "$hi" "$verdict"
    if [ $style = granular ] && [ $frozen = 1 ] && [[ $verdict == OFF* ]]; then check_ok=0; fi
  done
done
echo "  (pair granular's dashpot reads the half-step velocity: first order in dt, docs/physics.md; Talus reads the"
echo "   predicted whole-step velocity. gran/hooke/history damps with the effective mass: m0/2 between free grains.)"
[ $check_ok = 1 ] || echo "  WARNING: pair granular does not give e = 0.45 against a frozen sphere: the setup is wrong" >&2

# ---- 4. timing ----------------------------------------------------------------------------------
talus_rate() {  # threads [binary]
  local env=() bin=${2:-$TALUS}
  if [ "$1" != 1 ]; then
    env=(env)
    [ -n "$TALUS_GOMP_SPINCOUNT" ] && env+=(GOMP_SPINCOUNT="$TALUS_GOMP_SPINCOUNT")
    [ -n "$TALUS_OMP_WAIT_POLICY" ] && env+=(OMP_WAIT_POLICY="$TALUS_OMP_WAIT_POLICY")
  fi
  "${env[@]}" "$bin" bench --particles "$N" --steps "$STEPS" --threads "$1" --bo 0 --cache "$CACHE" |
    sed -n 's/^ *\([0-9.e+]*\) particle-steps\/s.*/\1/p'
}
lammps_rate() {  # style ranks
  local style=$1 np=$2 log=$OUT/lammps-$1-np$2.log cmd=()
  if [ "$np" = 1 ]; then cmd=(lmp); else cmd=("${MPIRUN[@]}" $LAMMPS_MPI_OPTS -np "$np" lmp); fi
  "${cmd[@]}" -log none -var data "$DATA" -var vars "$VARS" -var steps "$STEPS" -var style "$style" \
    -var balance $([ "$np" = 1 ] && echo 0 || echo 1) -in bench/lammps/scene.in >"$log" 2>&1 ||
    { echo "LAMMPS failed: see $log" >&2; tail -5 "$log" >&2; return 1; }
  grep -q "MASSCHECK mobile mass LAMMPS/Talus = 1$" "$log" || echo "  WARNING: LAMMPS masses differ from Talus's: $(grep MASSCHECK "$log")" >&2
  awk -v n="$N" '/^Loop time of/{ printf "%.4g", n*$9/$4 }' "$log"
}
best() { awk -v a="${1:-0}" -v b="${2:-0}" 'BEGIN{ print (a+0 > b+0) ? a : b }'; }

echo "== timing: N = $N mobile (+ floor and left wall), Bo = 0, $STEPS steps right after release, best of $REPEAT"
echo "   machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs), load average $(cut -d' ' -f1-3 /proc/loadavg)"
declare -A R
for rep in $(seq "$REPEAT"); do
  for t in $THREADS; do
    # this round's figures (a failed code reports itself and leaves its figure empty)
    rt=$(talus_rate "$t") || true
    rb=""
    [ -n "$BASELINE" ] && { rb=$(talus_rate "$t" "$BASELINE") || true; }
    rg=$(lammps_rate granular "$t") || true
    rh=$(lammps_rate hooke_history "$t") || true
    R[talus,$t]=$(best "${R[talus,$t]:-}" "$rt")
    R[base,$t]=$(best "${R[base,$t]:-}" "$rb")
    R[granular,$t]=$(best "${R[granular,$t]:-}" "$rg")
    R[hooke,$t]=$(best "${R[hooke,$t]:-}" "$rh")
    printf '   round %d, %s thread(s)/rank(s): Talus %s%s, LAMMPS granular %s, gran/hooke/history %s\n' \
      "$rep" "$t" "$rt" "${BASELINE:+ (baseline $rb)}" "$rg" "$rh"
  done
done

echo
echo "== particle-steps per second (best of $REPEAT; load average now $(cut -d' ' -f1-3 /proc/loadavg))"
printf '%-22s' "threads / ranks"; for t in $THREADS; do printf '%14s' "$t"; done; echo
printf '%-22s' "Talus"; for t in $THREADS; do printf '%14.4g' "${R[talus,$t]}"; done; echo
[ -n "$BASELINE" ] && { printf '%-22s' "Talus baseline"; for t in $THREADS; do printf '%14.4g' "${R[base,$t]}"; done; echo; }
printf '%-22s' "LAMMPS granular"; for t in $THREADS; do printf '%14.4g' "${R[granular,$t]}"; done; echo
printf '%-22s' "LAMMPS gran/hooke/hist"; for t in $THREADS; do printf '%14.4g' "${R[hooke,$t]}"; done; echo
printf '%-22s' "Talus / faster LAMMPS"; for t in $THREADS; do
  awk -v a="${R[talus,$t]}" -v b="${R[granular,$t]}" -v c="${R[hooke,$t]}" 'BEGIN{ m=(b>c)?b:c; printf "%14.2f", a/m }'
done; echo
if [ -n "$BASELINE" ]; then
  printf '%-22s' "baseline / faster LMP"; for t in $THREADS; do
    awk -v a="${R[base,$t]}" -v b="${R[granular,$t]}" -v c="${R[hooke,$t]}" 'BEGIN{ m=(b>c)?b:c; printf "%14.2f", a/m }'
  done; echo
  printf '%-22s' "Talus / baseline"; for t in $THREADS; do
    awk -v a="${R[talus,$t]}" -v b="${R[base,$t]}" 'BEGIN{ printf "%14.3f", (b>0)?a/b:0 }'
  done; echo
  echo "baseline: $BASELINE"
fi
set -- $THREADS
if [ $# -ge 2 ]; then
  awk -v a="${R[talus,$2]}" -v b="${R[talus,$1]}" -v c="${R[granular,$2]}" -v d="${R[granular,$1]}" -v t="$2" \
    'BEGIN{ printf "speed-up on %s: Talus %.2fx, LAMMPS granular %.2fx\n", t, a/b, c/d }'
fi
echo "LAMMPS ${LMP_VERSION:-(version unknown)}; logs in $OUT/lammps-*.log; 2-rank LAMMPS uses 'balance 1.0 shift x 20 1.0' and mpirun ${LAMMPS_MPI_OPTS};"
echo "multi-thread Talus runs with GOMP_SPINCOUNT=${TALUS_GOMP_SPINCOUNT:-(libgomp default)}, OMP_WAIT_POLICY=${TALUS_OMP_WAIT_POLICY:-(libgomp default)}"
