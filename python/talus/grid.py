"""Grouping the runs of a grid: seed means at each (a, Bo), and the Bond number above which columns stand."""
from collections import defaultdict

import numpy as np


def target(run):
    """The grid point of a run: (target a, Bo, N)."""
    return (float(run.param("a")), float(run.param("bo")), int(run.param("particles", 0)))


def seed_stats(runs, value):
    """{(a, Bo, N): (mean, sample sd or NaN, count, [runs])} of value(run) over the runs' seeds, finite values only."""
    groups = defaultdict(list)
    for r in runs:
        v = value(r)
        if np.isfinite(v):
            groups[target(r)].append((v, r))
    out = {}
    for k, items in groups.items():
        v = np.array([x for x, _ in items])
        out[k] = (float(v.mean()), float(v.std(ddof=1)) if len(v) > 1 else np.nan, len(v), [r for _, r in items])
    return out


def standing_threshold(runs):
    """Bo_c(a) as a bracket, for each target a (and N): {(a, N): (lo, hi)}.

    lo = the largest Bo at which a column collapsed (status `done`) below the smallest Bo at which one stood
    (status `stable`), hi = that smallest standing Bo; Bo_c lies in (lo, hi]. hi = inf when no column of
    that a stood (Bo_c above the grid), lo = NaN when every run of that a stood (Bo_c at or below hi).
    When seeds disagree at a Bo (one stands, one collapses), that Bo counts as standing for hi and the
    bracket says so by lo < hi still holding over the other Bo; failed runs are left out."""
    by_a = defaultdict(lambda: {"done": set(), "stable": set()})
    for r in runs:
        if r.status in ("done", "stable"):
            by_a[(float(r.param("a")), int(r.param("particles", 0)))][r.status].add(float(r.param("bo")))
    out = {}
    for k, s in sorted(by_a.items()):
        hi = min(s["stable"]) if s["stable"] else np.inf
        below = [b for b in s["done"] if b < hi]
        lo = max(below) if below else np.nan
        out[k] = (lo, hi)
    return out
