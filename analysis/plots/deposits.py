"""Deposits (paper Figs. 6 and 7): grains drawn with their true radii, coloured by their height at release or by
the size of their fragment on a log hue (grains displaced by less than displaced_ratio R0 in grey). The maps are style.py's, the movie's too."""
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.collections import EllipseCollection
from matplotlib.colors import LogNorm, Normalize

import style


def draw_grains(ax, x, z, r, colours):
    coll = EllipseCollection(2 * r, 2 * r, np.zeros_like(r), units="xy", offsets=np.column_stack([x, z]),
                             offset_transform=ax.transData, facecolors=colours, edgecolors="none",
                             rasterized=True)  # 10 000 vector discs make a 5 MiB PDF; axes and text stay vector
    ax.add_collection(coll)
    ax.set_aspect("equal")
    ax.grid(False)
    ax.axhline(0, color="k", lw=0.8)
    ax.axvline(0, color="k", lw=0.8)


def _extent(run):
    """(x max, z max) of a deposit, its front L_inf included."""
    d = run.deposit
    x = float(np.max(d["x"] + d["radius"]))
    L_inf = run.scalar("L_inf")
    if run.status == "done" and np.isfinite(L_inf):
        x = max(x, L_inf)
    return x, float(np.max(d["z"] + d["radius"]))


def _height_colours(run, norm, cmap):
    return cmap(norm(run.deposit["z0"]))


def _fragment_colours(run, norm, cmap):
    d = run.deposit
    c = cmap(norm(np.maximum(d["fragment_size"], 1)))
    c[d["displaced"] == 0] = (0.62, 0.62, 0.62, 1.0)
    return c


def _title(run):
    phi = run.scalar("phi")
    text = rf"$\mathrm{{Bo}} = {run.param('bo'):g}$, $a = {run.scalar('a'):.2f}$"
    if np.isfinite(phi):
        text += rf", $\Phi = {phi:.2f}$"
    return text + (" — stood (status stable)" if run.status == "stable" else "")


def deposit_panels(runs, colour_by, missing=()):
    """One panel per run, stacked on one x scale, each as tall as its deposit (equal aspect), coloured by
    'height' (z0) or 'fragments'. `missing` lists the Bond numbers asked for but absent, said on the figure."""
    ext = [_extent(r) for r in runs]
    pad = 1.5
    xmax = max(e[0] for e in ext) + pad
    heights = [e[1] + pad for e in ext]
    width = 10.0
    axes_w = width * 0.86
    fig_h = axes_w * sum(h + pad / 2 for h in heights) / (xmax + pad) + 0.55 * len(runs) + 0.8
    fig, axes = plt.subplots(len(runs), 1, figsize=(width, min(max(fig_h, 2.5), 14)), sharex=True, squeeze=False,
                             gridspec_kw=dict(height_ratios=heights), layout="constrained")
    axes = axes[:, 0]
    if colour_by == "height":
        norm = Normalize(vmin=0, vmax=max(r.scalar("H0") for r in runs))
        cmap, colours, clabel = plt.get_cmap(style.HEIGHT_CMAP), _height_colours, r"height at release $z_0$ [m]"
    else:
        n = max(int(r.param("particles", len(r.deposit["x"]))) for r in runs)
        norm = LogNorm(vmin=1, vmax=max(2, n))
        cmap, colours, clabel = plt.get_cmap(style.FRAGMENT_CMAP), _fragment_colours, r"fragment size $s$ [grains]; grey: not displaced"
    for ax, r, h in zip(axes, runs, heights):
        d = r.deposit
        draw_grains(ax, d["x"], d["z"], d["radius"], colours(r, norm, cmap))
        ax.set_xlim(-pad, xmax)
        ax.set_ylim(-pad / 2, h)
        L_inf = r.scalar("L_inf")
        if np.isfinite(L_inf) and r.status == "done":
            ax.axvline(L_inf, color="k", ls="--", lw=0.7)
            ax.text(L_inf, h, r" $L_\infty$", va="top", fontsize=7)
        ax.set_title(_title(r), loc="left")
        ax.set_ylabel(r"$z$ [m]")
    axes[-1].set_xlabel(style.X_M)
    fig.colorbar(plt.cm.ScalarMappable(norm=norm, cmap=cmap), ax=list(axes), label=clabel, fraction=0.025, pad=0.01,
                 aspect=30)
    if missing:
        fig.suptitle("not in the store: " + ", ".join(rf"Bo = {b:g}" for b in missing), x=0.01, ha="left",
                     fontsize=8, color="0.3")
    return fig


def deposit_figure(run, colour_by):
    """The deposit of one run (make figures)."""
    return deposit_panels([run], colour_by)
