#!/usr/bin/python3
"""The speed-accuracy chart of a convergence store (campaigns/convergence.yaml, issue 5).

One lever moves at a time around a reference setting. For each lever and each Bo, every setting is a
point: x = its cost (particle-steps per run, settling included, which does not depend on the machine;
the table also gives wall-clock seconds), y = its error in eta (top row) or Phi (bottom row): the mean over
seeds of (setting - reference of the same seed and Bo), paired because a seed fixes the grains' radii and,
for levers that do not touch the settling (sample_dt_tff), the whole motion; seeds without a reference run
fall back to the difference of the means. Bars are the scatter of those differences; the band is the
reference's seed scatter (sample standard deviation of its eta or Phi over seeds). A cheaper setting whose
mean error stays inside the band is a free speed-up. Failed runs (stopped by the stability guard) are listed at the top of their panel.
Each run records the engine revision it was released under (docs/store.md); a run ended by the standing rule
on average counts as revision 3 whatever its label (that rule came with it). A setting whose runs include a
later revision than the reference's is drawn as an open marker, and the table's "rev" column lists them.

The bottom panel is the Pareto view: each setting's error in eta (filled) and in Phi (open), each in units of
the reference's seed scatter at its Bo, against its cost relative to the reference; the shaded strip (<= 1) is
inside the scatter, and the cheapest settings inside it at every Bo are ringed and named in bold.

  /usr/bin/python3 analysis/plots/speed_accuracy.py results/convergence.h5 --out docs/figures [--force]
  /usr/bin/python3 analysis/plots/speed_accuracy.py results/convergence.h5 --table   # markdown table

The reference is the campaign's defaults (its text is in the store), else the most common value of a lever.
"""
import argparse
import os
import sys
from collections import Counter, defaultdict

import numpy as np
import yaml

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import style  # noqa: E402  (first: python/ on the path)
from label_placement import place_labels  # noqa: E402
from output import Output, fail, run_main  # noqa: E402

import talus  # noqa: E402

LEVERS = ["dt_factor", "kn", "particles", "skin", "sample_dt_tff"]
BO_COLOURS = {0.0: style.OKABE_ITO[0], 30.0: style.OKABE_ITO[1]}   # style.py: colour-blind safe


def reference_of(runs, text):
    """The campaign's defaults (its text is in the store); a lever it does not set: the most common value."""
    ref = {k: Counter(r.param(k) for r in runs).most_common(1)[0][0] for k in LEVERS}
    defaults = (yaml.safe_load(text) or {}).get("defaults", {}) if text else {}
    for k in LEVERS:
        if k in defaults:
            ref[k] = float(defaults[k])
    return ref


def lever_of(run, ref):
    """The levers a run moves away from the reference, as a name ('reference' if none)."""
    moved = [k for k in LEVERS if run.param(k) != ref[k]]
    return "+".join(moved) if moved else "reference"


def setting_label(run, lever):
    if lever == "reference":
        return "reference"
    return ", ".join(f"{k} {run.param(k):g}" for k in lever.split("+"))


def cost(run):
    return run.param("particles") * (run.scalar("settle_steps", 0) + run.scalar("steps", 0))


def sample_sd(v):
    return float(np.std(v, ddof=1)) if len(v) > 1 else np.nan


def collect(runs, campaign_text):
    """{(lever, setting label, bo): dict of arrays and counts} and the reference values."""
    ref = reference_of(runs, campaign_text)
    groups = defaultdict(lambda: {"eta": [], "phi": [], "seed": [], "cost": [], "wall": [], "failed": [],
                                  "value": None, "revisions": set()})
    for r in runs:
        lever = lever_of(r, ref)
        g = groups[(lever, setting_label(r, lever), r.param("bo"))]
        g["value"] = [r.param(k) for k in lever.split("+")] if lever != "reference" else None
        if r.status in ("done", "stable") and np.isfinite(r.scalar("eta")):
            g["eta"].append(r.scalar("eta"))
            g["phi"].append(r.scalar("phi"))
            g["seed"].append(r.param("seed"))
            g["cost"].append(cost(r))
            g["wall"].append(r.wall_s)
            # a run resumed under revision 3 keeps its release label but may be ended by revision 3's rule
            g["revisions"].add(max(r.engine_revision, 3) if r.ended_by == "standing_on_average" else r.engine_revision)
        elif r.status == "failed":
            g["failed"].append(r.outcome or "failed")
    return groups, ref


