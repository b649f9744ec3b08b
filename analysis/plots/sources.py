"""The runs of several sources as one list: campaign stores or run files (.h5, read by talus.open) and the
CSV summaries that `talus summary STORE --format csv` writes (docs/store.md, "Summary").

A study's numbers come from more than one store: the grid, its extra seeds, the held runs. A summary CSV
kept in git stands for a store that is not on the machine; its rows give every fit, table and grid figure,
but no time series or deposit (those figures need the store). A run that two sources hold (the same run_id)
is taken once, from the first source that names it.

    with sources.Runs(["results/paper.h5", "docs/paper/seeds-summary.csv"]) as src:
        src.runs        # every run, stores' runs first where a run is in both
        src.stores      # the sources that are stores (have series and deposits)
"""
import contextlib
import csv
import os

import numpy as np

import style  # noqa: F401  (python/ on the path)
import talus
from talus import StoreError

# The summary's columns that are the run's parameters (the rest are its scalars). a_target is the grid's a,
# the parameter `a`; `a` is the measured H0/L0, the scalar.
_PARAM_COLUMNS = {"bo": "bo", "a_target": "a", "particles": "particles", "seed": "seed"}
_TEXT_COLUMNS = {"run_id", "status", "outcome", "ended_by", "settle_id", "failure"}
_INT_COLUMNS = {"particles", "seed", "steps", "fragments", "largest_fragment", "bonds_made", "bonds_broken", "lost",
                "threads", "engine_revision"}
# The material a summary does not carry, for eq. 7 and Table 2: the engine's defaults (engine/params.cpp), which
# campaigns/paper.yaml and its seeds keep (the paper's Table 3: R0 = 0.5 m, rho_s = 2500 kg/m^3).
DEFAULT_MATERIAL = {"radius": 0.5, "density": 2500.0, "gravity": 9.81}


class _Empty:
    """The series or deposit of a run known from its summary only: none."""

    def __contains__(self, name):
        return False

    def size(self, name):
        return 0

    def get(self, name, default=None):
        return default


class SummaryRun:
    """One row of a summary CSV, with the reader's Run interface (param, scalar, status, column); no series."""

    def __init__(self, row, where, material=None):
        self.source = where
        self.run_id = row.get("run_id", "")
        self.status = row.get("status", "")
        self.outcome = row.get("outcome", "")
        self.failure = row.get("failure", "")
        self.ended_by = row.get("ended_by", "")
        self.settle_id = row.get("settle_id", "")
        self.params = dict(material or DEFAULT_MATERIAL)
        self.scalars = {}
        for key, text in row.items():
            if key is None or key in _TEXT_COLUMNS:
                continue
            value = _number(text, key in _INT_COLUMNS)
            if key in _PARAM_COLUMNS:
                self.params[_PARAM_COLUMNS[key]] = value
            else:
                self.scalars[key] = value
        self.wall_s = self.scalars.get("wall_s", np.nan)
        self.series = self.deposit = self.grain = _Empty()

    def param(self, name, default=np.nan):
        return self.params.get(name, default)

    def scalar(self, name, default=np.nan):
        return self.scalars.get(name, default)

    @property
    def column(self):
        return self.settle_id or (self.param("particles"), self.param("a"), self.param("seed"))

    @property
    def finished(self):
        return self.status in talus.FINISHED

    has_deposit = False
    snapshots = None

    def __repr__(self):
        return f"SummaryRun({self.run_id}, {self.status}, Bo={self.param('bo'):g}, a={self.param('a'):g}, " \
               f"seed={self.param('seed')})"


def _number(text, integer):
    if text is None or text == "":
        return np.nan
    try:
        return int(text) if integer else float(text)
    except ValueError:
        return float(text)


def read_summary_csv(path, material=None):
    """The runs of a summary CSV. A file that is not one ends with StoreError naming it and the fix."""
    try:
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f))
            header = rows[0].keys() if rows else []
    except OSError as e:
        raise StoreError(f"{path}: cannot read it ({e.strerror}); give a CSV written by "
                         f"talus summary STORE --format csv") from None
    except (UnicodeDecodeError, csv.Error):
        raise StoreError(f"{path}: not a text CSV; give one written by talus summary STORE --format csv") from None
    missing = [c for c in ("run_id", "status", "bo", "a_target", "a", "particles", "seed", "eta", "phi")
               if c not in header]
    if rows and missing:
        raise StoreError(f"{path}: not a Talus summary (no column {', '.join(missing)}); write one with "
                         f"talus summary STORE --format csv")
    return [SummaryRun(r, path, material) for r in rows]


class Runs(contextlib.AbstractContextManager):
    """The runs of several stores and summary CSVs, each run once (first source wins)."""

    def __init__(self, paths, material=None):
        self._stack = contextlib.ExitStack()
        self.runs, self.stores, self.counts = [], [], []
        seen = set()
        try:
            for p in paths:
                if p.lower().endswith(".csv"):
                    got = read_summary_csv(p, material)
                else:
                    st = self._stack.enter_context(talus.open(p))
                    self.stores.append(p)
                    got = st.runs()
                new = [r for r in got if r.run_id not in seen]
                seen.update(r.run_id for r in new)
                self.runs += new
                self.counts.append((p, len(got), len(new)))
        except BaseException:
            self._stack.close()
            raise

    def __exit__(self, *exc):
        self._stack.close()
        return False

    def describe(self):
        """'docs/paper/summary.csv (77 runs)' for each source, with the runs already taken from an earlier one."""
        out = []
        for p, n, new in self.counts:
            dup = f", {n - new} already in an earlier source" if new != n else ""
            out.append(f"{os.path.relpath(p)} ({n} runs{dup})")
        return "; ".join(out)
