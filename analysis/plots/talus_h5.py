"""Reading Talus result files (one run, or a campaign store) with h5py, without Talus.

Layout (written by study/store.cpp): /runs/<run_id>/ with attributes status, outcome, failure,
ended_by (absent before commit 01df2fe), engine_revision (absent before 36daeb9: read as 1);
subgroups params (one scalar attribute per parameter), scalars (one per RunResult scalar),
series (1-D datasets, the TimeSeries fields), deposit (the Deposit fields) and grain (s, F).
"""
from dataclasses import dataclass, field

import h5py
import numpy as np


def _text(v):
    return v.decode() if isinstance(v, bytes) else str(v)


@dataclass
class Run:
    run_id: str
    status: str
    outcome: str
    failure: str
    ended_by: str = ""  # "rest" | "standing" | "standing_on_average" | "" (failed, or a file from before the field)
    engine_revision: int = 1  # the engine revision it ran under (absent before 36daeb9: 1)
    wall_s: float = float("nan")  # wall-clock seconds of the run (store attribute; NaN if absent)
    params: dict = field(default_factory=dict)
    scalars: dict = field(default_factory=dict)
    series: dict = field(default_factory=dict)
    deposit: dict = field(default_factory=dict)
    grain: dict = field(default_factory=dict)

    def param(self, name, default=np.nan):
        return self.params.get(name, default)

    def scalar(self, name, default=np.nan):
        return self.scalars.get(name, default)

    @property
    def label(self):
        return f"Bo={self.param('bo'):g}, a={self.scalar('a'):.2f}"

    @property
    def has_deposit(self):
        return len(self.deposit.get("x", [])) > 0


def _group_dict(g, name):
    if name not in g:
        return {}
    sub = g[name]
    return {k: np.asarray(sub[k][()]) for k in sub.keys()}


def _attr_dict(g, name):
    if name not in g:
        return {}
    return {k: (_text(v) if isinstance(v, (str, bytes)) else v.item() if hasattr(v, "item") else v)
            for k, v in g[name].attrs.items()}


def read_runs(path):
    """All runs of a run file or a store, in the file's (sorted) order."""
    runs = []
    with h5py.File(path, "r") as f:
        if "runs" not in f:
            raise SystemExit(f"{path}: no /runs group; is this a Talus run file or store?")
        for run_id in sorted(f["runs"].keys()):
            g = f["runs"][run_id]
            runs.append(Run(
                run_id=run_id,
                status=_text(g.attrs.get("status", "")),
                outcome=_text(g.attrs.get("outcome", "")),
                failure=_text(g.attrs.get("failure", "")),
                ended_by=_text(g.attrs.get("ended_by", "")),
                engine_revision=int(g.attrs.get("engine_revision", 1)),
                wall_s=float(g.attrs.get("wall_s", np.nan)),
                params=_attr_dict(g, "params"),
                scalars=_attr_dict(g, "scalars"),
                series=_group_dict(g, "series"),
                deposit=_group_dict(g, "deposit"),
                grain=_group_dict(g, "grain"),
            ))
    return runs
