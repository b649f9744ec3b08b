#!/usr/bin/python3
"""Where the collapse's energy goes: per run, the shares of the initial potential energy E_p(0) that end in
broken bonds, in dissipation at contacts (dashpots and Coulomb sliding), and as the deposit's potential energy,
against Bo and a. Read from each run's energy budget (series `potential`, `broken`, `dissipated`, ...;
docs/measurements.md, "Energy budget"), so from stores or run files only: a summary CSV has no series.

    /usr/bin/python3 analysis/plots/energy_shares.py STORE.h5 [STORE.h5 ...] --out DIR [--force] [--formats png,pdf]

Writes energy_shares.{png,pdf} and energy_shares.csv (one row per finished run). The shares are final values
over E_p(0) = the potential energy at release (z = 0 at the floor's top); what is left (kinetic, elastic, intact
bonds) and the budget's closure are in the CSV: each row's six terms sum to `initial` = total(0)/E_p(0) to
within the closure.
"""
import argparse
import csv
import io
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import style  # noqa: E402
import sources  # noqa: E402
from output import Output, fail, run_main  # noqa: E402

import matplotlib.pyplot as plt  # noqa: E402

TERMS = ("broken", "dissipated", "potential")
TITLES = {"broken": "into broken bonds", "dissipated": "dissipated at contacts",
          "potential": "left as the deposit's potential energy"}
COLUMNS = ["run_id", "status", "a_target", "a", "bo", "seed", "Ep0_J", "broken", "dissipated", "potential",
           "kinetic", "elastic", "bond", "sum", "initial", "energy_closure"]
# The engine's defaults (engine/params.hpp), which the study keeps: bond range R_c = 0.25 R0, radii uniform in
# R0 (1 +- 0.15), so the mean grain mass is m0 (1 + 0.15^2).
RC_RATIO = 0.25
POLYDISPERSITY = 0.15


def shares(run):
    """{term: final value / E_p(0)} of a finished run with an energy budget, plus Ep0_J and the closure; or None."""
    s = run.series
    if run.status not in ("done", "stable") or s.size("potential") < 2 or "broken" not in s:
        return None
    ep0 = float(s["potential"][0])
    if not ep0 > 0:
        return None
    out = {"Ep0_J": ep0}
    for k in ("broken", "dissipated", "potential", "kinetic", "elastic", "bond"):
        out[k] = float(s[k][-1]) / ep0 if k in s else np.nan
    out["sum"] = sum(out[k] for k in ("broken", "dissipated", "potential", "kinetic", "elastic", "bond"))
    out["initial"] = run.scalar("energy_initial") / ep0     # total(0)/E_p(0): what the six terms sum to
    out["energy_closure"] = run.scalar("energy_closure")
    return out


def estimated_broken_share(run):
    """From a summary row alone: bonds_broken C R_c / (N m g H0/2), C = Bo m0 g, m = m0 (1 + delta^2); an estimate
    (a bond releases C gap at its break, about C R_c; the grains' mean height is about H0/2)."""
    n, h0 = run.param("particles"), run.scalar("H0")
    return run.scalar("bonds_broken") * run.param("bo") * RC_RATIO * run.param("radius", 0.5) / (
        n * (1 + POLYDISPERSITY ** 2) * h0 / 2)


def table(runs):
    rows = []
    for r in runs:
        sh = shares(r)
        if sh is not None:
            rows.append([r.run_id, r.status, r.param("a"), r.scalar("a"), r.param("bo"), r.param("seed")] +
                        [sh[c] for c in COLUMNS[6:]])
    return sorted(rows, key=lambda row: (row[2], row[4], row[5]))


def csv_text(rows):
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(COLUMNS)
    for row in rows:
        w.writerow([repr(float(v)) if isinstance(v, (float, np.floating)) else v for v in row])
    return buf.getvalue()


