"""Reading a Talus store or run file (layout: docs/store.md) with h5py, lazily.

    import talus
    df = talus.summary("results/demo.h5")          # pandas DataFrame, one row per run
    with talus.open("results/demo.h5") as st:
        run = st.run(df.run_id[0])
        t, front = run.series["t"], run.series["front"]   # read when asked, then kept

A run's params and scalars (a few dozen numbers) are read when the run is opened; its series, deposit,
grain-size curve and snapshots only when a field is asked for. Every file's seal is checked before HDF5
reads it (talus.seal, as `talus` does): a damaged file raises StoreError.

Units: every table says what its numbers are in, as the file does (the datasets' `unit` attributes):
`df.attrs["units"]` of talus.summary, `Store.units`, `run.series.units`, `run.deposit.units`,
`run.scalar_units`, `snapshot.units`; "1" is a pure number, "" a text column.
"""
import os
from collections.abc import Mapping

import h5py
import numpy as np

from .errors import StoreError
from .seal import check_seal
from .snapshots import Snapshots

FINISHED = ("done", "stable")


def _text(v):
    """An HDF5 string attribute as str: fixed-size strings read as bytes (null-padded), variable ones as str."""
    if isinstance(v, np.ndarray) and v.shape == ():
        v = v[()]
    return v.decode().rstrip("\0") if isinstance(v, bytes) else str(v)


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
        """The unit of dataset `name` as the file states it ("1" for a pure number, "" if absent)."""
        if self._group is None or name not in self._group:
            return ""
        return _text(self._group[name].attrs.get("unit", ""))

    @property
    def units(self):
        """{dataset name: unit} for every dataset of the group."""
        return {k: self.unit(k) for k in self}


# Units of /runs/<id>/scalars (attributes carry no unit in the file; docs/store.md lists them).
SCALAR_UNITS = {"L0": "m", "H0": "m", "a": "1", "tau_ff": "s", "L_inf": "m", "H_inf": "m", "eta": "1", "phi": "1",
                "eps_inf": "1", "fragments": "1", "largest_fragment": "1", "bonds_made": "1", "bonds_broken": "1",
                "lost": "1", "t_end": "s", "steps": "1", "settle_steps": "1", "energy_initial": "J",
                "energy_closure": "1"}


class Run:
    """One run of a store or run file (/runs/<run_id>/): attributes status, outcome, failure, ended_by,
    engine_revision, wall_s, threads, settle_id; dicts params and scalars; lazy mappings series, deposit,
    grain; snapshots (from the run file, for a run of a campaign store)."""

    def __init__(self, group, run_id, run_file=None):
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
        self.cracks = LazyGroup(group.get("cracks"), where + " /cracks")
        self._group = group
        self._run_file = run_file  # () -> h5py.File of the run's own run file, or None

    def param(self, name, default=np.nan):
        """The run parameter `name` (as in campaigns and `talus simulate --set`), else `default`."""
        return self.params.get(name, default)

    def scalar(self, name, default=np.nan):
        """The result number `name` of /scalars (units: Run.scalar_units), else `default`."""
        return self.scalars.get(name, default)

    scalar_units = SCALAR_UNITS

    @property
    def column(self):
        """What identifies the settled column: runs with the same one start from the same bits.
        settle_id when the file has it, else (N, target a, seed)."""
        return self.settle_id or (self.param("particles"), self.param("a"), self.param("seed"))

    @property
    def finished(self):
        """True for a run that came to an end (status done or stable)."""
        return self.status in FINISHED

    @property
    def has_deposit(self):
        """True when the run has a final deposit (a failed run has none)."""
        return self.deposit.size("x") > 0

    @property
    def snapshots(self):
        """The run's snapshots (talus.snapshots.Snapshots), or None if it recorded none. A run file holds them at
        its root (/snapshots); a campaign store leaves them in each run's own run file (<store>.d/runs/<id>.h5),
        which is opened (its seal checked) when this is first asked for. A group /runs/<id>/snapshots, or
        /snapshots/<id>, is read too."""
        root = self._group.file
        g = self._group.get("snapshots")
        if g is None and "snapshots" in root:
            top = root["snapshots"]
            if self.run_id in top:
                g = top[self.run_id]
            elif len(root["runs"]) == 1:
                g = top
        if g is None and self._run_file is not None:
            f = self._run_file()
            if f is not None and "snapshots" in f:
                g = f["snapshots"]
        return Snapshots(g) if g is not None else None

    @property
    def label(self):
        """A short legend label: Bond number and measured aspect ratio."""
        return f"Bo={self.param('bo'):g}, a={self.scalar('a'):.2f}"

    def __repr__(self):
        return f"Run({self.run_id}, {self.status}, Bo={self.param('bo'):g}, a={self.param('a'):g}, seed={self.param('seed')})"


