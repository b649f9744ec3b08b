"""Runout and fragmentation across the grid: eta(a) (paper Fig. 4), eta/eta0(Phi) (Fig. 9), Phi(Bo) for each a,
and the Bond number above which columns stand, Bo_c(a). Points are seed means with bars of the seeds' sample
sd; the campaign's fits (python/talus/fits.py) are drawn with their bootstrap bands beside the paper's laws."""
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.transforms import blended_transform_factory

import style
import paper_fits
from talus import fits, grid, laws


def _value(name):
    return lambda r: r.scalar(name)


def mark_stable(ax, items):
    """Stable columns: open markers in a strip above the bottom edge at their x, off the data axis (a log axis
    stays that of the collapsed runs). items: [(x, colour, marker)]; several at one x are stacked upward in the
    order given, so each one shows. Returns the strip's height in axes fraction."""
    tr = blended_transform_factory(ax.transData, ax.transAxes)
    count = {}
    for x, c, m in items:
        i = count.get(x, 0)
        count[x] = i + 1
        ax.plot([x], [0.025 + 0.04 * i], marker=m, color=c, mfc="white", mew=1.2, ms=6, transform=tr,
                clip_on=False, ls="")
    return 0.025 + 0.04 * max(count.values(), default=0)


def _one_per_point(runs, key):
    """One run per grid point, in the key's order: the seeds that stood at one (a, Bo) are one marker."""
    out = {}
    for r in sorted(runs, key=key):
        out.setdefault(key(r), r)
    return list(out.values())