def summarise(groups):
    rows = []
    refs = {bo: g for (lever, _, bo), g in groups.items() if lever == "reference"}
    for (lever, label, bo), g in sorted(groups.items(), key=lambda kv: (kv[0][0] != "reference", kv[0])):
        rg = refs.get(bo)
        row = {"lever": lever, "setting": label, "bo": bo, "n": len(g["eta"]), "failed": g["failed"],
               "value": g["value"], "revisions": sorted(g["revisions"])}
        for q in ("eta", "phi"):
            v = np.array(g[q])
            row[q] = float(v.mean()) if len(v) else np.nan
            row[q + "_sd"] = sample_sd(v)
            rv = np.array(rg[q]) if rg else np.array([])
            ref_by_seed = dict(zip(rg["seed"], rg[q])) if rg else {}
            diffs = [x - ref_by_seed[sd] for x, sd in zip(g[q], g["seed"]) if sd in ref_by_seed]
            if len(diffs) == len(v) and len(v):
                row["d" + q] = float(np.mean(diffs))          # paired, seed by seed
                row["d" + q + "_sd"] = sample_sd(diffs)
            else:
                row["d" + q] = row[q] - rv.mean() if len(v) and len(rv) else np.nan
                row["d" + q + "_sd"] = row[q + "_sd"]
            row["band_" + q] = sample_sd(rv) if len(rv) else np.nan
        row["cost"] = float(np.mean(g["cost"])) if g["cost"] else np.nan
        row["wall"] = float(np.nanmean(g["wall"])) if g["wall"] and np.isfinite(g["wall"]).any() else np.nan
        ref_cost = float(np.mean(rg["cost"])) if rg and rg["cost"] else np.nan
        row["speedup"] = ref_cost / row["cost"] if np.isfinite(row["cost"]) and row["cost"] > 0 else np.nan
        # inside the band: both errors within the reference's scatter and no seed failed; '–' when
        # something to judge by is missing (no run, no reference scatter, Phi undefined)
        judged = [row[k] for k in ("deta", "band_eta", "dphi", "band_phi")]
        if g["failed"]:
            row["inside"] = False
        elif all(np.isfinite(judged)):
            row["inside"] = bool(abs(row["deta"]) <= row["band_eta"] and abs(row["dphi"]) <= row["band_phi"])
        else:
            row["inside"] = None
        # a later engine revision than the reference's runs: its error also holds that revision's change
        ref_revs = rg["revisions"] if rg else set()
        row["later_revision"] = bool(ref_revs and g["revisions"] and max(g["revisions"]) > max(ref_revs))
        rows.append(row)
    return rows


def print_table(rows, ref):
    print("Reference: " + ", ".join(f"{k} {v:g}" for k, v in ref.items()) + ". Band = the reference's seed scatter "
          "(sample sd over its seeds); d = mean over seeds of setting - reference of the same seed; 'inside' = |d eta| "
          "and |d Phi| both within the band.\n")
    print("| setting | Bo | seeds | rev | eta (sd) | d eta (sd) | Phi (sd) | d Phi (sd) | particle-steps | wall s | cost / ref | inside |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")

    def f(x, p=3):
        return "–" if x is None or not np.isfinite(x) else f"{x:.{p}g}"
    for r in rows:
        fail = f" ({len(r['failed'])} failed: {', '.join(sorted(set(r['failed'])))})" if r["failed"] else ""
        inside = "–" if r["inside"] is None else ("yes" if r["inside"] else "**no**")
        rev = ",".join(str(v) for v in r["revisions"]) or "–"
        print(f"| {r['setting']}{fail} | {r['bo']:g} | {r['n']} | {rev} | {f(r['eta'])} ({f(r['eta_sd'], 2)}) | "
              f"{f(r['deta'], 2)} ({f(r['deta_sd'], 2)}) | {f(r['phi'])} ({f(r['phi_sd'], 2)}) | {f(r['dphi'], 2)} "
              f"({f(r['dphi_sd'], 2)}) | {f(r['cost'], 3)} | "
              f"{f(r['wall'], 3)} | {f(1 / r['speedup'] if r['speedup'] else np.nan, 2)} | {inside} |")


