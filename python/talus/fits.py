"""The paper's two laws fitted to a campaign's runs, with their uncertainties (docs/plotting.md, "Fits").

  eta0(a) = k a^n on the Bo = 0 runs, two branches split at a = 3 (paper eq. 8: 2.5 a, 3.6 a^0.7);
  eta/eta0 = alpha + beta Phi^gamma on every collapsed run (paper eq. 10: 0.4, 0.6, 3.2).

Only runs with status `done` (collapsed, at rest) are fitted: a `stable` column never failed and a
`failed` run is not a result.

Two uncertainties are given for every number:
  * `se`: the least-squares standard error, covariance s^2 (J^T J)^-1 with s^2 = residual sum of squares /
    (points - parameters), so the scatter about the law sets it (as analysis/fits.cpp does);
  * `boot`: a bootstrap over settled columns. A column (one seed of one a, run at every Bo) is the unit of
    independence: its runs start from the same bits, and its Bo = 0 run is the eta0 that divides the
    others. Each replicate draws the columns with replacement, recomputes eta0 from the drawn Bo = 0 runs
    (so eta0's error enters eta/eta0) and refits; the spread of the replicates (sample sd, and the
    16-84 % interval) is the uncertainty, and the bands drawn are the replicates' pointwise 16-84 %.
    Replicates that cannot be fitted (too few distinct a or Phi drawn) are dropped and counted.
"""
from dataclasses import dataclass, field

import numpy as np
from scipy import optimize, stats

from . import laws

DEFAULT_BOOT = 400


def _se_from_cov(cov):
    with np.errstate(invalid="ignore"):
        return np.sqrt(np.diag(cov))


@dataclass
class PowerLawFit:
    """eta = k a^n, fitted as ln eta = ln k + n ln a."""
    k: float
    n: float
    k_se: float
    n_se: float
    cov: np.ndarray              # covariance of (ln k, n)
    points: int
    x: np.ndarray = field(repr=False, default=None)
    boot: np.ndarray = field(repr=False, default=None)   # replicates, shape (B, 2): (k, n)
    dropped: int = 0

    def __call__(self, a):
        return self.k * np.asarray(a, dtype=float) ** self.n

    @property
    def k_boot(self):
        """Bootstrap standard deviation of k (NaN without replicates)."""
        return _sd(self.boot[:, 0]) if self.boot is not None else np.nan

    @property
    def n_boot(self):
        """Bootstrap standard deviation of n (NaN without replicates)."""
        return _sd(self.boot[:, 1]) if self.boot is not None else np.nan

    def band(self, a, level=0.68):
        """Pointwise band of eta0(a): the bootstrap replicates' central `level` interval if there are any,
        else the covariance's (Student t, points - 2 degrees of freedom)."""
        a = np.asarray(a, dtype=float)
        if self.boot is not None and len(self.boot) >= 20:
            curves = self.boot[:, :1] * a[None, :] ** self.boot[:, 1:2]
            q = (1 - level) / 2
            return np.quantile(curves, q, axis=0), np.quantile(curves, 1 - q, axis=0)
        X = np.column_stack([np.ones_like(a), np.log(a)])
        var = np.einsum("ij,jk,ik->i", X, self.cov, X)
        t = stats.t.ppf(0.5 + level / 2, max(self.points - 2, 1))
        mid = np.log(self(a))
        return np.exp(mid - t * np.sqrt(var)), np.exp(mid + t * np.sqrt(var))


@dataclass
class FragmentationFit:
    """eta/eta0 = alpha + beta Phi^gamma."""
    alpha: float
    beta: float
    gamma: float
    se: np.ndarray               # (alpha, beta, gamma) least-squares standard errors
    rms: float
    points: int
    boot: np.ndarray = field(repr=False, default=None)   # replicates, shape (B, 3)
    dropped: int = 0

    def __call__(self, phi):
        return self.alpha + self.beta * np.asarray(phi, dtype=float) ** self.gamma

    @property
    def params(self):
        """(alpha, beta, gamma) as an array."""
        return np.array([self.alpha, self.beta, self.gamma])

    @property
    def boot_sd(self):
        """Bootstrap standard deviations of (alpha, beta, gamma) (NaN without replicates)."""
        return np.array([_sd(self.boot[:, i]) for i in range(3)]) if self.boot is not None else np.full(3, np.nan)

    def band(self, phi, level=0.68):
        """Pointwise band (lower, upper) of eta/eta0 at `phi`: the bootstrap replicates' central `level` interval,
        or None with fewer than 20 replicates."""
        phi = np.asarray(phi, dtype=float)
        if self.boot is None or len(self.boot) < 20:
            return None
        curves = self.boot[:, :1] + self.boot[:, 1:2] * phi[None, :] ** self.boot[:, 2:3]
        q = (1 - level) / 2
        return np.quantile(curves, q, axis=0), np.quantile(curves, 1 - q, axis=0)


def _sd(v):
    v = np.asarray(v, dtype=float)
    return float(np.std(v, ddof=1)) if len(v) > 1 else np.nan