def figure(rows, n_summary_only=0):
    """Three panels against Bo (one line per target a, seed means): broken bonds, dissipation, deposit E_p."""
    fig, axes = plt.subplots(1, 3, figsize=(12, 3.9), sharex=True)
    a_values = sorted({row[2] for row in rows})
    styles = style.a_styles(a_values or [1])
    for ax, term in zip(axes, TERMS):
        i = COLUMNS.index(term)
        for a in a_values:
            c, m = styles[a]
            for status, kw in (("done", dict(ls="-", label=rf"$a$ = {a:g}")), ("stable", dict(ls="", mfc="white"))):
                by_bo = {}
                for row in rows:
                    if row[2] == a and row[1] == status:
                        by_bo.setdefault(row[4], []).append(row[i])
                bos = sorted(by_bo)
                if bos:
                    ax.plot(bos, [100 * np.mean(by_bo[b]) for b in bos], marker=m, color=c, ms=4.5, lw=1, **kw)
        ax.set_title(TITLES[term], loc="left")
        ax.set_xlabel(style.BO)
        ax.set_ylabel(r"share of $E_p(0)$ [%]")
        if not rows:
            style.empty_panel(ax, "no run with an energy budget in the sources\n(a summary CSV has no series)")
    if rows:
        axes[0].legend(loc="upper left", fontsize=7)
    notes = [r"final value / $E_p(0)$, the potential energy at release ($z = 0$ at the floor's top); seed means; "
             "lines: collapsed runs, open markers: columns that stood (stable)"]
    if n_summary_only:
        notes.append(f"{n_summary_only} runs known from summaries only (no series) are not drawn")
    fig.text(0.01, 0.01, "\n".join(notes), fontsize=7.5, color="0.2", va="bottom")
    fig.tight_layout(rect=(0, 0.08, 1, 1))
    return fig


def print_shares(runs):
    """The shares for docs/paper.md: measured from the series where a run has them, else estimated (marked)."""
    rows = table(runs)
    if rows:
        for term in TERMS:
            i = COLUMNS.index(term)
            v = [row[i] for row in rows if row[4] > 0 and row[1] == "done"]
            if v:
                print(f"measured, {len(v)} brittle runs with series: {term} {100 * min(v):.1f}–{100 * max(v):.1f} % "
                      f"of E_p(0) (mean {100 * np.mean(v):.1f} %)")
        for row in rows:
            print(f"  a = {row[2]:g}, Bo = {row[4]:g}, seed {row[5]}: " +
                  ", ".join(f"{t} {100 * row[COLUMNS.index(t)]:.1f} %" for t in TERMS) +
                  f"; sum of all six terms {row[COLUMNS.index('sum')]:.4f}")
    else:
        print("measured: none (no source has the runs' series; the study's stores are not on this machine)")
    est = [(r, estimated_broken_share(r)) for r in runs
           if isinstance(r, sources.SummaryRun) and r.status == "done" and r.param("bo") > 0]
    if est:
        v = np.array([e for _, e in est])
        print(f"estimated from the summaries (bonds_broken C R_c / (N m g H0/2)), {len(v)} collapsed brittle runs: "
              f"broken bonds {100 * v.min():.1f}–{100 * v.max():.1f} % of E_p(0), median {100 * np.median(v):.1f} %")
        by_a = {}
        for r, e in est:
            by_a.setdefault(float(r.param("a")), []).append((r.param("bo"), e))
        for a in sorted(by_a):
            print(f"  a = {a:g}: " + ", ".join(f"Bo {b:g} {100 * e:.1f} %" for b, e in sorted(by_a[a])))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("sources", nargs="+", help="stores or run files (summary CSVs are read, but have no series)")
    ap.add_argument("--out", required=True, help="directory for energy_shares.{png,pdf,csv}")
    ap.add_argument("--force", action="store_true", help="overwrite files tracked by git")
    ap.add_argument("--formats", default="png,pdf", help="comma-separated: png, pdf, svg (default png,pdf)")
    args = ap.parse_args(argv)
    formats = [f.strip() for f in args.formats.split(",") if f.strip()]
    if not formats or any(f not in ("png", "pdf", "svg") for f in formats):
        fail("energy_shares", f"--formats {args.formats}: use png, pdf and/or svg")
    out = Output(args.out, formats, args.force, prog="energy_shares")
    with sources.Runs(args.sources) as src:
        rows = table(src.runs)
        n_csv = sum(1 for r in src.runs if isinstance(r, sources.SummaryRun) and r.finished)
        if not rows:
            fail("energy_shares", f"{src.describe()}: no finished run with an energy budget (series); give a store "
                 "written by talus run", 1)
        out.figure("energy_shares", figure(rows, n_csv))
        out.text("energy_shares.csv", csv_text(rows))
        for w in out.write():
            print(os.path.relpath(w))
    return 0


if __name__ == "__main__":
    sys.exit(run_main("energy_shares", main))