def scaled_error(row, q):
    """|error| of a setting in units of the reference's seed scatter at its Bo; 0 when both are 0 (Phi = 1 at
    Bo = 0), NaN when there is nothing to judge by."""
    d, band = abs(row["d" + q]), row["band_" + q]
    if not (np.isfinite(d) and np.isfinite(band)):
        return np.nan
    if band == 0:
        return 0.0 if d == 0 else np.inf
    return d / band


def pareto_settings(rows):
    """{setting: (cost relative to the reference, largest scaled error over Bo and quantity, inside at every Bo)}
    for settings with a result at every Bo they were run at; and the cheapest of those inside at every Bo."""
    out = {}
    for label in dict.fromkeys(r["setting"] for r in rows if r["lever"] != "reference"):
        rs = [r for r in rows if r["setting"] == label]
        if any(r["n"] == 0 for r in rs):
            continue
        errs = [scaled_error(r, q) for r in rs for q in ("eta", "phi")]
        errs = [e for e in errs if np.isfinite(e) or e == np.inf]
        cost = float(np.nanmean([1 / r["speedup"] for r in rs if r["speedup"]]))
        inside = all(r["inside"] is True for r in rs)
        out[label] = (cost, max(errs) if errs else np.nan, inside)
    inside = sorted((v[0], k) for k, v in out.items() if v[2])
    cheapest = [k for c, k in inside if c <= inside[0][0] * 1.0001] if inside else []
    # the frontier: settings inside the scatter that no cheaper setting inside beats on error
    frontier, best = [], np.inf
    for c, k in inside:
        if out[k][1] < best:
            frontier.append(k)
            best = out[k][1]
    return out, cheapest, frontier


