#!/usr/bin/python3
"""Every number docs/paper.md quotes, recomputed from the study's summaries (and stores, where a number needs
one), printed under the heading of the section that quotes it.

    /usr/bin/python3 analysis/plots/paper_numbers.py docs/paper/summary.csv docs/paper/late-summary.csv \
        [docs/paper/seeds-summary.csv] [results/paper.h5 ...] [--validation docs/validation.md] [--boot 400]

Sources: summary CSVs (`talus summary STORE --format csv`) and stores, in any number; a run in two of them is
counted once (analysis/plots/sources.py). Every run of every source counts towards its column's Bo_c bracket;
only collapsed runs (`done`) are fitted. The N = 2 000 runs at a = 2.74 are read from their table in
docs/validation.md ("Brittle columns: a ≈ 2.74, N = 2000"). The Fig. 5 exponents come from a store's time
series when one is given, else from docs/paper/fines_exponents.csv (which `make paper` wrote from the store).
The energy shares need the runs' series: from a store only (analysis/plots/energy_shares.py); from summaries the
share of the broken bonds is estimated (C R_c a bond, E_p(0) = N m g H0/2) and marked so.
"""
import argparse
import csv
import os
import re
import sys

import numpy as np
from scipy import stats

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import style  # noqa: E402,F401
import energy_shares  # noqa: E402
import paper_fits  # noqa: E402
import sources  # noqa: E402
from output import fail, run_main  # noqa: E402

from talus import fits, grid, laws  # noqa: E402

ROOT = os.path.abspath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
PHI_WINDOW = (0.70, 0.80)    # where the a-dependence of eta/eta0 is read off at one Phi


def head(text):
    print(f"\n## {text}")


def pct(x):
    return f"{100 * x:+.1f} %"


def rng(values, fmt="{:.1f}"):
    v = [x for x in values if np.isfinite(x)]
    return (fmt + "–" + fmt).format(min(v), max(v)) if v else "–"


def validation_runs(path):
    """The N = 2 000 runs at a = 2.74 of docs/validation.md's table, as SummaryRuns (Phi "–": the column stood)."""
    with open(path, encoding="utf-8") as f:
        text = f.read()
    m = re.search(r"^## Brittle columns: a ≈ 2\.74, N = 2000\n(.*?)(?=^## |\Z)", text, re.S | re.M)
    if not m:
        fail("paper_numbers", f"{path}: no section '## Brittle columns: a ≈ 2.74, N = 2000'")
    rows, seen = [], set()
    for line in m.group(1).splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) < 14 or not re.match(r"^\d", cells[0]):
            continue
        bo, a_t, a, n, seed = cells[:5]
        if (bo, seed) in seen:     # a run listed twice (two rest thresholds) is one column state
            continue
        seen.add((bo, seed))
        phi = cells[10]
        rows.append(sources.SummaryRun({
            "run_id": f"validation-N{n}-bo{bo}-s{seed}", "status": "stable" if phi == "–" else "done",
            "bo": bo, "a_target": a_t, "a": a, "particles": n, "seed": seed, "L0": cells[5], "H0": cells[6],
            "eta": cells[7], "phi": "" if phi == "–" else phi}, path))
    return rows


def table2_numbers(runs):
    head("Table 2: the settled columns beside the paper's (Talus / paper - 1)")
    cols = {}
    for r in runs:
        if np.isfinite(r.scalar("H0")):
            cols.setdefault(float(r.param("a")), {})[r.column] = r
    dl, dh, ds = [], [], []
    for a in sorted(cols):
        rs = list(cols[a].values())
        L0 = np.mean([r.scalar("L0") for r in rs])
        H0 = np.mean([r.scalar("H0") for r in rs])
        am = np.mean([r.scalar("a") for r in rs])
        sig = float(laws.basal_pressure(H0, rs[0].param("density", 2500.0), rs[0].param("gravity", 9.81)))
        p = laws.PAPER_TABLE2.get(a)
        line = f"a = {a:g}: measured a {am:.3f} ({pct(am / a - 1)} off target), L0 {L0:.1f} m, H0 {H0:.1f} m, " \
               f"sigma_max {sig / 1e6:.3f} MPa"
        if p:
            H0p, L0p, sp = p
            dl.append(L0 / L0p - 1)
            dh.append(H0 / H0p - 1)
            ds.append(sig / sp - 1)
            line += f"; paper L0 {L0p:g}, H0 {H0p:g}, sigma_max {sp / 1e6:g}: L0 {pct(dl[-1])}, H0 {pct(dh[-1])}, " \
                    f"sigma_max {pct(ds[-1])}"
        print(line)
    print(f"|Talus/paper - 1|: L0 {rng([100 * abs(x) for x in dl])} %, H0 {rng([100 * abs(x) for x in dh])} %, "
          f"sigma_max {rng([100 * abs(x) for x in ds])} %")
    print(f"paper smaller than Talus in {sum(x > 0 for x in dl + dh)} of {len(dl + dh)} of L0 and H0")


