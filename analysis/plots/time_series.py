"""Time series (paper Figs. 3 and 5): the front of the main mass and the fine fragments against t/tau_ff,
one curve per Bond number, with the two phases of eps(t) fitted."""
import matplotlib.pyplot as plt
import numpy as np

import style
from talus import fits, laws


def _front_curve(run):
    s = run.series
    L0, L_inf, tff = run.scalar("L0"), run.scalar("L_inf"), run.scalar("tau_ff")
    if run.status != "done" or not (L_inf - L0 > 0) or not (tff > 0) or s.size("t") == 0:
        return None
    t = s["t"] / tff
    keep = t > 0
    return t[keep], ((s["front"] - L0) / (L_inf - L0))[keep]


def front_panel(ax, runs, title):
    """(x_f - L0)/(L_inf - L0) against t/tau_ff, log time, one curve per run (coloured by Bo)."""
    colours = style.bo_colours([r.param("bo") for r in runs])
    stood, drawn = [], 0
    for r in sorted(runs, key=lambda r: r.param("bo")):
        c = _front_curve(r)
        if c is None:
            if r.status == "stable":
                stood.append(r.param("bo"))
            continue
        ax.semilogx(*c, color=colours[float(r.param("bo"))], lw=1.2, label=rf"Bo = {r.param('bo'):g}")
        drawn += 1
    ax.axhline(1, color="0.5", lw=0.6, ls=":")
    ax.set_xlabel(style.T_TFF + " (log)")
    ax.set_ylabel(style.FRONT)
    ax.set_title(title, loc="left")
    stood_text = ("stood (stable), no front: Bo = " + ", ".join(f"{b:g}" for b in stood)) if stood else ""
    if drawn:
        ax.legend(loc="upper left")
        style.note(ax, stood_text)
    else:
        style.empty_panel(ax, "no collapsed run to draw" + (f"\n{stood_text}" if stood_text else ""))
    return drawn


FRONT_DEFINITION = (r"front $x_f$: the farthest edge, max($x_i + R_i$), of the main mass, the largest cluster of grains in "
                    r"contact (overlap $\geq 0$);" "\n" r"a grain ahead of it alone is not the front (the paper's definition; "
                    r"docs/measurements.md)")


def fig_front(groups):
    """Fig. 3: [(title, runs)] side by side, the front's definition written under them."""
    fig, axes = plt.subplots(1, len(groups), figsize=(5.2 * len(groups), 4.3), squeeze=False)
    for ax, (title, runs) in zip(axes[0], groups):
        if runs:
            front_panel(ax, runs, title)
        else:
            ax.set_title(title, loc="left")
            style.empty_panel(ax, "no run at this aspect ratio in the store")
    fig.text(0.01, 0.01, FRONT_DEFINITION, fontsize=7.5, color="0.2", va="bottom")   # under both panels
    fig.tight_layout(rect=(0, 0.09, 1, 1))
    return fig


def _fines_curve(run):
    s = run.series
    eps_inf, tff = run.scalar("eps_inf"), run.scalar("tau_ff")
    if run.status != "done" or not (eps_inf > 0) or not (tff > 0) or s.size("t") == 0:
        return None
    t, y = s["t"] / tff, s["eps"] / eps_inf
    keep = (t > 0) & (y > 0)
    return (t[keep], y[keep]) if keep.sum() >= 3 else None


def fines_exponents(runs):
    """[(run, PhaseExponents)] for the brittle (Bo > 0) collapsed runs; at Bo = 0 every grain is a fine fragment
    from the start, so eps/eps_inf = 1 and there is nothing to fit."""
    out = []
    for r in sorted(runs, key=lambda r: r.param("bo")):
        if r.param("bo") == 0:
            continue
        c = _fines_curve(r)
        if c is not None:
            out.append((r, fits.fines_exponents(*c)))
    return out


def _fit_ranges(t, y, e):
    """The t ranges each exponent was fitted over (python/talus/fits.py, fines_exponents): phase 1 from the first
    fine fragment to t1, phase 1 'upper' from eps/eps_inf >= UPPER_FLOOR to t1, phase 2 from t1 until eps first
    reaches 99 % of eps_inf."""
    full = np.nonzero(y >= 0.99)[0]
    t_full = t[full[0]] if len(full) else t[-1]
    up = np.nonzero((y >= fits.UPPER_FLOOR) & (t <= e.t1))[0]
    return {"p1": (t[0], e.t1), "p1_upper": (t[up[0]], e.t1) if len(up) else None, "p2": (e.t1, max(t_full, e.t1))}


