#!/usr/bin/python3
"""The tail of a collapse: how long its measured outcome keeps changing, and when each stop rule ends it.

Reads the held runs of a store (hold_tff > 0: every run ran its whole time whatever the rule, and its
rule_log says when each rule of the engine first fired). For each run and each measure of the outcome
(eta, H/H0, Phi, fragments, broken bonds) it finds the last time the measure was farther than its
tolerance from its final value, charts the measures against t/tau_ff with those times marked, and
replays the `settled` rule on the series for several windows: when it would have ended the run, and how
far the outcome then was from the held run's end.

  /usr/bin/python3 analysis/plots/stop_rule_tail.py results/stop-rule.h5 --out docs/figures --table [--force]
  make figures STOP_RULE=results/stop-rule.h5 [OUT=DIR] [FORCE=1]

Like the other figure scripts it writes PNG and PDF, never over a file git tracks unless --force.
"""
import argparse
import math
import os
import sys

import h5py
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import style  # noqa: E402,F401  (first: python/ on the path)
from output import Output, fail  # noqa: E402

# The tolerances, in the units of each measure. A fifth of the seed scatter of the reference at N = 2000,
# a = 2.74 (docs/performance.md: sd of eta 0.11 at Bo = 30, of Phi 0.036): eta 0.02, Phi 0.007.
TOL = {"eta": 0.02, "h": 0.01, "phi": 0.007, "frag": 0.01}  # h: fraction of H0; frag: relative


def text(v):
    return v.decode() if isinstance(v, bytes) else str(v)


def load(store):
    runs = []
    with h5py.File(store, "r") as f:
        for rid, g in f["runs"].items():
            if "series" not in g or "height" not in g["series"]:
                continue
            sc, pa, se = g["scalars"].attrs, g["params"].attrs, g["series"]
            tau, L0, H0 = float(sc["tau_ff"]), float(sc["L0"]), float(sc["H0"])
            if not tau > 0:
                continue
            r = {"id": rid, "status": text(g.attrs["status"]), "a": float(sc["a"]), "bo": float(pa["bo"]),
                 "N": int(pa["particles"]), "hold": float(pa["hold_tff"]) if "hold_tff" in pa else 0.0,
                 "wall": float(g.attrs["wall_s"]), "log": text(g.attrs["rule_log"]) if "rule_log" in g.attrs else "",
                 "L0": L0, "H0": H0, "tau": tau, "steps": int(sc["steps"])}
            t = se["t"][()] / tau
            bi = se["bonds_intact"][()]
            r["t"] = t
            r["q"] = {"eta": (se["front"][()] - L0) / L0, "h": se["height"][()] / H0, "phi": se["phi"][()],
                      "frag": se["fragments"][()].astype(float), "broken": (bi[0] - bi).astype(float),
                      "disp": se["displaced"][()], "ke": se["kinetic"][()]}
            r["rules"] = {}
            for item in filter(None, r["log"].split(";")):
                k, v = item.split("=")
                r["rules"][k] = float(v)
            runs.append(r)
    runs.sort(key=lambda r: (r["N"], r["a"], r["bo"]))
    return runs


def off(q, ref, name):
    """|q - ref| in units of the measure's tolerance (NaN == NaN counts as no change)."""
    both_nan = np.isnan(q) & np.isnan(ref)
    d = np.abs(q - ref)
    if name == "frag":
        d = d / np.maximum(np.abs(ref), 1.0)
    d = d / TOL[name]
    d = np.where(both_nan, 0.0, d)
    return np.where(np.isnan(d), np.inf, d)  # NaN against a number: changed


def last_change(r, name):
    """Last time the measure was more than its tolerance from its final value."""
    q = r["q"][name]
    far = off(q, np.full_like(q, q[-1]), name) > 1
    return float(r["t"][np.nonzero(far)[0][-1]]) if far.any() else 0.0


STABLE_FRACTION = 0.02  # collapsed: at least this volume fraction displaced (engine: stable_fraction)