def runout_numbers(runs):
    head("Fig. 4 and eq. 8: eta0(a)")
    zero = [r for r in fits.collapsed(runs) if r.param("bo") == 0]
    by_a = {}
    for r in zero:
        by_a.setdefault(float(r.param("a")), []).append(r)
    sh = []
    for a in sorted(by_a):
        rs = by_a[a]
        eta = np.array([r.scalar("eta") for r in rs])
        am = np.mean([r.scalar("a") for r in rs])
        eq8 = float(laws.eta0_paper(am))
        sd = f", seed sd {np.std(eta, ddof=1):.3f} ({100 * np.std(eta, ddof=1) / eta.mean():.0f} %)" if len(eta) > 1 else ""
        print(f"a = {a:g}: eta0 {', '.join(f'{e:.3f}' for e in eta)} (mean {eta.mean():.3f}{sd}); eq. 8 at a = "
              f"{am:.3f}: {eq8:.3f}; eta0/eq. 8 = {eta.mean() / eq8:.3f}; Staron & Hinch 2.5a / eta0 - 1 = "
              f"{pct(laws.staron_hinch(am) / eta.mean() - 1)}")
        if a <= paper_fits.LOW_MAX_A:
            sh.append(float(laws.staron_hinch(am) / eta.mean() - 1))
    print(f"2.5a above Talus's eta0 at a <= 3.2 by {rng([100 * x for x in sh])} %")
    for branch, f in fits.runout_law(runs).items():
        if isinstance(f, str):
            print(f"{branch}: {f}")
            continue
        dof = f.points - 2
        t68 = stats.t.ppf(0.84, dof) if dof > 0 else np.nan
        print(f"{branch} branch ({f.points} runs, {dof} degree(s) of freedom): k = {f.k:.3f} ± {f.k_se:.3f} (se; "
              f"boot {f.k_boot:.3f}), n = {f.n:.3f} ± {f.n_se:.3f} (se; boot {f.n_boot:.3f}); 68 % interval of n "
              f"(Student t, {dof} dof): ± {t68 * f.n_se:.3f}")


