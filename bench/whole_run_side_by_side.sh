#!/usr/bin/env bash
# One whole run side by side: Talus and LAMMPS from the released column to rest (docs/performance.md,
# "Current figures" and "At the paper's size").
#
#   bench/whole_run_side_by_side.sh          (part of make bench; make bench WHOLE=0 leaves it out)
#   N=2000 BO=0 STYLE=hooke_history bench/whole_run_side_by_side.sh
#
# 1. Talus: `talus simulate` of the standard column (N mobile grains, the default a ~ 1, Bo = 0, seed 1, one
#    thread): settling, release and the collapse to the stop rule's end, with everything a campaign run does
#    (the analysis samples, the stop rule's checks, checkpoints). Its profile (run file, profile/) gives the
#    wall time from release to the end and the steps it took.
# 2. LAMMPS: the same settled column (the `talus bench` cache, exported by bench/export_scene: the same
#    parameters settle the same grains bit for bit) released, then exactly that many steps, with the law of
#    bench/lammps/setup.in (STYLE=granular, the Talus law, or hooke_history, LAMMPS's faster style).
# 3. Prints both wall times and their ratio. Talus's figure includes its analysis and stop rule; LAMMPS's
#    "Loop time" is the bare stepping, so the ratio is the user's: time to a finished run.
# Long: at N = 10 000 on one quiet core of this machine, settling takes about 2 minutes, the Talus run
# 7.5 minutes and the LAMMPS run 38 minutes with pair granular, the default (the same law as Talus;
# docs/performance.md, 2026-12-24). Outputs in build/bench/ (gitignored).
set -euo pipefail
cd "$(dirname "$0")/.."

N=${N:-10000}
BO=${BO:-0}
STYLE=${STYLE:-granular}
TALUS=${TALUS:-build/study/talus}
PYTHON=${PYTHON:-/usr/bin/python3}
BUILD_DIR=$(dirname "$(dirname "$TALUS")")
OUT=build/bench
CACHE=.cache/bench
RUN=$OUT/whole-run-N$N-bo$BO.h5
mkdir -p "$OUT"
[ -x "$TALUS" ] || { echo "no $TALUS: run make build" >&2; exit 1; }
command -v lmp >/dev/null || { echo "LAMMPS is missing: make bench installs it (bench/lammps_side_by_side.sh)" >&2; exit 1; }
case $STYLE in granular|hooke_history) ;; *) echo "STYLE=$STYLE: use granular or hooke_history" >&2; exit 2;; esac

echo "== Talus: the whole run (talus simulate, N = $N, Bo = $BO, seed 1, one thread)"
echo "   machine: $(nproc) cores, load average $(cut -d' ' -f1-3 /proc/loadavg)"
"$TALUS" simulate --set particles="$N" --set bo="$BO" --set seed=1 -t 1 --out "$RUN" --force | tail -2
read -r T_WALL T_STEPS T_PS T_L0 <<<"$("$PYTHON" - "$RUN" <<'EOF'
import sys, h5py
with h5py.File(sys.argv[1], "r") as f:
    g = f["runs"][list(f["runs"])[0]] if "runs" in f else f
    prof = g["profile"]
    names = [p.decode() if isinstance(p, bytes) else str(p) for p in prof["phase"][()]]
    wall = dict(zip(names, prof["wall_s"][()]))
    ps = dict(zip(names, prof["particle_steps"][()]))
    after = [p for p in names if p not in ("setup", "wait", "settle", "store")]
    steps = int(g["scalars"].attrs["steps"])
    print(sum(wall[p] for p in after), steps, sum(ps.get(p, 0) for p in after), float(g["scalars"].attrs["L0"]))
EOF
)"
echo "   from release to the end: $T_STEPS steps, $T_WALL s (release, collapse, tail, samples, checkpoints)"

echo "== LAMMPS: the same settled column, released, $T_STEPS steps ($STYLE)"
"$TALUS" bench --particles "$N" --steps 1 --threads 1 --bo "$BO" --cache "$CACHE" | sed -n 1,2p
cmake --build "$BUILD_DIR" --target export_scene >/dev/null
"$BUILD_DIR/bench/export_scene" --particles "$N" --bo "$BO" --cache "$CACHE" --out "$OUT/scene"
L0_SCENE=$(sed -n 's/^variable *L0 *equal *\([^ ]*\).*/\1/p' "$OUT/scene.vars" | head -1)
if [ -n "$L0_SCENE" ]; then
  awk -v a="$T_L0" -v b="$L0_SCENE" 'BEGIN{ if ((a-b)^2 > 1e-12*(a*a)) { printf "  WARNING: the run'"'"'s L0 %s differs from the scene'"'"'s %s: not the same column\n", a, b; exit } ; printf "   the same column: L0 = %s m in both\n", a }'
fi
LOG=$OUT/whole-run-lammps-$STYLE.log
lmp -log none -var data "$OUT/scene.data" -var vars "$OUT/scene.vars" -var steps "$T_STEPS" -var style "$STYLE" \
  -var balance 0 -in bench/lammps/scene.in >"$LOG" 2>&1 || { echo "LAMMPS failed: see $LOG" >&2; tail -5 "$LOG" >&2; exit 1; }
L_WALL=$(awk '/^Loop time of/{ print $4 }' "$LOG")

echo
echo "== one whole run, N = $N, Bo = $BO, $T_STEPS steps after release, one core (load average now $(cut -d' ' -f1-3 /proc/loadavg))"
awk -v t="$T_WALL" -v l="$L_WALL" -v n="$N" -v s="$T_STEPS" -v st="$STYLE" 'BEGIN{
  printf "   Talus (whole run)     %9.1f s   %.3g particle-steps/s\n", t, n*s/t;
  printf "   LAMMPS %-14s %9.1f s   %.3g particle-steps/s\n", st, l, n*s/l;
  printf "   LAMMPS / Talus        %9.2fx\n", l/t }'
echo "   logs: $LOG, run file $RUN"
