"""Reading a Talus store or run file (layout: docs/store.md) with h5py, lazily.

    import talus
    df = talus.summary("results/demo.h5")          # pandas DataFrame, one row per run
    with talus.open("results/demo.h5") as st:
        run = st.run(df.run_id[0])
        t, front = run.series["t"], run.series["front"]   # read when asked, then kept

A run's params and scalars (a few dozen numbers) are read when the run is opened; its series, deposit,
grain-size curve and snapshots only when a field is asked for.
"""
import os
from collections.abc import Mapping

import h5py
import numpy as np

from .errors import StoreError
from .snapshots import Snapshots

FINISHED = ("done", "stable")


def _text(v):
    return v.decode() if isinstance(v, bytes) else str(v)


def _value(v):
    if isinstance(v, (str, bytes)):
        return _text(v)
    return v.item() if hasattr(v, "item") else v


class LazyGroup(Mapping):
    """An HDF5 group of 1-D datasets as a read-only mapping name -> numpy array, read on first access."""

    def __init__(self, group, where):
        self._group, self._where, self._cache = group, where, {}

    def __getitem__(self, name):
        if name not in self._cache:
            if self._group is None or name not in self._group:
                have = ", ".join(self) or "none"
                raise KeyError(f"{self._where} has no dataset {name!r} (have: {have})")
            self._cache[name] = np.asarray(self._group[name][()])
        return self._cache[name]

    def __iter__(self):
        return iter(self._group.keys() if self._group is not None else ())

    def __len__(self):
        return len(self._group) if self._group is not None else 0

    def size(self, name):
        """Length of a dataset without reading it (0 if absent)."""
        if self._group is None or name not in self._group:
            return 0
        return int(self._group[name].shape[0]) if self._group[name].shape else 1

    def unit(self, name):
        return _text(self._group[name].attrs.get("unit", "")) if self._group is not None else ""


class Run:
    """One run of a store or run file (/runs/<run_id>/)."""

    def __init__(self, group, run_id):
        a = group.attrs
        self.run_id = run_id
        self.status = _text(a.get("status", ""))
        self.outcome = _text(a.get("outcome", ""))
        self.failure = _text(a.get("failure", ""))
        self.ended_by = _text(a.get("ended_by", ""))           # absent before commit 01df2fe: ""
        self.engine_revision = int(a.get("engine_revision", 1))  # absent before commit 36daeb9: read as 1
        self.wall_s = float(a.get("wall_s", np.nan))
        self.threads = int(a.get("threads", 0))
        self.settle_id = _text(a.get("settle_id", ""))
        self.params = {k: _value(v) for k, v in group["params"].attrs.items()} if "params" in group else {}
        self.scalars = {k: _value(v) for k, v in group["scalars"].attrs.items()} if "scalars" in group else {}
        where = f"run {run_id}"
        self.series = LazyGroup(group.get("series"), where + " /series")
        self.deposit = LazyGroup(group.get("deposit"), where + " /deposit")
        self.grain = LazyGroup(group.get("grain"), where + " /grain")
        self._group = group

    def param(self, name, default=np.nan):
        return self.params.get(name, default)

    def scalar(self, name, default=np.nan):
        return self.scalars.get(name, default)

    @property
    def column(self):
        """What identifies the settled column: runs with the same one start from the same bits.
        settle_id when the file has it, else (N, target a, seed)."""
        return self.settle_id or (self.param("particles"), self.param("a"), self.param("seed"))

    @property
    def finished(self):
        return self.status in FINISHED

    @property
    def has_deposit(self):
        return self.deposit.size("x") > 0

    @property
    def snapshots(self):
        """The run's snapshots (talus.snapshots.Snapshots), or None if the file has none. Looked for in the run's
        group (/runs/<id>/snapshots), then under the root (/snapshots/<id>, or /snapshots itself in a file that
        holds this one run), since the writer is new."""
        root = self._group.file
        g = self._group.get("snapshots")
        if g is None and "snapshots" in root:
            top = root["snapshots"]
            if self.run_id in top:
                g = top[self.run_id]
            elif len(root["runs"]) == 1:
                g = top
        return Snapshots(g) if g is not None else None

    @property
    def label(self):
        return f"Bo={self.param('bo'):g}, a={self.scalar('a'):.2f}"

    def __repr__(self):
        return f"Run({self.run_id}, {self.status}, Bo={self.param('bo'):g}, a={self.param('a'):g}, seed={self.param('seed')})"