def fragmentation_numbers(runs, n_boot):
    head("Fig. 9 and eq. 10: eta/eta0 = alpha + beta Phi^gamma, each way (bootstrap over settled columns)")
    out = paper_fits.variants(runs, n_boot)
    for name, v in out.items():
        f = v.fit
        if isinstance(f, str):
            print(f"{name}: {f}")
            continue
        names = ("alpha", "beta", "gamma1", "delta") if len(f.params) == 4 else ("alpha", "beta", "gamma")
        parts = []
        for i, nm in enumerate(names):
            lo, hi = paper_fits.interval(f.boot, i)
            parts.append(f"{nm} = {f.params[i]:.3f} ± {f.se[i]:.3f} (se), boot sd {f.boot_sd[i]:.3f} "
                         f"[{lo:.3f}, {hi:.3f}]")
        print(f"{name}: {f.points} runs on {v.columns} settled columns; " + "; ".join(parts) +
              f"; alpha + beta = {f.params[0] + f.params[1]:.3f}; rms {f.rms:.4f}; replicates "
              f"{0 if f.boot is None else len(f.boot)} (+{f.dropped} dropped)")
    phi, ratio, _, kept = paper_fits.points(runs)
    common = out["every a (reported)"].fit
    if not isinstance(common, str):
        res = {}
        for p_, y_, r in zip(phi, ratio, kept):
            if r.param("bo") > 0:
                res.setdefault(float(r.param("a")), []).append(y_ - common(p_))
        print("residual eta/eta0 - common fit of the Bo > 0 runs, mean (min, max) by a: " + "; ".join(
            f"a = {a:g}: {np.mean(v):+.3f} ({min(v):+.3f}, {max(v):+.3f})" for a, v in sorted(res.items())))
        by_col = paper_fits.column_residuals(common, runs)
        for a in sorted({k[0] for k in by_col}):
            m = {s: v for (a_, s), v in by_col.items() if a_ == a}
            if len(m) > 1:
                print(f"  a = {a:g}, the column means seed by seed: " + ", ".join(
                    f"seed {s} {v:+.3f}" for s, v in sorted(m.items())) +
                    f" (spread {max(m.values()) - min(m.values()):.3f})")
    sel = (phi >= PHI_WINDOW[0]) & (phi <= PHI_WINDOW[1])
    print(f"eta/eta0 of the runs with Phi in [{PHI_WINDOW[0]:g}, {PHI_WINDOW[1]:g}] "
          f"({sel.sum()} runs): {ratio[sel].min():.3f}–{ratio[sel].max():.3f}; by a:")
    groups = {}
    for i in np.nonzero(sel)[0]:
        r = kept[i]
        groups.setdefault((float(r.param("a")), float(r.param("bo"))), []).append((phi[i], ratio[i]))
    sds = []
    for (a, bo), g in sorted(groups.items()):
        g = np.array(g)
        sd = np.std(g[:, 1], ddof=1) if len(g) > 1 else np.nan
        if np.isfinite(sd):
            sds.append(sd)
        print(f"  a = {a:g}, Bo = {bo:g}: Phi {rng(g[:, 0], '{:.3f}')}, eta/eta0 {rng(g[:, 1], '{:.3f}')}"
              + (f" (seed sd {sd:.3f}, {len(g)} seeds)" if np.isfinite(sd) else ""))
    if sds:
        print(f"seed sd of eta/eta0 in that window: {rng(sds, '{:.3f}')}")
    print("the tall branch seed by seed (eta/eta0, Phi):")
    for a in sorted({float(r.param("a")) for r in kept if r.param("a") >= paper_fits.HIGH_MIN_A}):
        for bo in sorted({float(r.param("bo")) for r in kept if r.param("a") == a and r.param("bo") > 0}):
            got = sorted((int(r.param("seed")), y_, p_) for p_, y_, r in zip(phi, ratio, kept)
                         if r.param("a") == a and r.param("bo") == bo)
            print(f"  a = {a:g}, Bo = {bo:g}: " + "; ".join(f"seed {sd}: {y_:.3f}, {p_:.3f}" for sd, y_, p_ in got))
    return out


