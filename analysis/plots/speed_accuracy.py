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

  /usr/bin/python3 analysis/plots/speed_accuracy.py results/convergence.h5 --out docs/figures
  /usr/bin/python3 analysis/plots/speed_accuracy.py results/convergence.h5 --table   # markdown table

The reference is the campaign's defaults (its text is in the store), else the most common value of a lever.
"""
import argparse
import os
import sys
from collections import Counter, defaultdict

import h5py
import numpy as np
import yaml

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from talus_h5 import read_runs  # noqa: E402

LEVERS = ["dt_factor", "kn", "particles", "skin", "sample_dt_tff"]
BO_COLOURS = {0.0: "tab:blue", 30.0: "tab:red"}


def reference_of(runs, store):
    """The campaign's defaults (its text is in the store); a lever it does not set: the most common value."""
    ref = {k: Counter(r.param(k) for r in runs).most_common(1)[0][0] for k in LEVERS}
    with h5py.File(store, "r") as f:
        text = f["campaign_text"][()] if "campaign_text" in f else b""
    text = text.decode() if isinstance(text, bytes) else str(text)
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


def collect(runs, store):
    """{(lever, setting label, bo): dict of arrays and counts} and the reference values."""
    ref = reference_of(runs, store)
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


def draw(rows, out):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    levers = [lv for lv in dict.fromkeys(r["lever"] for r in rows) if lv != "reference"]
    if not levers:
        raise SystemExit("speed_accuracy: no run moves a lever away from the reference yet; nothing to chart")
    from matplotlib.ticker import NullFormatter
    fig, axes = plt.subplots(2, len(levers), figsize=(3.2 * len(levers), 6), squeeze=False, sharex="all")
    refs = {r["bo"]: r for r in rows if r["lever"] == "reference"}
    for j, lever in enumerate(levers):
        for i, q in enumerate(("eta", "phi")):
            ax = axes[i][j]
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
                    ax.annotate(",".join(f"{v:g}" for v in r["value"]), (r["cost"], r["d" + q]), fontsize=6,
                                xytext=(3, 3), textcoords="offset points")
                if r["failed"]:
                    n_failed = sum(1 for t in ax.texts if t.get_text().startswith("failed"))
                    ax.text(0.02, 0.04 + 0.07 * n_failed, "failed: " + ",".join(f"{v:g}" for v in r["value"]) +
                            f" (Bo {r['bo']:g}, {len(r['failed'])} run(s))", transform=ax.transAxes, fontsize=6,
                            color=c, va="bottom")
            ax.set_xscale("log")
            ax.xaxis.set_minor_formatter(NullFormatter())
            ax.axhline(0, color="grey", lw=0.5)
            if i == 0:
                ax.set_title(lever, fontsize=9)
            if i == 1:
                ax.set_xlabel("cost [particle-steps per run]")
            if j == 0:
                ax.set_ylabel(r"$\eta - \eta_{ref}$" if q == "eta" else r"$\Phi - \Phi_{ref}$")
    handles = [plt.Line2D([], [], marker="o", ls="", color=c, label=f"Bo = {bo:g}") for bo, c in BO_COLOURS.items()]
    handles.append(plt.Line2D([], [], marker="s", ls="", color="k", mfc="white", label="reference"))
    if any(r["later_revision"] for r in rows):
        handles.append(plt.Line2D([], [], marker="o", ls="", color="k", mfc="white",
                                  label="runs of a later engine revision"))
    fig.legend(handles=handles, loc="upper right", fontsize=8)
    fig.suptitle("Speed against accuracy: one lever at a time (band: reference seed scatter)", fontsize=10)
    fig.tight_layout(rect=(0, 0, 0.93, 0.95))
    os.makedirs(out, exist_ok=True)
    path = os.path.join(out, "speed_accuracy.png")
    fig.savefig(path, dpi=130)
    print(f"wrote {path}")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("store", help="the convergence campaign's store")
    ap.add_argument("--out", help="directory for speed_accuracy.png")
    ap.add_argument("--table", action="store_true", help="print the markdown table")
    a = ap.parse_args(argv)
    if not os.path.exists(a.store):
        raise SystemExit(f"speed_accuracy: no {a.store} yet: run `talus run campaigns/convergence.yaml` first "
                         "(or give make figures RUN=... or STORE=... for the figures of one run or store)")
    runs = read_runs(a.store)
    if not runs:
        raise SystemExit(f"{a.store}: no runs yet")
    groups, ref = collect(runs, a.store)
    rows = summarise(groups)
    if a.table or not a.out:
        print_table(rows, ref)
    if a.out:
        draw(rows, a.out)


if __name__ == "__main__":
    main()