def replay(r, window, stand=40.0, names=("eta", "h", "phi", "frag")):
    """The engine's rule replayed on the series (engine/stop_rule.cpp), its rest rule left out (it needs the
    rms speed): the first check at which a collapsed run's measures stayed within their tolerances of their
    present values over `window`, or a standing column's over `stand` with no bond broken."""
    t = r["t"]
    lin = np.nonzero(np.abs(np.round(t / 0.05) * 0.05 - t) < 1e-6)[0]  # the checks: every 0.05 tau_ff
    for k in lin:
        collapsed = r["q"]["disp"][k] >= STABLE_FRACTION
        w = window if collapsed else stand
        if t[k] < w:
            continue
        lo = np.searchsorted(t, t[k] - w - 1e-9)
        ok = all((off(r["q"][n][lo:k + 1], np.full(k + 1 - lo, r["q"][n][k]), n) <= 1).all() for n in names)
        if ok and not collapsed:
            ok = (r["q"]["broken"][lo:k + 1] == r["q"]["broken"][k]).all()
        if ok:
            return float(t[k]), k
    return math.nan, None


RULE_MARKERS = {"rest": "o", "standing": "s"}   # any other rule (settled, on average): "^"


def figure(runs):
    """The measures of the held runs against t/tau_ff (log), one colour a run. Dotted: the last time a measure
    was beyond its tolerance of its final value; markers on the eta panel: when each of the engine's rules
    fired (its rule_log). The title names only what is drawn; a panel with nothing to draw says why."""
    import matplotlib.pyplot as plt
    names = [("eta", r"$\eta$"), ("h", r"$H/H_0$"), ("phi", r"$\Phi$"), ("frag", "fragments"),
             ("broken", "broken bonds"), ("ke", r"$E_k$ [J]")]
    fig, axes = plt.subplots(len(names), 1, figsize=(9, 2.0 * len(names)), sharex=True)
    t_end = max(r["t"][-1] for r in runs)
    changes = [last_change(r, n) for r in runs for n in TOL]
    shown = [c for c in changes if c > 0]
    t_lo = min([0.1] + [c / 1.5 for c in shown])   # every dotted line inside the log axis
    fired = 0
    for i, r in enumerate(runs):
        c = style.OKABE_ITO[i % len(style.OKABE_ITO)]
        lab = f"N={r['N']} a={r['a']:.2f} Bo={r['bo']:g}"
        for ax, (n, title) in zip(axes, names):
            y = r["q"][n]
            if np.isfinite(y).any():
                ax.plot(r["t"], y, color=c, lw=0.9, label=lab)
            if n in TOL:
                tl = last_change(r, n)
                if tl > 0:
                    ax.axvline(tl, color=c, lw=0.7, ls=":")
            ax.set_ylabel(title)
        for k, v in r["rules"].items():
            if v <= t_end:
                axes[0].plot([v], [r["q"]["eta"][-1]], marker=RULE_MARKERS.get(k, "^"), color=c, ms=5, ls="")
                fired += 1
    for ax, (n, _) in zip(axes, names):
        if not any(np.isfinite(r["q"][n]).any() for r in runs):
            reason = (r"$\Phi$ is undefined for every run: no grain was displaced by 10 $R_0$ (the columns stood)"
                      if n == "phi" else "no finite value in any run")
            ax.text(0.5, 0.5, reason, transform=ax.transAxes, ha="center", va="center", fontsize=8, color="0.3")
    if any((r["q"]["ke"] > 0).any() for r in runs):
        axes[-1].set_yscale("log")
    axes[-1].set_xscale("log")
    axes[-1].set_xlim(t_lo, t_end)
    axes[-1].set_xlabel(r"$t/\tau_{ff}$")
    axes[0].legend(fontsize=6, ncol=3, loc="best")
    what = [f"{len(runs)} held run(s): each measure against $t/\\tau_{{ff}}$"]
    if shown:
        what.append("dotted: the last time a measure was beyond its tolerance of its final value")
    else:
        what.append("no measure left its tolerance of its final value after release")
    if fired:
        what.append("markers: when a rule of the engine fired (o rest, s standing, ^ settled)")
    else:
        what.append("no rule of the engine fired within the hold")
    axes[0].set_title("; ".join(what), fontsize=8, loc="left", wrap=True)
    fig.tight_layout()
    return fig


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("store")
    ap.add_argument("--out", default=None, help="folder for stop_rule_tail.png/.pdf")
    ap.add_argument("--table", action="store_true", help="print the markdown table")
    ap.add_argument("--windows", default="2,5,10", help="settle windows of the rule to replay [tau_ff]")
    ap.add_argument("--stand", type=float, default=40.0, help="the stand window to replay [tau_ff]")
    ap.add_argument("--force", action="store_true", help="overwrite files tracked by git")
    a = ap.parse_args()
    if not os.path.exists(a.store):
        fail("stop_rule_tail", f"{a.store}: no such file (run talus run campaigns/stop-rule.yaml first)")
    try:
        runs = load(a.store)
    except (OSError, KeyError) as e:
        fail("stop_rule_tail", f"{a.store}: not a readable Talus store ({e})")
    if not runs:
        fail("stop_rule_tail", f"{a.store}: no finished held run with the height/phi series yet", 1)
    windows = [float(w) for w in a.windows.split(",")]
    if a.table:
        print("| N | a | Bo | held [tau_ff] | displaced vol. | old rule ends [tau_ff] | last change eta / H / Phi / frag / bonds [tau_ff] |"
              + "".join(f" W={w:g}: ends, d eta, d Phi |" for w in windows)
              + " this rule ends (W=5) [tau_ff] | old / this | held run's wall [s] |")
        print("|---|---|---|---|---|---|---|" + "---|---|---|" * len(windows) + "---|---|---|")
        for r in runs:
            today = min(r["rules"].values()) if r["rules"] else math.nan
            which = min(r["rules"], key=r["rules"].get) if r["rules"] else "none"
            lc = " / ".join(f"{last_change(r, n):.1f}" for n in ("eta", "h", "phi", "frag")) + \
                 f" / {r['t'][np.nonzero(r['q']['broken'] != r['q']['broken'][-1])[0][-1]] if (r['q']['broken'] != r['q']['broken'][-1]).any() else 0:.1f}"
            cells = ""
            for w in windows:
                ts, k = replay(r, w, a.stand)
                if k is None:
                    cells += " never | | |"
                else:
                    de = r["q"]["eta"][k] - r["q"]["eta"][-1]
                    dp = r["q"]["phi"][k] - r["q"]["phi"][-1]
                    dp = 0.0 if np.isnan(r["q"]["phi"][k]) and np.isnan(r["q"]["phi"][-1]) else dp
                    cells += f" {ts:.1f} | {de:+.3f} | {dp:+.3f} |"
            # this rule: rest (as logged: the same definition for a collapsed column) or the replay
            ts5, _ = replay(r, 5.0, a.stand)
            collapsed = r["q"]["disp"][-1] >= STABLE_FRACTION
            rest = r["rules"].get("rest", math.inf) if collapsed else math.inf
            ends = min(rest, ts5 if ts5 == ts5 else math.inf)
            print(f"| {r['N']} | {r['a']:.2f} | {r['bo']:g} | {r['t'][-1]:.0f} | {r['q']['disp'][-1]:.3f} | "
                  f"{which} {today:.1f} | {lc} |{cells} {ends:.1f} | {today / ends:.2g} | {r['wall']:.0f} |")
    if a.out:
        fig = figure(runs)
        out = Output(a.out, ("png", "pdf"), a.force, prog="stop_rule_tail")
        out.figure("stop_rule_tail", fig)
        for w in out.write():
            print(os.path.relpath(w))


if __name__ == "__main__":
    main()
