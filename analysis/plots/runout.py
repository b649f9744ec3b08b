"""Runout and fragmentation across the grid: eta(a) (paper Fig. 4), eta/eta0(Phi) (Fig. 9), Phi(Bo) for each a,
and the Bond number above which columns stand, Bo_c(a). Points are seed means with bars of the seeds' sample
sd; the campaign's fits (python/talus/fits.py) are drawn with their bootstrap bands beside the paper's laws."""
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.transforms import blended_transform_factory

import style
from talus import fits, grid, laws


def _value(name):
    return lambda r: r.scalar(name)


def mark_stable(ax, xs, colours, label_axis="x"):
    """Stable columns: a triangle on the bottom edge at their x, off the data axis (a log axis stays that of the
    collapsed runs)."""
    tr = blended_transform_factory(ax.transData, ax.transAxes)
    for x, c in zip(xs, colours):
        ax.plot([x], [0.015], marker="v", color=c, mfc="white", ms=6, transform=tr, clip_on=False, ls="")


def _fit_text(fit, names, paper):
    """'k = 2.41 ± 0.12 (paper 2.5)' lines, the error the bootstrap's sd if there is one, else the fit's se."""
    out = []
    for name, value, se, boot, p in zip(names, *fit, paper):
        err = boot if np.isfinite(boot) else se
        out.append(rf"{name} = {style.pm(value, err)} (paper {p:g})")
    return ", ".join(out)


def fig_runout_vs_a(runs):
    """Fig. 4. Returns (figure, {'low': fit or reason, 'high': ...})."""
    fig, ax = plt.subplots(figsize=(6.4, 4.8))
    done = [r for r in runs if r.status == "done" and r.scalar("eta") > 0 and r.scalar("a") > 0]
    bos = sorted({float(r.param("bo")) for r in runs if r.status in ("done", "stable")})
    colours = style.bo_colours(bos or [0])
    eta = grid.seed_stats(done, _value("eta"))
    a_meas = grid.seed_stats(done, _value("a"))
    for bo in bos:
        keys = sorted(k for k in eta if k[1] == bo)
        if not keys:
            continue
        x = [a_meas[k][0] for k in keys]
        y = [eta[k][0] for k in keys]
        e = [eta[k][1] if eta[k][2] > 1 else 0 for k in keys]
        ax.errorbar(x, y, yerr=e, fmt="o", ms=4.5, color=colours[bo], capsize=2, lw=0.8, label=rf"Bo = {bo:g}")
    stable = [r for r in runs if r.status == "stable" and r.scalar("a") > 0]
    if done:  # log axes only for collapsed runs: a store of standing columns alone has no eta to put there
        ax.set_xscale("log")
        ax.set_yscale("log")
        mark_stable(ax, [r.scalar("a") for r in stable], [colours[float(r.param("bo"))] for r in stable])
    fitted = fits.runout_law(runs)
    lines = []
    if done:
        lo = min(r.scalar("a") for r in done) / 1.3
        hi = max(r.scalar("a") for r in done) * 1.3
        aa = np.logspace(np.log10(lo), np.log10(hi), 200)
        ax.plot(aa, laws.eta0_paper(aa), "k-", lw=1.1, label=r"paper: $2.5a$, $3.6a^{0.7}$")
        ax.plot(aa, laws.staron_hinch(aa), color="0.45", ls=":", lw=1.2, label=r"Staron & Hinch: $\eta \approx 2.5a$")
        for branch, (lim_lo, lim_hi), paper in (("low", (lo, laws.SPLIT_A), laws.ETA0_LOW),
                                                ("high", (laws.SPLIT_A, hi), laws.ETA0_HIGH)):
            f = fitted[branch]
            side = r"$a \leq 3$" if branch == "low" else r"$a \geq 3$"
            if isinstance(f, str):
                lines.append(f)
                continue
            xa = np.logspace(np.log10(max(lim_lo, f.x.min() / 1.3)), np.log10(min(lim_hi, f.x.max() * 1.3)), 60)
            band = f.band(xa)
            ax.fill_between(xa, *band, color="tab:blue", alpha=0.18, lw=0)
            ax.plot(xa, f(xa), color="tab:blue", lw=1.4, ls="--",
                    label=rf"fit Bo = 0, {side}: ${f.k:.2f}\,a^{{{f.n:.2f}}}$" if branch == "low" else
                    rf"fit Bo = 0, {side}: ${f.k:.2f}\,a^{{{f.n:.2f}}}$")
            lines.append(side + ": " + _fit_text(([f.k, f.n], [f.k_se, f.n_se], [f.k_boot, f.n_boot]),
                                                  ["k", "n"], paper))
        lines.append("band: 16–84 % of a bootstrap over settled columns")
    else:
        style.empty_panel(ax, "no collapsed run in the store" + (
            f": {len(stable)} column(s) stood (stable), at a = " +
            ", ".join(f"{a:g}" for a in sorted({r.param('a') for r in stable})) if stable else ""))
    if stable and done:
        lines.append(r"$\triangledown$ on the axis: columns that stood (stable), at their $a$")
    style.caption(ax, lines)
    ax.set_xlabel(style.A)
    ax.set_ylabel(style.ETA)
    if done:
        ax.legend(loc="upper left", fontsize=7)
    fig.tight_layout()
    return fig, fitted