def _guide(ax, t, y, p, lo, hi, text):
    """The paper's power law t^p, drawn over [lo, hi] a factor 2.5 below the curves' mean at the middle."""
    if not (hi > lo > 0):
        return
    tt = np.geomspace(lo, hi, 30)
    mid = np.sqrt(lo * hi)
    y_mid = np.exp(np.mean([np.log(np.interp(mid, ti, yi)) for ti, yi in zip(t, y)])) / 2.5
    ax.loglog(tt, y_mid * (tt / mid) ** p, color="k", lw=2.2, alpha=0.55, solid_capstyle="butt")
    ax.annotate(text, (mid, y_mid), xytext=(4, -10), textcoords="offset points", fontsize=8)


def fig_fines(runs, title):
    """Fig. 5: eps/eps_inf against t/tau_ff (log-log). Each Bo's two phases fitted (dashed), each line over its own
    fitting range only; the paper's t^2.7 and t^0.2 drawn as guide lines (grey, thick) below the curves."""
    fig, ax = plt.subplots(figsize=(6.4, 4.8))
    colours = style.bo_colours([r.param("bo") for r in runs] or [0])
    found = fines_exponents(runs)
    curves = []
    for r, e in found:
        t, y = _fines_curve(r)
        curves.append((t, y))
        c = colours[float(r.param("bo"))]
        ax.loglog(t, y, color=c, lw=1.1,
                  label=rf"Bo = {r.param('bo'):g}: $t^{{{e.p1:.2f}}}$ ($t^{{{e.p1_upper:.2f}}}$ over "
                        rf"$\epsilon/\epsilon_\infty \geq {fits.UPPER_FLOOR:g}$), then $t^{{{e.p2:.2f}}}$")
        for key, p in (("p1", e.p1), ("p2", e.p2)):
            lo, hi = _fit_ranges(t, y, e)[key]
            sel = (t >= lo) & (t <= hi)
            if sel.sum() >= 2 and np.isfinite(p):
                tt = t[sel]
                y0 = np.exp(np.mean(np.log(y[sel])) - p * np.mean(np.log(tt)))
                ax.loglog(tt, y0 * tt ** p, color=c, ls="--", lw=0.9)
    ax.axvline(laws.FINES_T1_TFF, color="0.5", lw=0.6, ls=":")
    ax.set_xlabel(style.T_TFF)
    ax.set_ylabel(style.FINES)
    ax.set_title(title, loc="left")
    lines = []
    if found:
        t1 = laws.FINES_T1_TFF
        t_first = np.median([t[0] for t, _ in curves])
        _guide(ax, [t for t, _ in curves], [y for _, y in curves], laws.FINES_EXPONENTS[0], max(t_first, t1 / 4), t1,
               rf"paper: $t^{{{laws.FINES_EXPONENTS[0]:g}}}$")
        _guide(ax, [t for t, _ in curves], [y for _, y in curves], laws.FINES_EXPONENTS[1], t1,
               min(4 * t1, np.median([t[-1] for t, _ in curves])), rf"paper: $t^{{{laws.FINES_EXPONENTS[1]:g}}}$")
        lines.append(rf"dashed: each run's fit, over its own range: phase 1 from its first fine fragment to "
                     rf"$t_1 = {laws.FINES_T1_TFF:g}\,\tau_{{ff}}$,")
        lines.append(r"phase 2 from $t_1$ until $\epsilon$ reaches 99 % of $\epsilon_\infty$; exponents per Bo in the "
                     r"legend (docs/paper/fines_exponents.csv)")
        lines.append("thick grey: the paper's exponents as guide lines (their height is arbitrary)")
        ax.legend(loc="lower right", fontsize=6.2)
    else:
        style.empty_panel(ax, "no collapsed brittle (Bo > 0) run with fine fragments to draw")
    style.caption(ax, lines)
    fig.tight_layout()
    return fig, found
