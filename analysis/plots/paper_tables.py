"""The paper's tables from a store, as markdown and CSV: Table 2 (L0, H0, sigma_max for each a), Table 4
(sigma_T for each Bo, eq. 7), and the fits, Fig. 5's exponents and Bo_c(a) beside the paper's numbers."""
import csv
import io

import numpy as np

import paper_fits
from talus import grid, laws


def _fmt(v, spec):
    if isinstance(v, str):
        return v
    return "–" if v is None or not np.isfinite(v) else format(v, spec)


def _csv_cell(v):
    """Text as is, integers as integers, reals in full (repr), nothing for a number that does not exist."""
    if isinstance(v, str):
        return v
    if v is None or not np.isfinite(v):
        return ""
    if isinstance(v, (int, np.integer)) or float(v).is_integer():
        return str(int(v)) if abs(v) < 2 ** 53 else repr(float(v))
    return repr(float(v))


class Table:
    """Rows of named columns, written as markdown (numbers formatted) and CSV (numbers in full, empty if none)."""

    def __init__(self, title, columns, formats):
        self.title, self.columns, self.formats, self.rows = title, columns, formats, []

    def add(self, *values):
        self.rows.append(values)

    def markdown(self):
        out = [f"**{self.title}**", "", "| " + " | ".join(self.columns) + " |", "|" + "---|" * len(self.columns)]
        for row in self.rows:
            out.append("| " + " | ".join(_fmt(v, f) for v, f in zip(row, self.formats)) + " |")
        return "\n".join(out) + "\n"

    def csv(self):
        buf = io.StringIO()
        w = csv.writer(buf, lineterminator="\n")
        w.writerow(self.columns)
        for row in self.rows:
            w.writerow([_csv_cell(v) for v in row])
        return buf.getvalue()


def _material(runs):
    r = next((r for r in runs if np.isfinite(r.param("radius"))), None)
    if r is None:
        return None
    return r.param("radius"), r.param("density", 2500.0), r.param("gravity", 9.81)


def table2(runs):
    """L0, H0, measured a and sigma_max = 0.8 rho_s g H0 of each target a (mean over its settled columns)."""
    t = Table("Table 2: the settled columns (mean over seeds), beside the paper's",
              ["a (target)", "a (measured)", "columns", "L0 [m]", "H0 [m]", "sigma_max [MPa]",
               "paper L0 [m]", "paper H0 [m]", "paper sigma_max [MPa]"],
              ["g", ".3f", "d", ".1f", ".1f", ".2f", "g", "g", "g"])
    cols = {}
    for r in runs:
        if np.isfinite(r.scalar("H0")):
            cols.setdefault(float(r.param("a")), {})[r.column] = r
    mat = _material(runs)
    for a in sorted(cols):
        rs = list(cols[a].values())
        L0 = np.mean([r.scalar("L0") for r in rs])
        H0 = np.mean([r.scalar("H0") for r in rs])
        am = np.mean([r.scalar("a") for r in rs])
        sig = float(laws.basal_pressure(H0, mat[1], mat[2])) / 1e6 if mat else np.nan
        p = laws.PAPER_TABLE2.get(a)
        t.add(a, am, len(rs), L0, H0, sig, *(p[1], p[0], p[2] / 1e6) if p else (np.nan,) * 3)
    return t


def table4(runs):
    """sigma_T = m0 g Bo / (pi R0^2) (eq. 7) for each Bo of the store, with its runs' R0, rho_s and g."""
    t = Table("Table 4: effective tensile strength, eq. 7, beside the paper's",
              ["Bo", "sigma_T [MPa]", "paper sigma_T [MPa]"], ["g", ".3f", "g"])
    mat = _material(runs)
    for bo in sorted({float(r.param("bo")) for r in runs if np.isfinite(r.param("bo"))}):
        sig = float(laws.tensile_strength(bo, *mat)) / 1e6 if mat else np.nan
        p = laws.PAPER_TABLE4.get(bo)
        t.add(bo, sig, p / 1e6 if p else np.nan)
    return t


