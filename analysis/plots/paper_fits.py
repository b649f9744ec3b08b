"""The fragmentation law eta/eta0 = alpha + beta Phi^gamma fitted the ways the report compares (docs/paper.md,
"Fig. 9"): over every collapsed run, per branch of a, without the Bo = 0 points, with eq. 8 as eta0, and with a
term in a (gamma = gamma1 a^delta). Each with the bootstrap over settled columns of python/talus/fits.py (a
column, one seed of one a, is drawn whole; eta0 is recomputed from the drawn Bo = 0 runs).

The Bo = 0 runs sit at Phi = 1 and, with their own a's mean as eta0, at eta/eta0 = 1 up to the seed scatter:
they pin alpha + beta to 1. Without them alpha + beta is free. With eq. 8 as eta0 the Bo = 0 runs carry their
own distance from eq. 8 and no column divides itself.
"""
from dataclasses import dataclass, field

import numpy as np
from scipy import optimize

from talus import fits, laws

LOW_MAX_A = 3.2     # target a of the squat branch: 0.43, 0.61, 0.96, 2.74, 3.18
HIGH_MIN_A = 8.0    # the tall one: 8, 16.1 (the grid has nothing between 3.18 and 8)
MIN_BOOT_COLUMNS = 4   # below it a bootstrap over columns has too few distinct draws to say anything; quote se
BRANCHES = {"all": (0.0, np.inf), "a <= 3.2": (0.0, LOW_MAX_A), "a >= 8": (HIGH_MIN_A, np.inf)}


def points(runs, eta0="own", with_bo0=True, a_range=(0.0, np.inf)):
    """(Phi, eta/eta0, measured a, run) of the collapsed runs in a_range (target a), as arrays and a list.
    eta0 "own": the mean Bo = 0 eta of the same (N, target a) (python/talus/fits.py); "eq8": eq. 8 at the
    run's measured a."""
    if eta0 == "own":
        pts = fits.fragmentation_points(runs)
    else:
        pts = [(r, float(r.scalar("phi")), r.scalar("eta") / float(laws.eta0_paper(r.scalar("a"))))
               for r in fits.collapsed(runs) if np.isfinite(r.scalar("phi"))]
    lo, hi = a_range
    pts = [p for p in pts if lo <= p[0].param("a") <= hi and (with_bo0 or p[0].param("bo") != 0)]
    phi = np.array([p[1] for p in pts])
    ratio = np.array([p[2] for p in pts])
    a = np.array([p[0].scalar("a") for p in pts])
    return phi, ratio, a, [p[0] for p in pts]


@dataclass
class Variant:
    """One fit of the law: its name, what it takes, the fit (or why none), its columns."""
    name: str
    eta0: str
    with_bo0: bool
    a_range: tuple
    fit: object = None                      # fits.FragmentationFit or GammaOfAFit, or a reason (str)
    columns: int = 0
    kept: list = field(default_factory=list, repr=False)


@dataclass
class GammaOfAFit:
    """eta/eta0 = alpha + beta Phi^(gamma1 a^delta), a the measured aspect ratio (gamma1: gamma at a = 1)."""
    params: np.ndarray        # alpha, beta, gamma1, delta
    se: np.ndarray
    rms: float
    points: int
    boot: np.ndarray = field(repr=False, default=None)
    dropped: int = 0

    def __call__(self, phi, a):
        al, be, g1, d = self.params
        return al + be * np.asarray(phi, dtype=float) ** (g1 * np.asarray(a, dtype=float) ** d)

    @property
    def boot_sd(self):
        return np.std(self.boot, axis=0, ddof=1) if self.boot is not None and len(self.boot) > 1 else \
            np.full(4, np.nan)