def fig_runout_vs_phi(runs):
    """Fig. 9. Returns (figure, fit or reason)."""
    fig, ax = plt.subplots(figsize=(6.4, 4.8))
    pts = fits.fragmentation_points(runs)
    styles = style.a_styles([r.param("a") for r, _, _ in pts] or [1])
    groups = {}
    for r, phi, ratio in pts:
        groups.setdefault((float(r.param("a")), float(r.param("bo"))), []).append((phi, ratio))
    for a in sorted({k[0] for k in groups}):
        keys = sorted(k for k in groups if k[0] == a)
        mean = [np.mean(groups[k], axis=0) for k in keys]
        sd = [np.std(groups[k], axis=0, ddof=1) if len(groups[k]) > 1 else np.zeros(2) for k in keys]
        c, m = styles[a]
        ax.errorbar([p[0] for p in mean], [p[1] for p in mean], xerr=[s[0] for s in sd], yerr=[s[1] for s in sd],
                    fmt=m, color=c, ms=5, capsize=2, lw=0.8, label=rf"$a$ = {a:g}")
    phi = np.linspace(0, 1, 200)
    ax.plot(phi, laws.fragmentation_paper(phi), "k-", lw=1.1, label=r"paper: $0.4 + 0.6\,\Phi^{3.2}$")
    if not pts:
        style.note(ax, "no collapsed run with a Bo = 0 reference in the store", loc="upper right")
    fit = fits.fragmentation_law(runs)
    lines = []
    if isinstance(fit, str):
        lines.append(fit)
    else:
        lo = min(p for _, p, _ in pts)
        xf = np.linspace(lo, 1, 150)
        band = fit.band(xf)
        if band is not None:
            ax.fill_between(xf, *band, color="tab:red", alpha=0.18, lw=0)
        ax.plot(xf, fit(xf), color="tab:red", ls="--", lw=1.4,
                label=rf"fit: ${fit.alpha:.2f} + {fit.beta:.2f}\,\Phi^{{{fit.gamma:.2f}}}$")
        lines.append(_fit_text((fit.params, fit.se, fit.boot_sd), [r"$\alpha$", r"$\beta$", r"$\gamma$"],
                               laws.FRAGMENTATION))
        lines.append(f"{fit.points} collapsed runs; band: 16–84 % of a bootstrap over settled columns")
    n_stable = sum(1 for r in runs if r.status == "stable")
    if n_stable:
        lines.append(f"{n_stable} columns that stood (stable) have no $\\Phi$: left out")
    lines.append(r"$\eta_0$: mean $\eta$ of the Bo = 0 runs of the same $a$; bars: sd over seeds")
    style.caption(ax, lines)
    ax.set_xlim(0, 1.03)
    ax.set_xlabel(style.PHI)
    ax.set_ylabel(style.ETA_RATIO)
    ax.legend(loc="upper left", fontsize=7, ncol=2)
    fig.tight_layout()
    return fig, fit