def draw_pareto(ax, rows):
    """Each setting's scaled errors in eta (filled) and Phi (open) against its cost relative to the reference."""
    settings, cheapest, frontier = pareto_settings(rows)
    ax.axhspan(0, 1, color=style.OKABE_ITO[2], alpha=0.12, lw=0)
    ax.axhline(1, color=style.OKABE_ITO[2], lw=0.8, ls="--")
    ax.axvline(1, color="0.5", lw=0.6, ls=":")
    items = []
    ymax = 1.0
    for label, (cost_rel, worst, inside) in settings.items():
        xs = []
        for r in (r for r in rows if r["setting"] == label):
            c = BO_COLOURS.get(r["bo"], "k")
            x = cost_rel  # one cost per setting (mean over Bo), so that its points stand on one line
            for q, mfc in (("eta", c), ("phi", "white")):
                e = scaled_error(r, q)
                if np.isfinite(e):
                    ax.plot([x], [e], "o" if q == "eta" else "^", color=c, mfc=mfc, ms=5, ls="")
                    ymax = max(ymax, e)
                    xs.append((x, e))
        if not xs:
            continue
        ys = [e for _, e in xs]
        ax.plot([cost_rel, cost_rel], [min(ys), max(ys)], color="0.6", lw=0.6, zorder=0)
        x_top, y_top = max(xs, key=lambda p: p[1])
        if label in cheapest:
            for x, e in xs:
                ax.plot([x], [e], "o", ms=13, mfc="none", mec=style.OKABE_ITO[2], mew=1.6)
        items.append((x_top, y_top, label, label in cheapest or label in frontier))
    ax.set_xscale("log")
    ax.set_yscale("symlog", linthresh=1, linscale=1.5)
    ax.set_ylim(0, ymax * 1.6)
    texts = place_labels(ax, [(x, y, t) for x, y, t, _ in items])
    for t, (_, _, _, bold) in zip(texts, items):
        if bold:
            t.set_fontweight("bold")
            t.set_color("#00604A")  # a darker Okabe-Ito bluish green, legible as text
    failed = [r for r in rows if r["failed"]]
    if failed:
        names = [f"{label.split(' ')[0]} {n}" for label, n in
                 zip(dict.fromkeys(r["setting"] for r in failed), failed_names(failed, rows))]
        style.caption(ax, "stopped by the stability guard, not drawn: " + "; ".join(names), fontsize=6.5)
    ax.set_xlabel(r"cost / reference cost (particle-steps per run, mean over Bo)")
    ax.set_ylabel(r"$|\Delta| / \sigma_{seeds}$")
    ax.set_title("Pareto view: error in units of the reference's seed scatter against cost; ringed and bold: "
                 "the cheapest inside the scatter at every Bo (green: the others on its frontier)", fontsize=8,
                 loc="left")
    handles = [plt_line(marker="o", color="k", label=r"$\eta$"), plt_line(marker="^", color="k", mfc="white",
                                                                            label=r"$\Phi$")]
    handles += [plt_line(marker="s", color=c, label=f"Bo = {bo:g}") for bo, c in BO_COLOURS.items()]
    ax.legend(handles=handles, loc="upper left", fontsize=7)
    return texts, cheapest


def failed_names(failed, rows):
    """'0.08 (1 of 6 runs)' for each setting with failed runs, over both Bo."""
    out = []
    for label in dict.fromkeys(r["setting"] for r in failed):
        rs = [r for r in rows if r["setting"] == label]
        n_failed = sum(len(r["failed"]) for r in rs)
        value = ",".join(f"{v:g}" for v in rs[0]["value"])
        out.append(f"{value} ({n_failed} of {n_failed + sum(r['n'] for r in rs)} runs)")
    return out


def plt_line(**kw):
    import matplotlib.pyplot as plt
    return plt.Line2D([], [], ls="", **kw)


