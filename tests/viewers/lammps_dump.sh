#!/usr/bin/env bash
# ctest viewers_lammps_dump: `talus export --format lammps` read by LAMMPS itself. A tiny collapse with
# snapshots (talus simulate), exported in the x-z plane (3-D LAMMPS, y = 0) and the x-y plane (a 2-D
# LAMMPS model, `dimension 2`); LAMMPS's read_dump takes the first and the last frame of each, write_dump
# writes them back at %.17g, and every id, position and velocity must equal the run file's snapshot bit for
# bit. The run records the contact forces and stress (snapshot_fields all): a second read_dump takes the dump's
# contact_fx/fy/fz columns as LAMMPS's per-atom forces and its pressure column as the charge q (read_dump's
# `label`), and they too must equal the run file's contact_force and pressure. Skips (exit 77) where LAMMPS
# (Debian's lammps, /usr/bin/lmp) is not installed.
set -euo pipefail
talus=$1 dir=$2
here=$(cd "$(dirname "$0")" && pwd)
if ! command -v lmp >/dev/null; then
  echo "SKIP: lmp is not installed; apt-get install lammps (tools/deps.sh --viewers installs it)"
  exit 77
fi
rm -rf "$dir" && mkdir -p "$dir" && cd "$dir"
source "$here/tiny_run.sh"
tiny_run "$talus" run.h5 --set snapshots=4 --set snapshot_fields=all
"$talus" export run.h5 --format lammps                       # -> run.dump, every snapshot
"$talus" export run.h5 --format lammps --plane xy --out xy.dump
last=$(/usr/bin/python3 -c "import h5py; print(int(h5py.File('run.h5', 'r')['snapshots/step'][-1]))")
for step in 0 "$last"; do
  cat >"xz_$step.in" <<LMP
units si
atom_style atomic
boundary f f f
region box block 0 1 0 1 0 1
create_box 1 box
mass 1 1.0
read_dump run.dump $step x y z vx vy vz box yes add keep
write_dump all custom xz_$step.back id x y z vx vy vz modify sort id format float %.17g
LMP
  cat >"fields_$step.in" <<LMP
units si
atom_style charge
boundary f f f
region box block 0 1 0 1 0 1
create_box 1 box
mass 1 1.0
read_dump run.dump $step x y z box yes add keep
read_dump run.dump $step q fx fy fz label fx contact_fx label fy contact_fy label fz contact_fz label q pressure
write_dump all custom fields_$step.back id fx fy fz q modify sort id format float %.17g
LMP
  cat >"xy_$step.in" <<LMP
units si
dimension 2
atom_style atomic
boundary f f p
region box block 0 1 0 1 -0.5 0.5
create_box 1 box
mass 1 1.0
read_dump xy.dump $step x y vx vy box yes add keep
write_dump all custom xy_$step.back id x y z vx vy vz modify sort id format float %.17g
LMP
  for plane in xz xy fields; do
    lmp -in "${plane}_$step.in" -log none -screen "${plane}_$step.log" </dev/null ||
      { cat "${plane}_$step.log"; echo "FAIL: LAMMPS could not read the $plane dump at step $step"; exit 1; }
  done
done
/usr/bin/python3 - "$last" <<'PY'
import sys
import h5py
import numpy as np

last = int(sys.argv[1])
with h5py.File("run.h5", "r") as f:
    snaps = f["snapshots"]
    steps = list(snaps["step"][:])
    for step in (0, last):
        g = snaps["%06d" % steps.index(step)]
        ids, pos, vel = g["id"][:], g["position"][:], g["velocity"][:]
        for plane in ("xz", "xy"):
            back = np.loadtxt("%s_%d.back" % (plane, step), skiprows=9, ndmin=2)
            assert back.shape[0] == len(ids), (plane, step, back.shape, len(ids))
            assert np.array_equal(back[:, 0], ids + 1), "ids differ (LAMMPS id = Talus id + 1)"
            if plane == "xz":
                want_p, want_v = pos, vel
            else:  # (x, z, 0)
                want_p = np.stack([pos[:, 0], pos[:, 2], np.zeros(len(ids))], axis=1)
                want_v = np.stack([vel[:, 0], vel[:, 2], np.zeros(len(ids))], axis=1)
            assert np.array_equal(back[:, 1:4], want_p), "%s positions differ at step %d" % (plane, step)
            assert np.array_equal(back[:, 4:7], want_v), "%s velocities differ at step %d" % (plane, step)
            print("LAMMPS read %s step %d: %d grains, positions and velocities equal the run file's" %
                  (plane, step, len(ids)))
        back = np.loadtxt("fields_%d.back" % step, skiprows=9, ndmin=2)
        assert np.array_equal(back[:, 1:4], g["contact_force"][:]), "contact forces differ at step %d" % step
        assert np.array_equal(back[:, 4], g["pressure"][:]), "pressures differ at step %d" % step
        assert np.any(back[:, 3] != 0) and np.any(back[:, 4] != 0), "no force or pressure at step %d" % step
        print("LAMMPS read step %d's contact forces and pressures: equal to the run file's" % step)
PY
echo "lammps_dump: ok"