def fit_power_law(x, y):
    """ln y = ln k + n ln x by ordinary least squares. Needs 2 distinct x > 0 and y > 0 (errors NaN with 2 points)."""
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    if len(x) < 2 or len(np.unique(x)) < 2 or np.any(x <= 0) or np.any(y <= 0):
        raise ValueError(f"a power law needs two distinct a > 0 and eta > 0 (have {len(x)} point(s), "
                         f"{len(np.unique(x))} distinct a)")
    X = np.column_stack([np.ones_like(x), np.log(x)])
    beta, *_ = np.linalg.lstsq(X, np.log(y), rcond=None)
    dof = len(x) - 2
    rss = float(np.sum((np.log(y) - X @ beta) ** 2))
    cov = (rss / dof if dof > 0 else np.nan) * np.linalg.inv(X.T @ X)
    se = _se_from_cov(cov)
    k = float(np.exp(beta[0]))
    return PowerLawFit(k=k, n=float(beta[1]), k_se=k * float(se[0]), n_se=float(se[1]), cov=cov, points=len(x), x=x)


def fit_fragmentation_law(phi, ratio, starts=(0.5, 1.0, 2.0, 3.2, 6.0)):
    """alpha + beta Phi^gamma by non-linear least squares (from each starting gamma, the best kept).
    Needs three distinct Phi in [0, 1]."""
    phi, ratio = np.asarray(phi, dtype=float), np.asarray(ratio, dtype=float)
    if len(np.unique(phi)) < 3:
        raise ValueError(f"eta/eta0 = alpha + beta Phi^gamma needs three distinct Phi (have {len(np.unique(phi))})")

    def f(p, a, b, g):
        return a + b * p ** g
    best = None
    for g0 in starts:
        try:
            p, cov = optimize.curve_fit(f, phi, ratio, p0=(0.4, 0.6, g0), bounds=([-5, -5, 0.05], [5, 5, 30]),
                                        maxfev=4000)
        except (RuntimeError, ValueError):
            continue
        rss = float(np.sum((ratio - f(phi, *p)) ** 2))
        if best is None or rss < best[2]:
            best = (p, cov, rss)
    if best is None:
        raise ValueError("eta/eta0 = alpha + beta Phi^gamma did not converge from any start")
    p, cov, rss = best
    if len(phi) <= 3:
        cov = np.full((3, 3), np.nan)
    return FragmentationFit(alpha=float(p[0]), beta=float(p[1]), gamma=float(p[2]), se=_se_from_cov(cov),
                            rms=float(np.sqrt(rss / len(phi))), points=len(phi))


# --- the points, from runs --------------------------------------------------------------------------------

def collapsed(runs):
    """The runs that collapsed (status done) and have a finite eta: the runs the fits take, in the C++ /fits
    too (study/store/summary.hpp, fitted(); docs/store.md, "/fits")."""
    return [r for r in runs if r.status == "done" and np.isfinite(r.scalar("eta"))]


def runout_points(runs, split=laws.SPLIT_A):
    """Bo = 0 collapsed runs: (a measured, eta, column) per branch {'low': [...], 'high': [...]} (a point at the
    split is in both, as analysis/fits.cpp)."""
    pts = {"low": [], "high": []}
    for r in collapsed(runs):
        a, eta = r.scalar("a"), r.scalar("eta")
        if r.param("bo") != 0 or not (a > 0 and eta > 0):
            continue
        if a <= split:
            pts["low"].append((a, eta, r.column))
        if a >= split:
            pts["high"].append((a, eta, r.column))
    return pts


def eta0_by_point(runs):
    """eta0 of each (N, target a): the mean eta of its collapsed Bo = 0 runs (as study/store/summary.cpp)."""
    acc = {}
    for r in collapsed(runs):
        if r.param("bo") == 0 and r.scalar("eta") > 0:
            acc.setdefault((r.param("particles"), r.param("a")), []).append(r.scalar("eta"))
    return {k: float(np.mean(v)) for k, v in acc.items()}


def fragmentation_points(runs):
    """(run, Phi, eta/eta0) for every collapsed run whose (N, target a) has a Bo = 0 reference."""
    eta0 = eta0_by_point(runs)
    out = []
    for r in collapsed(runs):
        key = (r.param("particles"), r.param("a"))
        phi = r.scalar("phi")
        if key in eta0 and np.isfinite(phi):
            out.append((r, float(phi), r.scalar("eta") / eta0[key]))
    return out


# --- with the bootstrap over columns ----------------------------------------------------------------------

def _columns(runs):
    cols = {}
    for r in runs:
        cols.setdefault(r.column, []).append(r)
    return list(cols.values())


def _draws(runs, n_boot, seed):
    """Replicates of `runs`: the columns drawn with replacement (a drawn twice brings its runs twice)."""
    cols = _columns(runs)
    rng = np.random.default_rng(seed)
    for _ in range(n_boot):
        pick = rng.integers(0, len(cols), len(cols))
        yield [r for i in pick for r in cols[i]]