def _stood_text(stable, key, other, fmt_key, fmt_other):
    """'stood: a = 0.43 at Bo = 30, 50; ...' grouped by key."""
    groups = {}
    for r in stable:
        groups.setdefault(key(r), set()).add(other(r))
    return "; ".join(f"{fmt_key(k)} at " + ", ".join(fmt_other(v) for v in sorted(vs)) for k, vs in sorted(groups.items()))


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
        stable = _one_per_point(stable, lambda r: (float(r.param("a")), float(r.param("bo"))))
        mark_stable(ax, [(r.scalar("a"), colours[float(r.param("bo"))], "v") for r in stable])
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
            ax.fill_between(xa, *band, color=style.FIT_LOW, alpha=0.18, lw=0)
            ax.plot(xa, f(xa), color=style.FIT_LOW, lw=1.4, ls="--",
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
        ax.set_ylim(bottom=min(r.scalar("eta") for r in done) / 4)   # the strip of stood columns under the points
        lines.append(r"$\triangledown$ above the axis, coloured by Bo and stacked upward with it: columns that stood "
                     r"(stable), at their $a$")
        lines.append("stood: " + _stood_text(stable, lambda r: float(r.param("a")), lambda r: float(r.param("bo")),
                                             lambda k: f"a = {k:g}", lambda v: f"Bo {v:g}"))
    style.caption(ax, lines)
    ax.set_xlabel(style.A)
    ax.set_ylabel(style.ETA)
    if done:
        ax.legend(loc="upper left", fontsize=7)
    fig.tight_layout()
    return fig, fitted


def fig_runout_vs_phi(runs, variants=None):
    """Fig. 9, with the law's dependence on a. Left: eta/eta0 against Phi for every a, the fit over every a
    (band), the fits per branch (a <= 3.2, a >= 8, each over its own Phi range, bands) and eq. 10. Right: the
    residual of the fit over every a against the measured a, with gamma = gamma1 a^delta's fitted numbers.
    `variants` is paper_fits.variants(runs) (computed here if not given). Returns (figure, the common fit or
    the reason it has none)."""
    variants = paper_fits.variants(runs) if variants is None else variants
    fig, (ax, axr) = plt.subplots(1, 2, figsize=(12.5, 6.4), gridspec_kw=dict(width_ratios=[1.35, 1]))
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
    common = variants["every a (reported)"].fit
    lines = []
    for name, colour, ls in (("every a (reported)", style.FIT, "--"), ("a <= 3.2", style.FIT_LOW, "-."),
                             ("a >= 8", style.FIT_HIGH, ":")):
        v = variants[name]
        f = v.fit
        if isinstance(f, str):
            lines.append(f"{name}: {f}")
            continue
        p, *_ = paper_fits.points(runs, v.eta0, v.with_bo0, v.a_range)
        xf = np.linspace(p.min(), 1, 150)       # over its own points' range only
        few = v.columns < paper_fits.MIN_BOOT_COLUMNS   # a bootstrap of two columns draws three data sets
        band = None if few else f.band(xf)      # no band where the bootstrap says nothing
        if band is not None:
            ax.fill_between(xf, *band, color=colour, alpha=0.15, lw=0)
        label = "every $a$" if name.startswith("every") else name.replace("<=", r"$\leq$").replace(">=", r"$\geq$")
        ax.plot(xf, f(xf), color=colour, ls=ls, lw=1.5,
                label=rf"fit, {label}: ${f.alpha:.2f} + {f.beta:.2f}\,\Phi^{{{f.gamma:.2f}}}$")
        err = np.full(3, np.nan) if few else f.boot_sd
        lines.append(rf"{label}: " + _fit_text((f.params, f.se, err), [r"$\alpha$", r"$\beta$", r"$\gamma$"],
                                                laws.FRAGMENTATION) + f" ({f.points} runs, {v.columns} columns"
                     + ("; se: too few columns to bootstrap)" if few else ")"))
    if not isinstance(common, str):
        lines.append("bands: 16–84 % of a bootstrap over settled columns; each fit drawn over its own range of $\\Phi$")
    n_stable = sum(1 for r in runs if r.status == "stable")
    if n_stable:
        lines.append(f"{n_stable} runs that stood (stable) have no $\\Phi$: left out")
    lines.append(r"$\eta_0$: mean $\eta$ of the Bo = 0 runs of the same $a$; bars: sd over seeds")
    ax.set_xlim(0, 1.03)
    ax.set_xlabel(style.PHI)
    ax.set_ylabel(style.ETA_RATIO)
    ax.legend(loc="upper left", fontsize=6.5, ncol=2)

    # the residual of the common fit against a: a law of Phi alone leaves no trend in a
    axr.axhline(0, color="0.4", lw=0.8)
    rl = []
    if not isinstance(common, str):
        bos = style.bo_colours([r.param("bo") for r, _, _ in pts])
        for r, ph, ratio in pts:
            if r.param("bo") == 0:
                continue
            axr.plot(r.scalar("a"), ratio - common(ph), "o", ms=4, color=bos[float(r.param("bo"))], alpha=0.85)
        for bo, c in bos.items():
            if bo > 0:
                axr.plot([], [], "o", ms=4, color=c, label=rf"Bo = {bo:g}")
        axr.set_xscale("log")
        axr.legend(loc="upper right", fontsize=6.5, ncol=2)
        g = variants["gamma = gamma1 a^delta"].fit
        if not isinstance(g, str):
            sd = g.boot_sd
            rl.append(rf"with a term in $a$: $\gamma = \gamma_1 a^\delta$, $\gamma_1$ = {style.pm(g.params[2], sd[2])}, "
                      rf"$\delta$ = {style.pm(g.params[3], sd[3])}")
            rl.append(rf"(bootstrap sd; least-squares se of $\delta$: {g.se[3]:.3f}); rms {g.rms:.3f} against "
                      rf"{common.rms:.3f} for $\gamma$ alone")
        rl.append("Bo = 0 runs (at the fit's end point) left out of this panel")
    else:
        style.empty_panel(axr, "no fit over every a")
    axr.set_xlabel(r"measured aspect ratio $a$")
    axr.set_ylabel(r"$\eta/\eta_0$ − fit over every $a$")
    axr.set_title("the law's dependence on $a$: the common fit's residual", loc="left")
    # the fitted numbers under the two panels, across the figure's width, where they cover nothing
    fig.text(0.01, 0.01, "\n".join(lines), fontsize=7, color="0.2", va="bottom")
    fig.text(0.62, 0.01, "\n".join(rl), fontsize=7, color="0.2", va="bottom")
    fig.tight_layout(rect=(0, 0.03 + 0.028 * max(len(lines), len(rl)), 1, 1))
    return fig, common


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
    uniq = _one_per_point(stable, lambda r: (float(r.param("bo")), float(r.param("a"))))
    mark_stable(ax, [(r.param("bo"), *styles[float(r.param("a"))]) for r in uniq])
    if stable:
        style.caption(ax, ["open markers above the axis, in the marker and colour of their a and stacked upward "
                           "with it: columns that stood (stable; no $\\Phi$)",
                           "stood: " + _stood_text(uniq, lambda r: float(r.param("a")), lambda r: float(r.param("bo")),
                                                   lambda k: f"a = {k:g}", lambda v: f"Bo {v:g}")])
    if not done:
        style.note(ax, "no collapsed run in the store", loc="upper left")
    ax.set_ylim(-0.02 if not stable else -0.2, 1.05)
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
    for status, kw in (("done", dict(marker="o", color=style.OKABE_ITO[0], label="collapsed (done)")),
                       ("stable", dict(marker="s", mfc="white", color=style.OKABE_ITO[1], label="stood (stable)"))):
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