def size_numbers(runs, validation):
    head("N = 2 000 against N = 10 000 at a = 2.74 (docs/validation.md's runs and the study's)")
    small = [r for r in validation if r.status == "done"]
    f2 = fits.fragmentation_law(validation)
    big = [r for r in runs if abs(r.param("a") - 2.74) < 1e-9 and r.param("particles") == 10000]
    f10 = fits.fragmentation_law(big)
    for n, f, rs in ((2000, f2, small), (10000, f10, [r for r in big if r.status == "done"])):
        if isinstance(f, str):
            print(f"N = {n}: {f}")
            continue
        print(f"N = {n}, a = 2.74, {f.points} collapsed runs on {len({r.column for r in rs})} columns: "
              f"alpha = {f.alpha:.3f} ± {f.se[0]:.3f}, beta = {f.beta:.3f} ± {f.se[1]:.3f}, gamma = {f.gamma:.2f} "
              f"± {f.se[2]:.2f} (se; boot sd {f.boot_sd[2]:.2f}), rms {f.rms:.3f}")
    if not isinstance(f2, str) and not isinstance(f10, str):
        d = f10.gamma - f2.gamma
        s = np.hypot(f10.se[2], f2.se[2])
        print(f"gamma(10 000) - gamma(2 000) at a = 2.74: {d:.2f} ± {s:.2f} ({d / s:.1f} sigma)")
    print("at a fixed sigma_T/sigma_max = (5/3) Bo R0/H0 (mean over seeds):")
    eta0 = {}
    for r in small + [r for r in big if r.status == "done"]:
        if r.param("bo") == 0:
            eta0.setdefault(int(r.param("particles")), []).append(r.scalar("eta"))
    rows = {}
    for r in validation + big:
        key = (int(r.param("particles")), float(r.param("bo")))
        rows.setdefault(key, []).append(r)
    for (n, bo), rs in sorted(rows.items()):
        if bo == 0:
            continue
        ratio = np.mean([5 / 3 * bo * r.param("radius") / r.scalar("H0") for r in rs])
        done = [r for r in rs if r.status == "done"]
        e0 = np.mean(eta0.get(n, [np.nan]))
        phi = np.mean([r.scalar("phi") for r in done]) if done else np.nan
        er = np.mean([r.scalar("eta") / e0 for r in done]) if done else np.nan
        print(f"  N = {n}, Bo = {bo:g}: sigma_T/sigma_max {ratio:.3f}, collapsed {len(done)} of {len(rs)}, "
              f"Phi {phi:.3f}, eta/eta0 {er:.3f}")


def standing_numbers(runs):
    head("Bo_c(a): every run of every source counts (stood: stable)")
    th = grid.standing_threshold(runs)
    for (a, n), (lo, hi) in th.items():
        rs = [r for r in runs if r.param("a") == a and r.param("particles") == n and np.isfinite(r.scalar("H0"))]
        H0 = np.mean([r.scalar("H0") for r in rs])
        R0 = rs[0].param("radius")
        ratio = [5 / 3 * b * R0 / H0 if np.isfinite(b) else np.nan for b in (lo, hi)]
        seeds = sorted({int(r.param("seed")) for r in rs})
        stood = sorted({float(r.param("bo")) for r in rs if r.status == "stable"})
        print(f"a = {a:g} (N {n}, seeds {', '.join(map(str, seeds))}): Bo_c in ({lo:g}, {hi:g}]; sigma_T/sigma_max "
              f"in ({ratio[0]:.2f}, {ratio[1]:.2f}]; stood at Bo = {', '.join(f'{b:g}' for b in stood) or '–'}")
    head("Phi(Bo): seed means")
    st = grid.seed_stats([r for r in runs if r.status == "done"], lambda r: r.scalar("phi"))
    for bo in (30, 100):
        print(f"Bo = {bo}: " + ", ".join(f"a = {k[0]:g}: {v[0]:.2f}" + (f" ({rng([x.scalar('phi') for x in v[3]], '{:.2f}')})"
                                                                        if v[2] > 1 else "")
                                        for k, v in sorted(st.items()) if k[1] == bo))


def stop_numbers(runs):
    head("When the runs ended (t_end/tau_ff)")
    for label, sel in (("collapsed brittle", lambda r: r.status == "done" and r.param("bo") > 0),
                       ("granular", lambda r: r.status == "done" and r.param("bo") == 0),
                       ("stood", lambda r: r.status == "stable")):
        t = [r.scalar("t_end") / r.scalar("tau_ff") for r in runs if sel(r)]
        print(f"{label}: {len(t)} runs, {rng(t)} tau_ff" +
              (": " + ", ".join(f"{x:.1f}" for x in sorted(t)) if label == "stood" else ""))