def runout_law(runs, n_boot=None, seed=1, split=laws.SPLIT_A):
    """{'low': PowerLawFit or reason (str), 'high': ...} of eta0 = k a^n on the Bo = 0 collapsed runs."""
    n_boot = DEFAULT_BOOT if n_boot is None else n_boot
    out = {}
    base = runout_points(runs, split)
    for branch in ("low", "high"):
        pts = base[branch]
        side = "a <= 3" if branch == "low" else "a >= 3"
        try:
            fit = fit_power_law([p[0] for p in pts], [p[1] for p in pts])
        except ValueError as e:
            out[branch] = f"no fit for {side}: {e}"
            continue
        if fit.x.max() / fit.x.min() < 1.5:
            out[branch] = f"no fit for {side}: the runs span a factor {fit.x.max() / fit.x.min():.3g} in a; need 1.5"
            continue
        reps, dropped = [], 0
        zero = [r for r in collapsed(runs) if r.param("bo") == 0]
        for rep in _draws(zero, n_boot, seed):
            p = runout_points(rep, split)[branch]
            x = np.array([q[0] for q in p])
            if len(x) < 2 or len(np.unique(x)) < 2 or x.max() / x.min() < 1.5:
                dropped += 1
                continue
            f = fit_power_law(x, [q[1] for q in p])
            reps.append((f.k, f.n))
        fit.boot = np.array(reps) if reps else None
        fit.dropped = dropped
        out[branch] = fit
    return out


def fragmentation_law(runs, n_boot=None, seed=1):
    """FragmentationFit of eta/eta0 = alpha + beta Phi^gamma, or the reason (str) it cannot be fitted."""
    n_boot = DEFAULT_BOOT if n_boot is None else n_boot
    pts = fragmentation_points(runs)
    try:
        fit = fit_fragmentation_law([p[1] for p in pts], [p[2] for p in pts])
    except ValueError as e:
        return f"no fit: {e} ({len(pts)} collapsed run(s) with a Bo = 0 reference)"
    reps, dropped = [], 0
    for rep in _draws(collapsed(runs), n_boot, seed):
        p = fragmentation_points(rep)
        try:
            # a replicate starts from the full fit's exponent (and the paper's): it is a small change of the data
            f = fit_fragmentation_law([q[1] for q in p], [q[2] for q in p], starts=(fit.gamma, 3.2))
        except ValueError:
            dropped += 1
            continue
        reps.append(f.params)
    fit.boot = np.array(reps) if reps else None
    fit.dropped = dropped
    return fit


# --- Fig. 5: the two phases of eps(t) ---------------------------------------------------------------------

@dataclass
class PhaseExponents:
    """The exponents of the two phases of eps(t) (Fig. 5 of the paper), from fines_exponents."""
    p1: float        # eps ~ t^p1 before t1
    p2: float        # eps ~ t^p2 after t1, until eps reaches 99 % of eps_inf
    p1_spread: float  # half the range of p1 over the windows t1 in T1_CHOICES
    p2_spread: float
    t1: float
    p1_upper: float = np.nan  # eps ~ t^p before t1, over eps >= UPPER_FLOOR eps_inf only (the last two decades)


T1_CHOICES = (1.5, 2.0, 3.0)
# Phase 1 is not one power law: the first fines come off at a steeper rate than the bulk of them. The paper's
# 2.7 is a line through its figure; the slope over the decades where most fines are made is the number to
# set beside it, the slope from the very first fine the number that says how steep the start is.
UPPER_FLOOR = 0.01


def _slope(t, y):
    keep = (t > 0) & (y > 0)
    if keep.sum() < 3 or len(np.unique(t[keep])) < 3:
        return np.nan
    return float(np.polyfit(np.log(t[keep]), np.log(y[keep]), 1)[0])


def fines_exponents(t_tff, y, t1=laws.FINES_T1_TFF):
    """Exponents of eps/eps_inf = y against t/tau_ff = t_tff: a log-log straight line before t1 (from the first
    fine fragment on; p1_upper: from y = UPPER_FLOOR on) and after it (until y first reaches 0.99). The spread is half the range over t1 in
    T1_CHOICES: the paper's phase boundary "t1 ~ 2 tau_ff" is not sharp, and the samples of one run are not
    independent, so a regression's standard error would say nothing."""
    t_tff, y = np.asarray(t_tff, dtype=float), np.asarray(y, dtype=float)
    full = np.nonzero(y >= 0.99)[0]
    t_full = t_tff[full[0]] if len(full) else t_tff[-1]

    def pair(t1_):
        a = _slope(t_tff[t_tff <= t1_], y[t_tff <= t1_])
        sel = (t_tff >= t1_) & (t_tff <= max(t_full, t1_))
        return a, _slope(t_tff[sel], y[sel])
    p1, p2 = pair(t1)
    alt = np.array([pair(t) for t in T1_CHOICES])
    upper = (t_tff <= t1) & (y >= UPPER_FLOOR)
    p1_upper = _slope(t_tff[upper], y[upper])

    def spread(col):
        v = col[np.isfinite(col)]
        return float((v.max() - v.min()) / 2) if len(v) else np.nan
    return PhaseExponents(p1, p2, spread(alt[:, 0]), spread(alt[:, 1]), t1, p1_upper)
