"""Cumulative grain-size curves F(s) of the deposit's displaced grains (paper Fig. 8), as step functions out to
s = N, the area under the strongest collapsed column's curve shaded (the paper's A of Phi = A/A0)."""
import matplotlib.pyplot as plt
import numpy as np

import style


def _steps(run):
    s, F = run.grain["s"], run.grain["F"]
    n = int(run.param("particles", np.max(s)))
    return np.concatenate([[1.0], s, [max(n, s[-1])]]), np.concatenate([[0.0], F, [1.0]])


def fig_grain_size(runs, title):
    fig, ax = plt.subplots(figsize=(8.0, 4.4))
    with_curve = [r for r in runs if r.status == "done" and r.grain.size("s") > 0]
    colours = style.bo_colours([r.param("bo") for r in runs] or [0])
    by_bo = {}
    for r in with_curve:
        by_bo.setdefault(float(r.param("bo")), []).append(r)
    for bo, rs in sorted(by_bo.items()):
        phis = [r.scalar("phi") for r in rs]
        phi = f"{phis[0]:.2f}" if len(rs) == 1 else f"{min(phis):.2f}–{max(phis):.2f} ({len(rs)} runs)"
        for i, r in enumerate(rs):  # one legend entry per Bo
            xs, ys = _steps(r)
            ax.step(xs, ys, where="post", color=colours[bo], lw=1.2 if len(rs) == 1 else 0.7,
                    label=rf"Bo = {bo:g}, $\Phi$ = {phi}" if i == 0 else None)
    if with_curve:
        strongest = max(with_curve, key=lambda r: r.param("bo"))
        xs, ys = _steps(strongest)
        ax.fill_between(xs, ys, step="post", color="0.6", alpha=0.25, lw=0,
                        label=rf"$A$ (Bo = {strongest.param('bo'):g})")
        ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1), borderaxespad=0)   # beside the axes: off every curve
    else:
        style.empty_panel(ax, "no collapsed run with a grain-size curve in the store")
    stood = sorted({r.param("bo") for r in runs if r.status == "stable"})
    style.note(ax, "stood (stable), no curve: Bo = " + ", ".join(f"{b:g}" for b in stood) if stood else "",
               loc="upper left")
    if with_curve:
        ax.set_xscale("log")
    ax.set_ylim(0, 1.02)
    ax.set_xlabel(style.S)
    ax.set_ylabel(style.F_S)
    ax.set_title(title, loc="left")
    fig.tight_layout()
    return fig