def fig_phi_vs_bo(runs):
    """Phi(Bo) for each a: seed means with sd bars; stable columns marked on the bottom edge."""
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    done = [r for r in runs if r.status == "done"]
    stats_ = grid.seed_stats(done, _value("phi"))
    a_values = sorted({float(r.param("a")) for r in runs if r.status in ("done", "stable")})
    styles = style.a_styles(a_values or [1])
    for a in a_values:
        keys = sorted(k for k in stats_ if k[0] == a)
        if not keys:
            continue
        c, m = styles[a]
        ax.errorbar([k[1] for k in keys], [stats_[k][0] for k in keys],
                    yerr=[stats_[k][1] if stats_[k][2] > 1 else 0 for k in keys], fmt=m + "-", color=c, ms=4.5,
                    capsize=2, lw=0.9, label=rf"$a$ = {a:g}")
    stable = [r for r in runs if r.status == "stable"]
    mark_stable(ax, [r.param("bo") for r in stable], [styles[float(r.param("a"))][0] for r in stable])
    if stable:
        style.note(ax, r"$\triangledown$ on the axis: columns that stood (stable; no $\Phi$)", loc="upper right")
    if not done:
        style.note(ax, "no collapsed run in the store", loc="upper left")
    ax.set_ylim(0, 1.05)
    ax.set_xlabel(style.BO)
    ax.set_ylabel(style.PHI)
    ax.set_title(r"$\Phi(\mathrm{Bo})$ for each aspect ratio (seed means, sd bars)", loc="left")
    if done:
        ax.legend(loc="lower left", fontsize=7, ncol=2)
    fig.tight_layout()
    return fig


def fig_standing(runs):
    """Bo_c(a): every run of the grid at (a, Bo), collapsed or standing, and the bracket of Bo_c for each a.
    Returns (figure, {(a, N): (lo, hi)})."""
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    th = grid.standing_threshold(runs)
    pts = {}
    for r in runs:
        if r.status in ("done", "stable"):
            pts.setdefault(r.status, set()).add((float(r.param("a")), float(r.param("bo"))))
    for status, kw in (("done", dict(marker="o", color="tab:blue", label="collapsed (done)")),
                       ("stable", dict(marker="s", mfc="white", color="tab:red", label="stood (stable)"))):
        if pts.get(status):
            xs, ys = zip(*sorted(pts[status]))
            ax.plot(xs, ys, ls="", ms=6, **kw)
    top = max([b for s in pts.values() for _, b in s] or [100])
    for (a, _n), (lo, hi) in th.items():
        y0 = lo if np.isfinite(lo) else 0.0
        if np.isfinite(hi):
            ax.plot([a, a], [y0, hi], color="k", lw=3, alpha=0.35, solid_capstyle="butt")
        else:
            ax.annotate("", xy=(a, top * 1.12), xytext=(a, y0), arrowprops=dict(arrowstyle="->", color="0.4", lw=1.2))
    ax.plot([], [], color="k", lw=3, alpha=0.35, label=r"$\mathrm{Bo}_c$ lies in the bar (arrow: above the grid)")
    if pts:
        ax.set_xscale("log")
    ax.set_ylim(-3, top * 1.2)
    ax.set_title(r"$\mathrm{Bo}_c(a)$: the Bond number above which columns stand", loc="left")
    ax.set_xlabel(style.A)
    ax.set_ylabel(style.BO)
    if not pts:
        style.empty_panel(ax, "no finished run in the store")
    ax.legend(loc="upper left", fontsize=7)
    fig.tight_layout()
    return fig, th