def _gamma_of_a(phi, ratio, a, start=(0.4, 0.6, 2.0, 0.0)):
    if len(np.unique(phi)) < 4 or len(np.unique(np.round(a, 6))) < 2:
        raise ValueError("gamma(a) needs four distinct Phi and two distinct a")

    def f(x, al, be, g1, d):
        return al + be * x[0] ** (g1 * x[1] ** d)
    p, cov = optimize.curve_fit(f, (phi, a), ratio, p0=start, bounds=([-5, -5, 0.05, -3], [5, 5, 30, 3]),
                                maxfev=8000)
    rss = float(np.sum((ratio - f((phi, a), *p)) ** 2))
    se = np.sqrt(np.diag(cov)) if len(phi) > 4 else np.full(4, np.nan)
    return GammaOfAFit(params=p, se=se, rms=float(np.sqrt(rss / len(phi))), points=len(phi))


def _fit(kind, phi, ratio, a, start=None):
    if kind == "gamma(a)":
        return _gamma_of_a(phi, ratio, a, *(() if start is None else (start,)))
    starts = (0.5, 1.0, 2.0, 3.2, 6.0) if start is None else (start, 3.2)
    return fits.fit_fragmentation_law(phi, ratio, starts=starts)


def fit_variant(runs, v, kind="law", n_boot=None, seed=1):
    """Fills v.fit (with its bootstrap over settled columns) and v.columns."""
    n_boot = fits.DEFAULT_BOOT if n_boot is None else n_boot
    phi, ratio, a, kept = points(runs, v.eta0, v.with_bo0, v.a_range)
    v.kept = kept
    v.columns = len({r.column for r in kept})
    try:
        f = _fit(kind, phi, ratio, a)
    except (ValueError, RuntimeError) as e:
        v.fit = f"no fit: {e} ({len(phi)} points)"
        return v
    lo, hi = v.a_range
    pool = [r for r in fits.collapsed(runs) if lo <= r.param("a") <= hi]
    reps, dropped = [], 0
    start = f.params if kind == "gamma(a)" else f.gamma
    for rep in fits._draws(pool, n_boot, seed):
        p, y, aa, _ = points(rep, v.eta0, v.with_bo0, v.a_range)
        try:
            reps.append(_fit(kind, p, y, aa, start).params)
        except (ValueError, RuntimeError):
            dropped += 1
    f.boot = np.array(reps) if reps else None
    f.dropped = dropped
    v.fit = f
    return v


def variants(runs, n_boot=None):
    """Every fit the report quotes, by name; the first is the one it reports."""
    out = {}
    for name, eta0, bo0, rng, kind in (
            ("every a (reported)", "own", True, BRANCHES["all"], "law"),
            ("a <= 3.2", "own", True, BRANCHES["a <= 3.2"], "law"),
            ("a >= 8", "own", True, BRANCHES["a >= 8"], "law"),
            ("gamma = gamma1 a^delta", "own", True, BRANCHES["all"], "gamma(a)"),
            ("without the Bo = 0 points", "own", False, BRANCHES["all"], "law"),
            ("eq. 8 as eta0", "eq8", True, BRANCHES["all"], "law"),
            ("eq. 8 as eta0, without Bo = 0", "eq8", False, BRANCHES["all"], "law")):
        out[name] = fit_variant(runs, Variant(name, eta0, bo0, rng), kind, n_boot)
    return out


def column_residuals(fit, runs):
    """{(target a, seed): mean of eta/eta0 - fit(Phi) over the column's collapsed Bo > 0 runs}. The spread of these
    means between the seeds of one a is the column-to-column scatter that a difference between a's must beat."""
    phi, ratio, _, kept = points(runs)
    res = {}
    for p_, y_, r in zip(phi, ratio, kept):
        if r.param("bo") > 0:
            res.setdefault((float(r.param("a")), int(r.param("seed"))), []).append(y_ - fit(p_))
    return {k: float(np.mean(v)) for k, v in sorted(res.items())}


def interval(boot, i, q=(0.16, 0.84)):
    if boot is None or len(boot) < 2:
        return (np.nan, np.nan)
    return tuple(np.quantile(boot[:, i], q))
