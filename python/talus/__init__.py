"""talus: read a Talus results store or run file, and fit the paper's laws to it.

    import talus                                        # PYTHONPATH=python, or sys.path.insert(0, "python")
    df = talus.summary("results/demo.h5")               # pandas DataFrame, one row per run
    with talus.open("results/demo.h5") as st:
        run = st.run(df.run_id[0])
        t, front = run.series["t"], run.series["front"]  # arrays are read when asked for

Modules: store (reading, lazily; the units of every table), snapshots (a run's /snapshots, also reached from a
campaign store), seal (the checksum every Talus file carries, checked before HDF5 reads it), laws (the paper's
laws and material numbers, the one place the Python side keeps them), fits (the campaign's own fits with
uncertainties), grid (seed means, the Bond number above which columns stand). Layout of the file: docs/store.md.
"""
from . import fits, grid, laws, seal  # noqa: F401
from .errors import StoreError  # noqa: F401
from .laws import eta0_paper, fragmentation_paper  # noqa: F401
from .store import FINISHED, Run, Store, open, summary  # noqa: F401,A004

__all__ = ["open", "summary", "Store", "Run", "StoreError", "FINISHED", "eta0_paper", "fragmentation_paper",
           "fits", "grid", "laws"]