def draw(rows):
    import matplotlib.pyplot as plt

    levers = [lv for lv in dict.fromkeys(r["lever"] for r in rows) if lv != "reference"]
    if not levers:
        fail("speed_accuracy", "no run moves a lever away from the reference yet; nothing to chart", 1)
    from matplotlib.ticker import NullFormatter
    fig = plt.figure(figsize=(3.2 * len(levers), 11))
    gs = fig.add_gridspec(3, len(levers), height_ratios=[1, 1, 1.5], hspace=0.35)
    axes = [[fig.add_subplot(gs[i, j]) for j in range(len(levers))] for i in range(2)]
    for i in range(2):
        for j in range(len(levers)):
            if (i, j) != (0, 0):
                axes[i][j].sharex(axes[0][0])
    refs = {r["bo"]: r for r in rows if r["lever"] == "reference"}
    labels = {}
    for j, lever in enumerate(levers):
        failed = [r for r in rows if r["lever"] == lever and r["failed"]]
        for i, q in enumerate(("eta", "phi")):
            ax = axes[i][j]
            labels[ax] = []
            for bo, rr in refs.items():
                c = BO_COLOURS.get(bo, "k")
                if np.isfinite(rr["band_" + q]):
                    ax.axhspan(-rr["band_" + q], rr["band_" + q], color=c, alpha=0.12, lw=0)
                if np.isfinite(rr["cost"]):
                    ax.plot([rr["cost"]], [0], "s", color=c, mfc="white")
            for r in (r for r in rows if r["lever"] == lever):
                c = BO_COLOURS.get(r["bo"], "k")
                if r["n"] and np.isfinite(r["d" + q]):
                    sd = r["d" + q + "_sd"]
                    ax.errorbar([r["cost"]], [r["d" + q]], yerr=[sd if np.isfinite(sd) else 0],
                                fmt="o", color=c, capsize=2, mfc="white" if r["later_revision"] else c)
                    labels[ax].append((r["cost"], r["d" + q], ",".join(f"{v:g}" for v in r["value"])))
            ax.set_xscale("log")
            ax.xaxis.set_minor_formatter(NullFormatter())
            ax.axhline(0, color="grey", lw=0.5)
            if i == 0:
                # failed settings in the title, where they cover no point
                gone = failed_names(failed, rows)
                lines = [", ".join(gone[k:k + 2]) for k in range(0, len(gone), 2)]
                ax.set_title(lever + ("\nfailed: " + "\n".join(lines) if gone else ""), fontsize=9 if not gone else 7)
            if i == 1:
                ax.set_xlabel("cost [particle-steps per run]")
            if j == 0:
                ax.set_ylabel(r"$\eta - \eta_{ref}$" if q == "eta" else r"$\Phi - \Phi_{ref}$")
    for ax in labels:
        ax.set_ylim(ax.get_ylim())
        ax.set_xlim(ax.get_xlim())
    handles = [plt.Line2D([], [], marker="o", ls="", color=c, label=f"Bo = {bo:g}") for bo, c in BO_COLOURS.items()]
    handles.append(plt.Line2D([], [], marker="s", ls="", color="k", mfc="white", label="reference"))
    if any(r["later_revision"] for r in rows):
        handles.append(plt.Line2D([], [], marker="o", ls="", color="k", mfc="white",
                                  label="runs of a later engine revision"))
    fig.legend(handles=handles, loc="upper right", fontsize=8)
    fig.suptitle("Speed against accuracy: one lever at a time (band: reference seed scatter)", fontsize=10)
    fig.subplots_adjust(left=0.05, right=0.93, top=0.9, bottom=0.07)
    pareto = fig.add_subplot(gs[2, :])
    fig.canvas.draw()   # once: the layout is final, so every panel's labels are placed on this drawing
    texts = [place_labels(ax, items, fontsize=6, redraw=False) for ax, items in labels.items()]
    pareto_texts, cheapest = draw_pareto(pareto, rows)
    return fig, texts + [pareto_texts], cheapest


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("store", help="the convergence campaign's store")
    ap.add_argument("--out", help="directory for speed_accuracy.png and .pdf")
    ap.add_argument("--table", action="store_true", help="print the markdown table")
    ap.add_argument("--force", action="store_true", help="overwrite files tracked by git")
    ap.add_argument("--formats", default="png,pdf", help="comma-separated: png, pdf, svg (default png,pdf)")
    a = ap.parse_args(argv)
    if not os.path.exists(a.store):
        fail("speed_accuracy", f"no {a.store} yet: run `talus run campaigns/convergence.yaml` first "
             "(or give make figures RUN=... or STORE=... for the figures of one run or store)")
    with talus.open(a.store) as st:
        runs = st.runs()
        text = st.campaign_text
    if not runs:
        fail("speed_accuracy", f"{a.store}: no runs yet", 1)
    groups, ref = collect(runs, text)
    rows = summarise(groups)
    if a.table or not a.out:
        print_table(rows, ref)
    if a.out:
        formats = [f.strip() for f in a.formats.split(",") if f.strip()]
        if not formats or any(f not in ("png", "pdf", "svg") for f in formats):
            fail("speed_accuracy", f"--formats {a.formats}: use png, pdf and/or svg")
        out = Output(a.out, formats, a.force, prog="speed_accuracy")
        fig, _, cheapest = draw(rows)
        out.figure("speed_accuracy", fig)
        for w in out.write():
            print(f"wrote {os.path.relpath(w)}")
        if cheapest:
            print("cheapest inside the seed scatter at every Bo: " + "; ".join(cheapest))
    return 0


if __name__ == "__main__":
    sys.exit(run_main("speed_accuracy", main))
