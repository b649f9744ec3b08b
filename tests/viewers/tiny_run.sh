# Sourced by the viewer tests: tiny_run TALUS OUT.h5 [extra --set ...] makes a collapse of 60 grains with
# snapshots in a few seconds (the settings of tests/cli/test_resume.cpp).
tiny_run() {
  local talus=$1 out=$2
  shift 2
  "$talus" simulate --threads 1 --out "$out" --set particles=60 --set bo=2 --set dt_factor=0.03 \
    --set settle_rest_velocity=0.01 --set rest_velocity=0.05 --set quiet_tff=1 --set max_tff=30 "$@" >/dev/null
}