class Store:
    """An open store or run file. Use as a context manager, or call close(). The file's seal is checked first
    (check_seal=False skips it, for a file you know is whole: it reads the file once)."""

    def __init__(self, path, check_seal=True):
        self.path = str(path)
        if not os.path.exists(self.path):
            raise StoreError(f"{self.path}: no such file; give a store (talus run CAMPAIGN.yaml writes "
                             "results/NAME.h5) or a run file (talus simulate --out RUN.h5)")
        if os.path.isdir(self.path):
            raise StoreError(f"{self.path}: is a directory, not a store; give the .h5 file beside it")
        self._check = check_seal
        if check_seal:
            _seal(self.path)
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
        self._run_files = {}

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def close(self):
        """Closes the file, and the run files opened for their snapshots."""
        for f in self._run_files.values():
            if f is not None:
                f.close()
        self._run_files = {}
        if self._f:
            self._f.close()
            self._f = None

    def run_file_path(self, run_id):
        """Where a campaign store keeps run `run_id`'s own run file: <store>.d/runs/<run_id>.h5 (docs/store.md);
        for a run file, the file itself."""
        if self.kind != "store":
            return self.path
        stem = self.path[:-3] if self.path.endswith(".h5") else self.path
        return os.path.join(stem + ".d", "runs", run_id + ".h5")

    def _open_run_file(self, run_id):
        if run_id not in self._run_files:
            path = self.run_file_path(run_id)
            f = None
            if self.kind == "store" and os.path.isfile(path):
                if self._check:
                    _seal(path)
                f = h5py.File(path, "r")
            self._run_files[run_id] = f
        return self._run_files[run_id]

    @property
    def file(self):
        """The h5py.File, for anything this module does not cover."""
        return self._f

    @property
    def run_ids(self):
        """The ids of the file's runs (/runs), sorted."""
        return sorted(self._f["runs"].keys())

    def run(self, run_id):
        """The Run `run_id`; raises StoreError, listing some ids, if the file has no such run."""
        if run_id not in self._runs:
            if run_id not in self._f["runs"]:
                raise StoreError(f"{self.path}: no run {run_id!r}; runs: {', '.join(self.run_ids[:8])}"
                                 f"{' ...' if len(self.run_ids) > 8 else ''}")
            self._runs[run_id] = Run(self._f["runs"][run_id], run_id, lambda: self._open_run_file(run_id))
        return self._runs[run_id]

    def runs(self, status=None):
        """Every run, in run-id order; `status` (a string or tuple) keeps only those."""
        keep = (status,) if isinstance(status, str) else status
        return [r for r in (self.run(i) for i in self.run_ids) if keep is None or r.status in keep]

    @property
    def campaign_text(self):
        """The campaign YAML the store was run from ("" for a run file)."""
        if "campaign_text" not in self._f:
            return ""
        return _text(self._f["campaign_text"][()])

    @property
    def units(self):
        """{summary column: unit}, from /summary's `unit` attributes ("1" a pure number, "" text); for a file
        without /summary, the units of the columns summary() builds."""
        s = self._f.get("summary")
        if s is not None and len(s.keys()) > 0:
            return {c: _text(s[c].attrs.get("unit", "")) for c in s}
        text = ("run_id", "status", "outcome", "ended_by", "settle_id", "failure")
        units = {k: "" for k in text}
        units.update({k: SCALAR_UNITS.get(k, "1") for k in self._SUMMARY_NUMBERS})
        units.update(bo="1", a_target="1", particles="1", seed="1", wall_s="s", threads="1", engine_revision="1")
        return units

    _SUMMARY_NUMBERS = ("L0", "H0", "L_inf", "H_inf", "eta", "phi", "eps_inf", "steps", "tau_ff", "t_end", "fragments",
                        "largest_fragment", "bonds_made", "bonds_broken", "lost", "energy_closure")

    def summary(self):
        """The store's /summary as a pandas DataFrame (one row per run, columns as docs/store.md lists, their
        units in df.attrs["units"]); for a run file, or a store without /summary, the same columns built
        from /runs."""
        df = self._summary_frame()
        units = self.units
        df.attrs["units"] = {c: units.get(c, "") for c in df.columns}
        return df

    def _summary_frame(self):
        import pandas as pd

        s = self._f.get("summary")
        if s is not None and len(s.keys()) > 0:
            # `columns` is a fixed-size string (bytes in h5py) in stores Talus writes
            names = _text(s.attrs["columns"]).split(",") if "columns" in s.attrs else list(s.keys())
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


def _seal(path):
    try:
        check_seal(path)
    except OSError as e:
        raise StoreError(f"{path}: cannot read it ({e.strerror}); check its permissions") from None


def open(path, check_seal=True):  # noqa: A001 - the module's verb, as h5py.File / io.open
    """Opens a store or run file; raises talus.StoreError, naming the file and the fix, if it cannot (missing,
    not HDF5, not Talus, or damaged: its seal is checked first unless check_seal=False)."""
    return Store(path, check_seal)


def summary(store):
    """talus.summary(path or Store) -> pandas DataFrame, one row per run (docs/store.md, /summary), with the
    columns' units in df.attrs["units"]."""
    if isinstance(store, Store):
        return store.summary()
    with Store(store) as st:
        return st.summary()