def fits_table(runout, fragmentation):
    """Every fitted number of eqs. 8 and 10 with both uncertainties, beside the paper's (Fig. 5's exponents are per
    run, in exponents_table)."""
    t = Table("Fits: value, least-squares standard error, bootstrap sd over settled columns (replicates kept), paper",
              ["law", "parameter", "value", "se", "bootstrap sd", "bootstrap 16-84 %", "replicates", "points", "paper"],
              [""] * 2 + [".4g"] * 3 + ["", "", "d", "g"])

    def interval(boot, i):
        if boot is None or len(boot) < 2:
            return "–"
        lo, hi = np.quantile(boot[:, i], [0.16, 0.84])
        return f"{lo:.4g} – {hi:.4g}"

    for branch, paper, law in (("low", laws.ETA0_LOW, "eta0 = k a^n, a <= 3"), ("high", laws.ETA0_HIGH,
                                                                                   "eta0 = k a^n, a >= 3")):
        f = runout.get(branch)
        if isinstance(f, str) or f is None:
            t.add(law, "–", np.nan, np.nan, np.nan, f or "no fit", "", 0, np.nan)
            continue
        n_rep = f"{0 if f.boot is None else len(f.boot)} (+{f.dropped} dropped)"
        t.add(law, "k", f.k, f.k_se, f.k_boot, interval(f.boot, 0), n_rep, f.points, paper[0])
        t.add(law, "n", f.n, f.n_se, f.n_boot, interval(f.boot, 1), n_rep, f.points, paper[1])
    law = "eta/eta0 = alpha + beta Phi^gamma"
    if isinstance(fragmentation, str):
        t.add(law, "–", np.nan, np.nan, np.nan, fragmentation, "", 0, np.nan)
    else:
        f = fragmentation
        n_rep = f"{0 if f.boot is None else len(f.boot)} (+{f.dropped} dropped)"
        sd = f.boot_sd
        for i, (name, p) in enumerate(zip(("alpha", "beta", "gamma"), laws.FRAGMENTATION)):
            t.add(law, name, f.params[i], f.se[i], sd[i], interval(f.boot, i), n_rep, f.points, p)
    return t


def variants_table(variants):
    """eq. 10 fitted each way the report compares (analysis/plots/paper_fits.py), with the bootstrap over columns."""
    t = Table("eq. 10 each way: value, least-squares se, bootstrap sd over settled columns (16-84 %), points, columns",
              ["fit", "parameter", "value", "se", "bootstrap sd", "bootstrap 16-84 %", "replicates", "points",
               "columns"], ["", "", ".4g", ".4g", ".4g", "", "", "d", "d"])
    for name, v in variants.items():
        f = v.fit
        if isinstance(f, str):
            t.add(name, "–", np.nan, np.nan, np.nan, f, "", 0, v.columns)
            continue
        names = ("alpha", "beta", "gamma1", "delta") if len(f.params) == 4 else ("alpha", "beta", "gamma")
        n_rep = f"{0 if f.boot is None else len(f.boot)} (+{f.dropped} dropped)"
        for i, nm in enumerate(names):
            lo, hi = paper_fits.interval(f.boot, i)
            t.add(name, nm, f.params[i], f.se[i], f.boot_sd[i],
                  f"{lo:.4g} – {hi:.4g}" if np.isfinite(lo) else "–", n_rep, f.points, v.columns)
        t.add(name, "alpha + beta", f.params[0] + f.params[1], np.nan, np.nan, "", n_rep, f.points, v.columns)
    return t


def exponents_table(exponents):
    t = Table("Fig. 5: exponents of each run (spread: half range over t1 in 1.5, 2, 3 tau_ff)",
              ["run_id", "Bo", "seed", "p1", "p1 spread", "p1 (eps >= 1 %)", "p2", "p2 spread"],
              ["", "g", "d", ".3f", ".3f", ".3f", ".3f", ".3f"])
    for r, e in exponents:
        t.add(r.run_id, r.param("bo"), int(r.param("seed", 0)), e.p1, e.p1_spread, e.p1_upper, e.p2, e.p2_spread)
    return t


def standing_table(runs):
    t = Table("Bo_c(a): the Bond number above which columns stand (status stable) lies in (collapsed, stood]",
              ["a (target)", "N", "largest Bo collapsed below", "smallest Bo stood"], ["g", "d", "g", "g"])
    for (a, n), (lo, hi) in grid.standing_threshold(runs).items():
        t.add(a, n, lo, hi if np.isfinite(hi) else "none in the grid")
    return t
