#!/usr/bin/python3
"""The paper's figures and tables from a store alone (Langlois et al. 2015, Figs. 3-9, Tables 2 and 4).

    make paper STORE="results/paper.h5 docs/paper/late-summary.csv ..." [OUT=docs/paper] [FORCE=1]
    /usr/bin/python3 analysis/plots/paper.py SOURCE [SOURCE ...] --out DIR [--force] [--formats png,pdf] [--boot 400]

A SOURCE is a campaign store (talus run writes it) or the CSV of one (talus summary STORE --format csv), in any
number: the study's grid, its extra seeds, its held runs (analysis/plots/sources.py; a run in two is taken once).
Every run of every source counts: in the fits, the tables and the grid figures (Figs. 4, 9, Phi(Bo), Bo_c), which
a set of CSVs alone redraws. The figures of time series and deposits (Figs. 3, 5-8, energy_shares) need a store:
drawn from the stores' runs only, and left out (said so) when no source is a store.

Writes to DIR, each figure as PNG and PDF:
    fig3_front            front against t/tau_ff, log time, a = 16.1 and 0.61, every Bo
    fig4_runout_vs_a      eta against a, every Bo, log-log; Bo = 0 fits with bands, eq. 8, Staron & Hinch 2.5a
    fig5_fines            eps/eps_inf against t/tau_ff at a = 16.1, both phases fitted, beside t^2.7 and t^0.2
    fig6_deposits_height  deposits at a = 2.74 coloured by height at release, Bo = 0, 30, 80
    fig7_deposits_fragments  deposits at a = 2.74 coloured by fragment size, Bo = 10, 30, 50, 80
    fig8_grain_size       F(s) at a = 2.74, every Bo
    fig9_runout_vs_phi    eta/eta0 against Phi, every a: the fit over every a, per branch (a <= 3.2, a >= 8) and
                          with gamma = gamma1 a^delta, with bands, eq. 10; and the common fit's residual against a
    phi_vs_bo             Phi against Bo for each a
    bo_c                  the grid's runs, collapsed or standing, and the bracket of Bo_c(a)
    energy_shares         shares of E_p(0) into broken bonds, dissipation and the deposit's E_p, against Bo
and tables.md (every table) with one CSV per table: table2, table4, fits, fragmentation_fits, fines_exponents, bo_c
(and energy_shares.csv with the figure).
Curves of one run per Bo use the lowest seed; points across seeds are means with sd bars. Whatever a figure
lacks in the store (an a or a Bo not run yet) it says on the figure and in the output; it does not fail.
Fits and their uncertainties: python/talus/fits.py (docs/plotting.md).
"""
import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import style  # noqa: E402  (first: python/ on the path)
import deposits  # noqa: E402
import energy_shares  # noqa: E402
import grain_size  # noqa: E402
import paper_fits  # noqa: E402
import paper_tables  # noqa: E402
import runout  # noqa: E402
import sources  # noqa: E402
import time_series  # noqa: E402
from output import Output, fail, run_main  # noqa: E402

import talus  # noqa: E402

FIG3_A = (16.1, 0.61)
FIG5_A = 16.1
DEPOSIT_A = 2.74
FIG6_BO = (0, 30, 80)
FIG7_BO = (10, 30, 50, 80)


def one_per_bo(runs, a_target):
    """The finished runs of target a (nearest within 5 %), the lowest seed at each Bo; and that a (or None)."""
    a = style.near({float(r.param("a")) for r in runs}, a_target)
    if a is None:
        return [], None
    best = {}
    for r in runs:
        if float(r.param("a")) == a and r.status in talus.FINISHED:
            bo = float(r.param("bo"))
            if bo not in best or r.param("seed") < best[bo].param("seed"):
                best[bo] = r
    return [best[b] for b in sorted(best)], a


def pick_bo(runs, wanted):
    """The runs at the wanted Bo values, and the wanted values that are missing."""
    by_bo = {float(r.param("bo")): r for r in runs if r.has_deposit}
    got = [by_bo[b] for b in map(float, wanted) if b in by_bo]
    return got, [b for b in wanted if float(b) not in by_bo]


