#!/usr/bin/env bash
# ctest viewers_ase_xyz: `talus export --format xyz` read by ASE (ase.io.read, as OVITO users' scripts do):
# every frame of a tiny collapse that talus simulate wrote, its time, ids, positions, velocities, radii,
# fragment sizes and each grain's bonds broken since release equal the run file's snapshots, in both planes. Skips (exit 77) where
# python3-ase is not installed.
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
/usr/bin/python3 -c "import h5py, sys; f = h5py.File('run.h5', 'r'); r = f['runs'][list(f['runs'])[0]]; sys.exit(0 if r['scalars'].attrs['bonds_broken'] > 0 else 'FAIL: no bond broke')"
"$talus" export run.h5                                      # -> run.xyz, every snapshot
"$talus" export run.h5 --plane xy --out xy.xyz
/usr/bin/python3 - <<'PY'
import ase.io
import h5py
import numpy as np

with h5py.File("run.h5", "r") as f:
    snaps = f["snapshots"]
    for name, xy in (("run.xyz", False), ("xy.xyz", True)):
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
        print("ASE read %s: %d frames equal the run file's snapshots" % (name, len(frames)))
PY
echo "ase_xyz: ok"
