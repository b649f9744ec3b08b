#!/usr/bin/env bash
# Physics check, Talus against LAMMPS `pair granular`, from the same settled columns (issue 5):
# N grains (default 2000), a = 1, Bo = 0, seeds SEEDS; both codes step the same released column to TIMES
# (in tau_ff) and dump the grains; bench/runout_compare.py measures both dumps the same way.
#   N=2000 SEEDS="1 2" TIMES="2 4 8" bench/runout_compare.sh
set -euo pipefail
cd "$(dirname "$0")/.."
N=${N:-2000}; SEEDS=${SEEDS:-"1 2"}; TIMES=${TIMES:-"2 4 8"}
OUT=build/bench/runout; mkdir -p "$OUT"
cmake --build build --target export_scene front_compare >/dev/null   # bench/CMakeLists.txt
for seed in $SEEDS; do
  pre=$OUT/n$N-s$seed
  build/bench/export_scene --particles "$N" --bo 0 --seed "$seed" --cache .cache/bench --out "$pre"
  steps=$(awk -v times="$TIMES" '/^variable H0/{h=$4} /^variable dt/{dt=$4} /^variable g /{g=$4}
          END{ n=split(times, f, " "); t=sqrt(h/(2*g)); for(i=1;i<=n;i++) printf "%d ", int(f[i]*t/dt+0.5) }' "$pre.vars")
  ( build/bench/front_compare --particles "$N" --seed "$seed" --times "$TIMES" --dump "$pre.talus" >"$pre.talus.txt" 2>&1 ) &
  ( lmp -log none -var data "$pre.data" -var vars "$pre.vars" -var style granular -var balance 0 \
        -var dumping 1 -var dump "$pre.lammps" -var s $steps -in bench/lammps/front.in >"$pre.lammps.txt" 2>&1 ) &
done
wait
python3 bench/runout_compare.py "$OUT" "$N" "$SEEDS"
