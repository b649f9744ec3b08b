#!/usr/bin/python3
"""How much the runout depends on the contact tolerance of the main mass (docs/validation.md).

The main mass is the largest cluster of mobile grains in contact (docs/measurements.md: overlap >= 0). At rest, the
thin tail of a granular deposit has neighbours that nearly touch; counting pairs within a gap of g R0 as
in contact (the analysis parameter contact_gap_ratio = g) can only lengthen the main mass. This script
re-measures eta from each run's stored deposit for several g, without rerunning anything:

  /usr/bin/python3 analysis/plots/front_tolerance.py results/validation-granular.h5 [--gaps 0 0.01 0.05 0.1]

Front: x_f = max(x + R) over the main mass, measured from the left wall's inner face (x = 0);
eta = (x_f - L0) / L0, as analysis/front_runout.cpp does. g = 0 must reproduce the stored eta.
"""
import argparse
import os
import sys

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components
from scipy.spatial import cKDTree

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "python"))
import talus  # noqa: E402


def eta_with_gap(x, z, r, L0, R0, gap):
    pts = np.column_stack([x, z])
    pairs = cKDTree(pts).query_pairs(2 * r.max() + gap * R0, output_type="ndarray")
    i, j = pairs[:, 0], pairs[:, 1]
    d = np.hypot(x[i] - x[j], z[i] - z[j])
    keep = d <= r[i] + r[j] + gap * R0
    n = len(x)
    graph = coo_matrix((np.ones(keep.sum()), (i[keep], j[keep])), shape=(n, n))
    _, label = connected_components(graph, directed=False)
    sizes = np.bincount(label)
    main = label == np.argmax(sizes)
    return (np.max(x[main] + r[main]) - L0) / L0, int(main.sum())


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("store")
    ap.add_argument("--gaps", type=float, nargs="+", default=[0.0, 0.01, 0.05, 0.1])
    a = ap.parse_args(argv)
    with talus.open(a.store) as st:
        head = " | ".join(f"eta (g = {g:g})" for g in a.gaps)
        print(f"| N | a | seed | Bo | stored eta | {head} | main mass at g = 0 → {a.gaps[-1]:g} |")
        print("|---|---|---|---|---|" + "---|" * len(a.gaps) + "---|")
        rows(st.runs(), a.gaps)


def rows(runs, gaps):
    for run in runs:
        if run.status == "failed" or not run.has_deposit:
            continue
        dep = run.deposit
        R0 = run.param("radius")
        res = [eta_with_gap(dep["x"], dep["z"], dep["radius"], run.scalar("L0"), R0, g) for g in gaps]
        cells = " | ".join(f"{e:.3f}" for e, _ in res)
        print(f"| {int(run.param('particles'))} | {run.scalar('a'):.2f} | {int(run.param('seed'))} | {run.param('bo'):g} | "
              f"{run.scalar('eta'):.3f} | {cells} | {res[0][1]} → {res[-1][1]} |")


if __name__ == "__main__":
    try:
        main()
    except talus.StoreError as e:
        print(f"front_tolerance: {e}", file=sys.stderr)
        sys.exit(2)