class Store:
    """An open store or run file. Use as a context manager, or call close()."""

    def __init__(self, path):
        self.path = str(path)
        if not os.path.exists(self.path):
            raise StoreError(f"{self.path}: no such file; give a store (talus run CAMPAIGN.yaml writes "
                             "results/NAME.h5) or a run file (talus simulate --out RUN.h5)")
        if os.path.isdir(self.path):
            raise StoreError(f"{self.path}: is a directory, not a store; give the .h5 file beside it")
        try:
            self._f = h5py.File(self.path, "r")
        except OSError as e:
            raise StoreError(f"{self.path}: not an HDF5 file ({e.__class__.__name__}: {e}); give a Talus store "
                             "or run file") from None
        if "runs" not in self._f:
            self._f.close()
            raise StoreError(f"{self.path}: HDF5, but no /runs group: not a Talus store or run file "
                             "(docs/store.md); give the file `talus run` or `talus simulate --out` wrote")
        a = self._f.attrs
        self.kind = _text(a.get("kind", "store"))
        self.name = _text(a.get("name", os.path.splitext(os.path.basename(self.path))[0]))
        self._runs = {}

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def close(self):
        if self._f:
            self._f.close()
            self._f = None

    @property
    def file(self):
        """The h5py.File, for anything this module does not cover."""
        return self._f

    @property
    def run_ids(self):
        return sorted(self._f["runs"].keys())

    def run(self, run_id):
        if run_id not in self._runs:
            if run_id not in self._f["runs"]:
                raise StoreError(f"{self.path}: no run {run_id!r}; runs: {', '.join(self.run_ids[:8])}"
                                 f"{' ...' if len(self.run_ids) > 8 else ''}")
            self._runs[run_id] = Run(self._f["runs"][run_id], run_id)
        return self._runs[run_id]

    def runs(self, status=None):
        """Every run, in run-id order; `status` (a string or tuple) keeps only those."""
        keep = (status,) if isinstance(status, str) else status
        return [r for r in (self.run(i) for i in self.run_ids) if keep is None or r.status in keep]

    @property
    def campaign_text(self):
        if "campaign_text" not in self._f:
            return ""
        return _text(self._f["campaign_text"][()])

    def summary(self):
        """The store's /summary as a pandas DataFrame (one row per run, columns as docs/store.md lists);
        for a run file, or a store without /summary, the same columns built from /runs."""
        import pandas as pd

        s = self._f.get("summary")
        if s is not None and len(s.keys()) > 0:
            names = [_text(c) for c in s.attrs["columns"].split(",")] if "columns" in s.attrs else list(s.keys())
            cols = {}
            for c in names:
                if c not in s:
                    continue
                d = s[c]
                cols[c] = d.asstr()[()] if h5py.check_string_dtype(d.dtype) else d[()]
            return pd.DataFrame(cols)
        rows = []
        for r in self.runs():
            row = dict(run_id=r.run_id, status=r.status, bo=r.param("bo"), a_target=r.param("a"),
                       a=r.scalar("a"), particles=r.param("particles"), seed=r.param("seed"))
            for k in ("L0", "H0", "L_inf", "H_inf", "eta", "phi", "eps_inf", "steps"):
                row[k] = r.scalar(k)
            row.update(wall_s=r.wall_s, outcome=r.outcome, ended_by=r.ended_by, settle_id=r.settle_id)
            for k in ("tau_ff", "t_end", "fragments", "largest_fragment", "bonds_made", "bonds_broken", "lost"):
                row[k] = r.scalar(k)
            row.update(threads=r.threads, engine_revision=r.engine_revision,
                       energy_closure=r.scalar("energy_closure"), failure=r.failure)
            rows.append(row)
        return pd.DataFrame(rows)

    def fits(self):
        """The store's /fits: {name: {"formula", "status", "runs", parameter: value, ...}}."""
        out = {}
        for name, g in (self._f.get("fits") or {}).items():
            d = {k: _value(v) for k, v in g.attrs.items()}
            out[name] = d
        return out


def open(path):  # noqa: A001 - the module's verb, as h5py.File / io.open
    """Opens a store or run file; raises talus.StoreError, naming the file and the fix, if it cannot."""
    return Store(path)


def summary(store):
    """talus.summary(path or Store) -> pandas DataFrame, one row per run (docs/store.md, /summary)."""
    if isinstance(store, Store):
        return store.summary()
    with Store(store) as st:
        return st.summary()