def block_numbers(runs, stores_runs):
    head("The largest block at a = 2.74 (seed 1)")
    for r in sorted((r for r in runs if abs(r.param("a") - 2.74) < 1e-9 and r.param("seed") == 1 and
                     r.status == "done" and r.param("bo") >= 30), key=lambda r: r.param("bo")):
        print(f"Bo = {r.param('bo'):g}: largest fragment {int(r.scalar('largest_fragment'))} grains "
              f"({100 * r.scalar('largest_fragment') / r.param('particles'):.0f} % of the column's grains)")
    for r in stores_runs:
        if abs(r.param("a") - 2.74) < 1e-9 and r.has_deposit and r.param("bo") >= 30:
            dep = r.deposit
            disp = np.asarray(dep["displaced"]).astype(bool)
            vol = np.asarray(dep["radius"]) ** 2           # 2-D: a grain's share of the area is R^2
            lab = np.asarray(dep["fragment"])[disp]
            sizes = {}
            for lb, v in zip(lab, vol[disp]):
                sizes[lb] = sizes.get(lb, 0.0) + v
            top = sorted(sizes.values(), reverse=True)
            tot = vol[disp].sum()
            print(f"  store, Bo = {r.param('bo'):g}: largest block {100 * top[0] / tot:.0f} % of the displaced "
                  f"volume, the two largest {100 * sum(top[:2]) / tot:.0f} %")


def fines_numbers(stores_runs, csv_path):
    head("Fig. 5: the exponents of eps(t) at a = 16.1, per Bo")
    rows = []
    if any(abs(r.param("a") - 16.1) < 0.5 and r.series.size("eps") > 0 for r in stores_runs):
        import time_series
        sel = [r for r in stores_runs if abs(r.param("a") - 16.1) < 0.5 and r.status == "done" and r.param("bo") > 0]
        for r, e in time_series.fines_exponents(sel):
            rows.append((r.param("bo"), e.p1, e.p1_upper, e.p2, e.p2_spread))
        print("from the store's series")
    elif os.path.exists(csv_path):
        with open(csv_path) as f:
            for d in csv.DictReader(f):
                rows.append(tuple(float(d[k]) for k in ("Bo", "p1", "p1 (eps >= 1 %)", "p2", "p2 spread")))
        print(f"from {os.path.relpath(csv_path)}")
    for bo, p1, p1u, p2, p2s in sorted(rows):
        print(f"Bo = {bo:g}: p1 {p1:.2f}, p1 (eps >= 1 %) {p1u:.2f}, p2 {p2:.2f} (t1 spread ± {p2s:.2f})")
    if len(rows) > 2:
        bo = np.array([r[0] for r in rows])
        for i, name in ((2, "p1 (eps >= 1 %)"), (3, "p2")):
            v = np.array([r[i] for r in rows])
            rho = stats.spearmanr(bo, v)[0]
            print(f"{name}: {v.min():.2f} at Bo {bo[v.argmin()]:g} to {v.max():.2f} at Bo {bo[v.argmax()]:g}; "
                  f"Spearman rank correlation with Bo {rho:.2f}")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("sources", nargs="+", help="summary CSVs and/or stores (a run in two is counted once)")
    ap.add_argument("--validation", default=os.path.join(ROOT, "docs", "validation.md"),
                    help="the page with the N = 2 000 runs at a = 2.74 (default docs/validation.md)")
    ap.add_argument("--fines", default=os.path.join(ROOT, "docs", "paper", "fines_exponents.csv"),
                    help="Fig. 5's exponents when no store has the a = 16.1 series")
    ap.add_argument("--boot", type=int, default=fits.DEFAULT_BOOT, help="bootstrap replicates (default 400)")
    args = ap.parse_args(argv)
    with sources.Runs(args.sources) as src:
        runs = src.runs
        stores_runs = [r for r in runs if not isinstance(r, sources.SummaryRun)]
        print(f"# The numbers of docs/paper.md\nsources: {src.describe()}; {len(runs)} runs: "
              + ", ".join(f"{sum(r.status == s for r in runs)} {s}" for s in ("done", "stable", "failed")))
        table2_numbers(runs)
        runout_numbers(runs)
        fragmentation_numbers(runs, args.boot)
        size_numbers(runs, validation_runs(args.validation))
        standing_numbers(runs)
        stop_numbers(runs)
        block_numbers(runs, stores_runs)
        fines_numbers(stores_runs, args.fines)
        head("Energy: shares of the initial potential energy E_p(0)")
        energy_shares.print_shares(runs)
    return 0


if __name__ == "__main__":
    sys.exit(run_main("paper_numbers", main))
