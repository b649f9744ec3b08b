"""Look of every figure: mathtext labels with units, colours by Bo and by a, and notes drawn on a figure.

Importing it also puts python/ (the talus reader) on the path, so that figure scripts run from anywhere.
"""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "python"))

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

plt.rcParams.update({
    "font.size": 9, "axes.labelsize": 10, "legend.fontsize": 7.5, "axes.titlesize": 9.5,
    "mathtext.fontset": "dejavusans", "savefig.bbox": "tight", "pdf.fonttype": 42, "svg.fonttype": "none",
    "axes.grid": True, "grid.alpha": 0.3, "legend.frameon": False,
})

ETA = r"runout $\eta = (L_\infty - L_0)/L_0$"
ETA_RATIO = r"$\eta/\eta_0$"
PHI = r"degree of fragmentation $\Phi$"
A = r"aspect ratio $a = H_0/L_0$"
BO = r"Bond number $\mathrm{Bo}$"
T_TFF = r"time $t/\tau_{ff}$"
FRONT = r"front $(x_f - L_0)/(L_\infty - L_0)$"
FINES = r"fine fragments $\epsilon/\epsilon_\infty$"
X_M = r"$x$ [m] (from the left wall)"
Z_M = r"$z$ [m] (above the floor)"
S = r"fragment size $s$ [grains]"
F_S = r"$F(s)$: volume fraction with size $\leq s$"
MARKERS = "os^vD<>pPX*h"

# One look for every figure and the movie, read by colour-blind readers too: sequential maps that stay ordered in
# lightness (viridis for the aspect ratio and the fragment size, cividis for the Bond number and the height at
# release; the fragment map has no grey, so the grey of the grains that did not move stays apart), and for the few lines that are not a sequence the Okabe-Ito palette (Okabe & Ito 2002, "Color Universal
# Design"), which keeps its colours apart under every common colour-vision deficiency.
A_CMAP = "viridis"
BO_CMAP = "cividis"
HEIGHT_CMAP = "cividis"
FRAGMENT_CMAP = "viridis"
OKABE_ITO = ("#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9", "#F0E442", "#000000")
FIT, FIT_LOW, FIT_HIGH = OKABE_ITO[1], OKABE_ITO[0], OKABE_ITO[2]


def cmap(name):
    return plt.get_cmap(name)


def bo_colours(bos):
    """One colour per Bond number, dark (granular) to light (strong), the same in every figure."""
    bos = sorted(set(float(b) for b in bos))
    cm = plt.get_cmap(BO_CMAP)
    return {b: cm(0.9 * i / max(1, len(bos) - 1)) for i, b in enumerate(bos)}


def a_styles(values):
    """One (colour, marker) per aspect ratio."""
    values = sorted(set(float(a) for a in values))
    cmap = plt.get_cmap(A_CMAP)
    return {a: (cmap(0.9 * i / max(1, len(values) - 1)), MARKERS[i % len(MARKERS)]) for i, a in enumerate(values)}


def note(ax, lines, loc="lower right", **kw):
    """Writes what a panel lacks or leaves out on the panel itself (a store without those runs still gets a figure)."""
    if isinstance(lines, str):
        lines = [lines]
    lines = [s for s in lines if s]
    if not lines:
        return
    x, ha = (0.98, "right") if "right" in loc else (0.02, "left")
    y, va = (0.03, "bottom") if "lower" in loc else (0.97, "top")
    ax.text(x, y, "\n".join(lines), transform=ax.transAxes, ha=ha, va=va, fontsize=kw.pop("fontsize", 7),
            color=kw.pop("color", "0.25"), bbox=dict(boxstyle="round,pad=0.3", fc="white", ec="0.7", alpha=0.9), **kw)


def empty_panel(ax, text):
    """A panel with nothing to draw says why."""
    ax.set_xticks([])
    ax.set_yticks([])
    ax.grid(False)
    ax.text(0.5, 0.5, text, transform=ax.transAxes, ha="center", va="center", fontsize=8, color="0.3", wrap=True)


def near(values, target, rel=0.05):
    """The value of `values` nearest to `target` if within `rel` of it, else None."""
    values = [v for v in values if np.isfinite(v)]
    if not values:
        return None
    best = min(values, key=lambda v: abs(v - target))
    return best if abs(best - target) <= rel * max(abs(target), 1e-12) else None


def pm(value, err, digits=2):
    """'1.23 ± 0.04', or '1.23' when the error is unknown."""
    if not np.isfinite(value):
        return "–"
    if err is None or not np.isfinite(err):
        return f"{value:.{digits}f}"
    if err > 0:  # enough digits to show the error's first significant one
        digits = int(min(5, max(digits, 1 - np.floor(np.log10(err)))))
    return f"{value:.{digits}f} ± {err:.{digits}f}"


def caption(ax, lines, fontsize=7):
    """Lines under the axes (below the x label), where they cannot cover a point: fitted numbers, what is left out."""
    lines = [s for s in ([lines] if isinstance(lines, str) else lines) if s]
    if not lines:
        return
    ax.annotate("\n".join(lines), xy=(0, 0), xycoords="axes fraction", xytext=(0, -34), textcoords="offset points",
                ha="left", va="top", fontsize=fontsize, color="0.2")


def run_label(run):
    """'Bo = 30, a = 2.74' in mathtext, for the title of a one-run figure."""
    return rf"$\mathrm{{Bo}} = {run.param('bo'):g}$, $a = {run.scalar('a'):.2f}$ (run {run.run_id})"
