"""Lazy access to a run's snapshots (group /runs/<id>/snapshots, or /snapshots of a one-run file).

Two layouts are read, since the writer is young:
  * one subgroup per snapshot (names sort in time order), each holding 1-D datasets (x, z, vx, ...)
    and the time as attribute `t` (or `time`);
  * stacked 2-D datasets, one row per snapshot, beside a 1-D dataset `t` of the snapshot times.
Nothing is read until a field is asked for; each field is read once and kept.
"""
from collections.abc import Mapping

import numpy as np


class Snapshot(Mapping):
    """One snapshot: a read-only mapping field name -> numpy array, read on first access."""

    def __init__(self, group, row=None, t=np.nan):
        self._group, self._row, self.t = group, row, float(t)
        self._cache = {}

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

    def __repr__(self):
        return f"Snapshot(t={self.t:g} s, fields={self._names()})"


class Snapshots:
    """The sequence of a run's snapshots: len(), .times, [i] -> Snapshot, iteration in time order."""

    def __init__(self, group):
        self._group = group
        subgroups = sorted(k for k in group.keys() if hasattr(group[k], "keys"))
        if subgroups:
            self._subgroups = subgroups
            self.times = np.array([float(group[k].attrs.get("t", group[k].attrs.get("time", np.nan)))
                                   for k in subgroups])
        else:
            self._subgroups = None
            self.times = np.asarray(group["t"][()], dtype=float) if "t" in group else np.array([])

    def __len__(self):
        return len(self.times)

    def __getitem__(self, i):
        n = len(self)
        if not -n <= i < n:
            raise IndexError(f"snapshot {i} out of range: the run has {n}")
        i %= n
        if self._subgroups is not None:
            return Snapshot(self._group[self._subgroups[i]], None, self.times[i])
        return Snapshot(self._group, i, self.times[i])

    def __iter__(self):
        return (self[i] for i in range(len(self)))

    def __repr__(self):
        return f"Snapshots({len(self)} snapshots)"
