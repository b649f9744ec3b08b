#!/usr/bin/env bash
# ctest viewers_ase_xyz: `talus export --format xyz` read by ASE (ase.io.read, as OVITO users' scripts do):
# every frame of a tiny collapse that talus simulate wrote, its time, ids, positions, velocities, radii,
# fragment sizes and each grain's bonds broken since release equal the run file's snapshots, in both planes; and
# of a second run that records the contact forces and stress (snapshot_fields all), those columns too.
# Skips (exit 77) where python3-ase is not installed.
set -euo pipefail
talus=$1 dir=$2
here=$(cd "$(dirname "$0")" && pwd)
if ! /usr/bin/python3 -c "import ase.io" 2>/dev/null; then
  echo "SKIP: ASE is not installed for /usr/bin/python3; apt-get install python3-ase (tools/deps.sh --viewers)"
  exit 77
fi
rm -rf "$dir" && mkdir -p "$dir" && cd "$dir"
source "$here/tiny_run.sh"
tiny_run "$talus" run.h5 --set snapshots=4
tiny_run "$talus" fields.h5 --set snapshots=4 --set snapshot_fields=all
/usr/bin/python3 -c "import h5py, sys; f = h5py.File('run.h5', 'r'); r = f['runs'][list(f['runs'])[0]]; sys.exit(0 if r['scalars'].attrs['bonds_broken'] > 0 else 'FAIL: no bond broke')"
"$talus" export run.h5                                      # -> run.xyz, every snapshot
"$talus" export run.h5 --plane xy --out xy.xyz
"$talus" export fields.h5
"$talus" export fields.h5 --plane xy --out fields_xy.xyz
/usr/bin/python3 - <<'PY'
import ase.io
import h5py
import numpy as np

for h5, name, xy in (("run.h5", "run.xyz", False), ("run.h5", "xy.xyz", True), ("fields.h5", "fields.xyz", False),
                     ("fields.h5", "fields_xy.xyz", True)):
    with h5py.File(h5, "r") as f:
        snaps = f["snapshots"]
        frames = ase.io.read(name, index=":")
        assert len(frames) == len(snaps["t"]), (len(frames), len(snaps["t"]))
        for k, at in enumerate(frames):
            g = snaps["%06d" % k]
            pos, vel = g["position"][:], g["velocity"][:]
            if xy:
                pos, vel = pos[:, [0, 2, 1]], vel[:, [0, 2, 1]]
            assert at.info["Time"] == snaps["t"][k], (at.info, snaps["t"][k])
            assert np.array_equal(at.arrays["id"], g["id"][:])
            assert np.array_equal(at.get_positions(), pos), "positions differ in %s frame %d" % (name, k)
            assert np.array_equal(at.arrays["velo"], vel)
            assert np.array_equal(at.arrays["radius"], g["radius"][:])
            assert np.array_equal(at.arrays["fragment_size"], g["fragment_size"][:])
            # each grain's bonds broken since release: its bonds in snapshot 0 less its bonds now
            first = snaps["000000"]
            at_release = dict(zip(first["id"][:], first["bonds"][:]))
            want = np.array([at_release[i] for i in g["id"][:]]) - g["bonds"][:]
            assert np.array_equal(at.arrays["broken"], want), "broken bonds differ in %s frame %d" % (name, k)
            if h5 == "run.h5":
                assert "contact_force" not in at.arrays and "pressure" not in at.arrays
                continue
            force = g["contact_force"][:]
            assert np.array_equal(at.arrays["contact_force"], force[:, [0, 2, 1]] if xy else force)
            assert np.array_equal(at.arrays["contacts"], g["contacts"][:])
            in_plane = ("stress_xx", "stress_xy", "stress_yy") if xy else ("stress_xx", "stress_xz", "stress_zz")
            for column, field in zip(in_plane + ("pressure", "shear_stress"),
                                     ("stress_xx", "stress_xz", "stress_zz", "pressure", "shear_stress")):
                assert np.array_equal(at.arrays[column], g[field][:]), "%s differs in %s frame %d" % (column, name, k)
        print("ASE read %s: %d frames equal the run file's snapshots%s" %
              (name, len(frames), "" if h5 == "run.h5" else ", contact forces and stress included"))
PY
echo "ase_xyz: ok"
