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


def fig_front(groups):
    """Fig. 3: [(title, runs)] side by side."""
    fig, axes = plt.subplots(1, len(groups), figsize=(5.2 * len(groups), 4), squeeze=False)
    for ax, (title, runs) in zip(axes[0], groups):
        if runs:
            front_panel(ax, runs, title)
        else:
            ax.set_title(title, loc="left")
            style.empty_panel(ax, "no run at this aspect ratio in the store")
    fig.tight_layout()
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


def fig_fines(runs, title):
    """Fig. 5: eps/eps_inf against t/tau_ff (log-log), each Bo's two phases fitted (dashed), beside t^2.7, t^0.2."""
    fig, ax = plt.subplots(figsize=(6.4, 4.6))
    colours = style.bo_colours([r.param("bo") for r in runs] or [0])
    found = fines_exponents(runs)
    for r, e in found:
        t, y = _fines_curve(r)
        c = colours[float(r.param("bo"))]
        ax.loglog(t, y, color=c, lw=1.1,
                  label=rf"Bo = {r.param('bo'):g}: $t^{{{e.p1:.2f}}}$, then $t^{{{e.p2:.2f}}}$")
        for lo, hi, p in ((t[0], e.t1, e.p1), (e.t1, t[-1], e.p2)):
            sel = (t >= lo) & (t <= hi)
            if sel.sum() >= 2 and np.isfinite(p):
                tt = t[sel]
                y0 = np.exp(np.mean(np.log(y[sel])) - p * np.mean(np.log(tt)))
                ax.loglog(tt, y0 * tt ** p, color=c, ls="--", lw=0.8)
    ax.axvline(laws.FINES_T1_TFF, color="0.5", lw=0.6, ls=":")
    ax.set_xlabel(style.T_TFF)
    ax.set_ylabel(style.FINES)
    ax.set_title(title, loc="left")
    lines = []
    if found:
        p1 = np.array([e.p1 for _, e in found])
        p2 = np.array([e.p2 for _, e in found])
        sd = (lambda v: f" ± {np.nanstd(v, ddof=1):.2f}" if np.isfinite(v).sum() > 1 else "")
        lines.append(rf"phase 1 ($t < {laws.FINES_T1_TFF:g}\,\tau_{{ff}}$): $p_1$ = {np.nanmean(p1):.2f}{sd(p1)}"
                     rf" (paper {laws.FINES_EXPONENTS[0]:g})")
        p1u = np.array([e.p1_upper for _, e in found])
        lines.append(rf"phase 1 over $\epsilon/\epsilon_\infty \geq {fits.UPPER_FLOOR:g}$ only: $p_1$ = "
                     rf"{np.nanmean(p1u):.2f}{sd(p1u)}")
        lines.append(rf"phase 2: $p_2$ = {np.nanmean(p2):.2f}{sd(p2)} (paper {laws.FINES_EXPONENTS[1]:g})")
        lines.append("mean ± sd over Bo; dashed: each run's fit")
        ax.legend(loc="upper left", fontsize=7)
    else:
        style.empty_panel(ax, "no collapsed brittle (Bo > 0) run with fine fragments to draw")
    style.caption(ax, lines)
    fig.tight_layout()
    return fig, found