def _store_figures(out, runs, said):
    """Figs. 3, 5-8 and the energy shares, from runs with series and deposits. Returns Fig. 5's exponents."""
    groups = []
    for a in FIG3_A:
        sel, got = one_per_bo(runs, a)
        groups.append((rf"$a$ = {got:g}" if got else rf"$a$ = {a:g}: not in the store", sel))
        if not sel:
            said.append(f"fig3: no run at a = {a:g}")
    out.figure("fig3_front", time_series.fig_front(groups))

    sel, got = one_per_bo(runs, FIG5_A)
    fig5, exponents = time_series.fig_fines(sel, rf"$a$ = {got:g}" if got else rf"$a$ = {FIG5_A:g}: not in the store")
    out.figure("fig5_fines", fig5)
    if not exponents:
        said.append(f"fig5: no collapsed brittle run at a = {FIG5_A:g}: no exponents")

    dep, got = one_per_bo(runs, DEPOSIT_A)
    for stem, wanted, colour in (("fig6_deposits_height", FIG6_BO, "height"),
                                 ("fig7_deposits_fragments", FIG7_BO, "fragments")):
        chosen, missing = pick_bo(dep, wanted)
        if chosen:
            out.figure(stem, deposits.deposit_panels(chosen, colour, missing))
        else:
            import matplotlib.pyplot as plt
            fig, ax = plt.subplots(figsize=(8, 2.5))
            style.empty_panel(ax, f"no deposit at a = {DEPOSIT_A:g} for Bo = " + ", ".join(f"{b:g}" for b in wanted)
                              + " in the store")
            out.figure(stem, fig)
        if missing:
            said.append(f"{stem}: not in the store at a = {DEPOSIT_A:g}: Bo = " + ", ".join(f"{b:g}" for b in missing))
    out.figure("fig8_grain_size", grain_size.fig_grain_size(dep, rf"$a$ = {got:g}" if got else
                                                              rf"$a$ = {DEPOSIT_A:g}: not in the store"))
    rows = energy_shares.table(runs)
    out.figure("energy_shares", energy_shares.figure(rows))
    out.text("energy_shares.csv", energy_shares.csv_text(rows))
    return exponents


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("sources", nargs="+", metavar="SOURCE",
                    help="campaign stores (talus run campaigns/paper.yaml writes results/paper.h5) and/or their "
                         "summary CSVs (talus summary STORE --format csv)")
    ap.add_argument("--out", default="docs/paper", help="directory for the figures and tables (default docs/paper)")
    ap.add_argument("--force", action="store_true", help="overwrite files tracked by git")
    ap.add_argument("--formats", default="png,pdf", help="comma-separated: png, pdf, svg (default png,pdf)")
    ap.add_argument("--boot", type=int, default=talus.fits.DEFAULT_BOOT, help="bootstrap replicates (default 400)")
    args = ap.parse_args(argv)
    talus.fits.DEFAULT_BOOT = args.boot
    formats = [f.strip() for f in args.formats.split(",") if f.strip()]
    bad = [f for f in formats if f not in ("png", "pdf", "svg")]
    if bad or not formats:
        fail("paper", f"--formats {args.formats}: use png, pdf and/or svg")

    out = Output(args.out, formats, args.force, prog="paper")
    said = []
    with sources.Runs(args.sources) as src:
        runs = src.runs
        if not any(r.status in talus.FINISHED for r in runs):
            fail("paper", f"{' '.join(args.sources)}: no finished run yet (talus status STORE); nothing to draw", 1)
        stored = [r for r in runs if not isinstance(r, sources.SummaryRun)]
        exponents = []
        if stored:
            exponents = _store_figures(out, stored, said)
        else:
            said.append("figs. 3, 5-8 and energy_shares need a store (time series, deposits): not drawn from "
                        "summaries alone")

        fig4, runout_fit = runout.fig_runout_vs_a(runs)
        out.figure("fig4_runout_vs_a", fig4)
        said += [f"fig4: {v}" for v in runout_fit.values() if isinstance(v, str)]
        variants = paper_fits.variants(runs)
        fig9, frag_fit = runout.fig_runout_vs_phi(runs, variants)
        out.figure("fig9_runout_vs_phi", fig9)
        if isinstance(frag_fit, str):
            said.append(f"fig9: {frag_fit}")
        out.figure("phi_vs_bo", runout.fig_phi_vs_bo(runs))
        fig_c, _ = runout.fig_standing(runs)
        out.figure("bo_c", fig_c)

        tables = [("table2", paper_tables.table2(runs)), ("table4", paper_tables.table4(runs)),
                  ("fits", paper_tables.fits_table(runout_fit, frag_fit)),
                  ("fragmentation_fits", paper_tables.variants_table(variants)),
                  ("bo_c", paper_tables.standing_table(runs))]
        if stored:
            tables.insert(4, ("fines_exponents", paper_tables.exponents_table(exponents)))
        md = [f"# Tables of {src.describe()}\n",
              "Written by `analysis/plots/paper.py " + " ".join(args.sources) + "`; CSV beside each table.\n"]
        for name, t in tables:
            md.append(t.markdown())
            out.text(f"{name}.csv", t.csv())
        out.text("tables.md", "\n".join(md))
        written = out.write()
    for w in written:
        print(os.path.relpath(w))
    for s in said:
        print("paper: " + s)
    return 0


if __name__ == "__main__":
    sys.exit(run_main("paper", main))
