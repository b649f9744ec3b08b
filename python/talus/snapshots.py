"""Lazy access to a run's snapshots (group /runs/<id>/snapshots, or /snapshots of a one-run file).

Two layouts are read, since the writer is young:
  * one subgroup per snapshot (names sort in time order), each holding 1-D datasets (x, z, vx, ...)
    and the time as attribute `t` (or `time`);
  * stacked 2-D datasets, one row per snapshot, beside a 1-D dataset `t` of the snapshot times.
Nothing is read until a field is asked for; each field is read once and kept. Talus writes the first layout
(docs/store.md, "Snapshots and cracks"): fields id, position (n x 3: x, 0, z) [m], velocity [m/s], omega
[rad/s], radius, z0 [m], fragment, fragment_size, bonds; with the run parameter snapshot_fields also
contact_force (n x 3) [N] and contacts, stress_xx, stress_xz, stress_zz, pressure, shear_stress [Pa]
(compression positive: docs/physics.md, "Grain stress and contact forces"); each dataset's unit is in
Snapshot.units.
"""
from collections.abc import Mapping

import numpy as np


class Snapshot(Mapping):
    """One snapshot: a read-only mapping field name -> numpy array, read on first access."""

    def __init__(self, group, row=None, t=np.nan, tau_ff=np.nan):
        self._group, self._row, self.t = group, row, float(t)
        self.t_tff = self.t / tau_ff if tau_ff > 0 else np.nan  # time in free-fall times
        self._cache = {}

    @property
    def units(self):
        """{field: unit} as the file states it ("1" for a pure number)."""
        out = {}
        for k in self._names():
            u = self._group[k].attrs.get("unit", "")
            out[k] = u.decode().rstrip("\0") if isinstance(u, bytes) else str(u)
        return out

    def _names(self):
        return [k for k in self._group.keys() if k != "t" and not hasattr(self._group[k], "keys")]

    def __getitem__(self, name):
        if name not in self._cache:
            if name not in self._names():
                raise KeyError(f"snapshot has no field {name!r}; fields: {', '.join(self._names())}")
            d = self._group[name]
            self._cache[name] = np.asarray(d[self._row] if self._row is not None else d[()])
        return self._cache[name]

    def __iter__(self):
        return iter(self._names())

    def __len__(self):
        return len(self._names())

    def stress_tensor(self):
        """Each grain's Love-Weber stress as an (n, 3, 3) array [Pa] in the frame of `position` (x, y, z): the
        components xx, xz = zx, zz of the run file, compression positive, and zeros in the y row and column (the
        motion is in the x-z plane). Raises KeyError when the run did not record it (snapshot_fields stress or
        all)."""
        xx, xz, zz = self["stress_xx"], self["stress_xz"], self["stress_zz"]
        out = np.zeros((len(xx), 3, 3))
        out[:, 0, 0], out[:, 0, 2], out[:, 2, 0], out[:, 2, 2] = xx, xz, xz, zz
        return out

    def __repr__(self):
        return f"Snapshot(t={self.t:g} s, fields={self._names()})"


class Snapshots:
    """The sequence of a run's snapshots: len(), .times [s], .times_tff (t / tau_ff), .tau_ff [s],
    [i] -> Snapshot, iteration in time order."""

    def __init__(self, group):
        self._group = group
        self.tau_ff = float(group.attrs.get("tau_ff", np.nan))
        # the snapshots are the numbered subgroups (000000, ...); /snapshots/walls is none
        subgroups = sorted(k for k in group.keys() if k.isdigit() and hasattr(group[k], "keys"))
        if subgroups:
            self._subgroups = subgroups
            self.times = np.array([float(group[k].attrs.get("t", group[k].attrs.get("time", np.nan)))
                                   for k in subgroups])
        else:
            self._subgroups = None
            self.times = np.asarray(group["t"][()], dtype=float) if "t" in group else np.array([])
        self.times_tff = self.times / self.tau_ff if self.tau_ff > 0 else np.full(len(self.times), np.nan)

    def __len__(self):
        return len(self.times)

    def __getitem__(self, i):
        n = len(self)
        if not -n <= i < n:
            raise IndexError(f"snapshot {i} out of range: the run has {n}")
        i %= n
        if self._subgroups is not None:
            return Snapshot(self._group[self._subgroups[i]], None, self.times[i], self.tau_ff)
        return Snapshot(self._group, i, self.times[i], self.tau_ff)

    def __iter__(self):
        return (self[i] for i in range(len(self)))

    def __repr__(self):
        return f"Snapshots({len(self)} snapshots)"
