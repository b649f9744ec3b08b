#!/usr/bin/python3
"""Figures of a Talus run or campaign store, after Langlois et al. (2015).

    /usr/bin/python3 analysis/plots/figures.py --run RUN.h5     --out DIR
    /usr/bin/python3 analysis/plots/figures.py --store STORE.h5 --out DIR [--run-id ID ...]

Per run (every finished run of the file, or those named by --run-id):
    <id>_fig6_stratigraphy.png  deposit coloured by the height at release z0 (paper Fig. 6)
    <id>_fig7_fragments.png     deposit coloured by fragment size, log hue; not displaced in grey (Fig. 7)
    <id>_fig3_front.png         (x_f - L0)/(L_inf - L0) against t/tau_ff, linear and log time (Fig. 3)
    <id>_fig5_fines.png         eps/eps_inf against t/tau_ff, log-log, guides t^2.7 and t^0.2 (Fig. 5)
For the file:
    fig8_grain_size.png         cumulative grain-size curves F(s) of all runs (Fig. 8)
For a store also:
    fig4_runout_vs_a.png        eta against a with the paper's eta0(a) (Fig. 4, eq. 8)
    fig9_runout_vs_phi.png      eta/eta0 against Phi with the paper's fit 0.4 + 0.6 Phi^3.2 (Fig. 9, eq. 10)
Definitions: docs/measurements.md.
"""
import argparse
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import EllipseCollection  # noqa: E402
from matplotlib.colors import LogNorm, Normalize  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from talus_h5 import read_runs  # noqa: E402

FINISHED = ("done", "stable")


def eta0_paper(a):
    """Paper eq. 8: runout of the granular column."""
    a = np.asarray(a, dtype=float)
    return np.where(a <= 3, 2.5 * a, 3.6 * a ** 0.7)


def fragmentation_paper(phi):
    """Paper eq. 10 / Fig. 9: eta/eta0 = 0.4 + 0.6 Phi^3.2."""
    return 0.4 + 0.6 * np.asarray(phi, dtype=float) ** 3.2


def draw_grains(ax, x, z, r, colours):
    """Circles with their true radii (data units), equal aspect."""
    coll = EllipseCollection(2 * r, 2 * r, np.zeros_like(r), units="xy", offsets=np.column_stack([x, z]),
                             offset_transform=ax.transData, facecolors=colours, edgecolors="none")
    ax.add_collection(coll)
    pad = 2 * float(np.max(r))
    ax.set_xlim(min(0.0, float(np.min(x - r))) - pad, float(np.max(x + r)) + pad)
    ax.set_ylim(min(0.0, float(np.min(z - r))) - pad, float(np.max(z + r)) + pad)
    ax.set_aspect("equal")
    ax.axhline(0, color="k", lw=0.8)
    ax.axvline(0, color="k", lw=0.8)
    ax.set_xlabel("x [m] (from the left wall)")
    ax.set_ylabel("z [m] (above the floor)")


def mark_front(ax, run):
    """The front L_inf of the main mass: grains beyond it left the main mass."""
    L_inf = run.scalar("L_inf")
    if np.isfinite(L_inf):
        ax.axvline(L_inf, color="k", ls="--", lw=0.8)
        ax.text(L_inf, ax.get_ylim()[1], " L_inf", va="top", ha="left", fontsize=8)


def deposit_figsize(run):
    d = run.deposit
    w = float(np.max(d["x"] + d["radius"])) + 2
    h = float(np.max(d["z"] + d["radius"])) + 2
    return (12, max(2.5, min(8, 12 * h / w + 1.2)))


def fig_stratigraphy(run, out):
    d = run.deposit
    fig, ax = plt.subplots(figsize=deposit_figsize(run))
    norm = Normalize(vmin=0, vmax=max(run.scalar("H0"), float(np.nanmax(d["z0"]))))
    cmap = plt.get_cmap("viridis")
    draw_grains(ax, d["x"], d["z"], d["radius"], cmap(norm(d["z0"])))
    fig.colorbar(plt.cm.ScalarMappable(norm=norm, cmap=cmap), ax=ax, label="z0 at release [m]", fraction=0.03, pad=0.01)
    mark_front(ax, run)
    ax.set_title(f"Deposit, coloured by initial height ({run.label})")
    fig.tight_layout()
    fig.savefig(out, dpi=150, bbox_inches="tight")
    plt.close(fig)


def fig_fragments(run, out):
    d = run.deposit
    n = len(d["x"])
    fig, ax = plt.subplots(figsize=deposit_figsize(run))
    norm = LogNorm(vmin=1, vmax=max(2, n))
    cmap = plt.get_cmap("turbo")
    colours = cmap(norm(np.maximum(d["fragment_size"], 1)))
    colours[d["displaced"] == 0] = (0.6, 0.6, 0.6, 1.0)
    draw_grains(ax, d["x"], d["z"], d["radius"], colours)
    fig.colorbar(plt.cm.ScalarMappable(norm=norm, cmap=cmap), ax=ax, label="fragment size s", fraction=0.03, pad=0.01)
    mark_front(ax, run)
    ax.set_title(f"Deposit, coloured by fragment size, log scale; grey: displaced < "
                 f"{run.param('displaced_ratio', 10):g} R0 ({run.label})")
    fig.tight_layout()
    fig.savefig(out, dpi=150, bbox_inches="tight")
    plt.close(fig)


def fig_front(run, out):
    s = run.series
    L0, L_inf, tff = run.scalar("L0"), run.scalar("L_inf"), run.scalar("tau_ff")
    if not (L_inf - L0 > 0) or not (tff > 0) or len(s.get("t", [])) == 0:
        return False
    t = s["t"] / tff
    y = (s["front"] - L0) / (L_inf - L0)
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4))
    a1.plot(t, y)
    a1.set_xlabel("t / tau_ff")
    a1.set_ylabel("(x_f - L0) / (L_inf - L0)")
    pos = t > 0
    a2.semilogx(t[pos], y[pos])
    a2.set_xlabel("t / tau_ff (log)")
    for ax in (a1, a2):
        ax.axhline(1, color="grey", lw=0.6, ls=":")
        ax.grid(alpha=0.3)
    fig.suptitle(f"Front of the main mass ({run.label})")
    fig.tight_layout()
    fig.savefig(out, dpi=150, bbox_inches="tight")
    plt.close(fig)
    return True


def fig_fines(run, out):
    s = run.series
    eps_inf, tff = run.scalar("eps_inf"), run.scalar("tau_ff")
    if not (eps_inf > 0) or not (tff > 0) or len(s.get("t", [])) == 0:
        return False
    t = s["t"] / tff
    y = s["eps"] / eps_inf
    keep = (t > 0) & (y > 0)
    if not np.any(keep):
        return False
    fig, ax = plt.subplots(figsize=(6, 4.5))
    ax.loglog(t[keep], y[keep], label="eps / eps_inf")
    # Guides: both pass through the curve at t1 = 2 tau_ff (the paper's end of phase 1).
    t1 = 2.0
    y1 = float(np.interp(t1, t[keep], y[keep])) if t[keep][0] <= t1 <= t[keep][-1] else 0.8
    tl = np.logspace(np.log10(max(t[keep][0], t1 / 20)), np.log10(t1), 20)
    th = np.logspace(np.log10(t1), np.log10(max(t[keep][-1], 2 * t1)), 20)
    ax.loglog(tl, y1 * (tl / t1) ** 2.7, "k--", lw=1, label="t^2.7")
    ax.loglog(th, y1 * (th / t1) ** 0.2, "k:", lw=1, label="t^0.2")
    ax.set_xlabel("t / tau_ff")
    ax.set_ylabel("eps / eps_inf")
    ax.set_title(f"Fine fragments ({run.label})")
    ax.legend()
    ax.grid(alpha=0.3, which="both")
    fig.tight_layout()
    fig.savefig(out, dpi=150, bbox_inches="tight")
    plt.close(fig)
    return True


def fig_grain_sizes(runs, out):
    curves = [r for r in runs if len(r.grain.get("s", [])) > 0]
    if not curves:
        return False
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for r in sorted(curves, key=lambda r: (r.param("bo"), r.scalar("a"))):
        s, F = r.grain["s"], r.grain["F"]
        n = int(r.param("particles", np.max(s)))
        # F is a step function (volume fraction with size <= s), drawn as one, out to s = N.
        xs = np.concatenate([[1.0], s, [max(n, s[-1])]])
        ys = np.concatenate([[0.0], F, [1.0]])
        ax.step(xs, ys, where="post", label=f"{r.label}, Phi={r.scalar('phi'):.2f}")
    ax.set_xscale("log")
    ax.set_ylim(0, 1.02)
    ax.set_xlabel("fragment size s [particles]")
    ax.set_ylabel("F(s): volume fraction with size <= s")
    ax.set_title("Cumulative grain size of the deposit (displaced particles)")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(out, dpi=150, bbox_inches="tight")
    plt.close(fig)
    return True


def bo_colours(runs):
    bos = sorted({r.param("bo") for r in runs})
    cmap = plt.get_cmap("plasma")
    return {b: cmap(i / max(1, len(bos) - 1) * 0.85) for i, b in enumerate(bos)}


def fig_runout_vs_a(runs, out):
    ok = [r for r in runs if r.status in FINISHED and r.scalar("eta") > 0 and r.scalar("a") > 0]
    if not ok:
        return False
    colours = bo_colours(ok)
    fig, ax = plt.subplots(figsize=(6, 4.5))
    for bo, c in colours.items():
        sel = [r for r in ok if r.param("bo") == bo]
        ax.loglog([r.scalar("a") for r in sel], [r.scalar("eta") for r in sel], "o", color=c, label=f"Bo={bo:g}")
    a = np.logspace(np.log10(min(r.scalar("a") for r in ok) / 1.5), np.log10(max(r.scalar("a") for r in ok) * 1.5), 100)
    ax.loglog(a, eta0_paper(a), "k-", lw=1, label="paper: 2.5a, 3.6a^0.7")
    ax.set_xlabel("a = H0/L0")
    ax.set_ylabel("eta = (L_inf - L0)/L0")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out, dpi=150, bbox_inches="tight")
    plt.close(fig)
    return True


def fig_runout_vs_phi(runs, out):
    """eta/eta0, eta0 = mean eta of the Bo = 0 runs with the same N and target a (as study/summary.cpp);
    with no such reference at all, the paper's eta0(a) of the measured a (said on the axis)."""
    ok = [r for r in runs if r.status in FINISHED and np.isfinite(r.scalar("phi")) and np.isfinite(r.scalar("eta"))]
    if not ok:
        return False
    ref = {}
    for r in ok:
        if r.param("bo") == 0:
            ref.setdefault((r.param("particles"), r.param("a")), []).append(r.scalar("eta"))
    use_paper = not ref
    points = []
    for r in ok:
        if use_paper:
            eta0 = float(eta0_paper(r.scalar("a")))
        else:
            key = (r.param("particles"), r.param("a"))
            if key not in ref:
                continue
            eta0 = float(np.mean(ref[key]))
        points.append((r, r.scalar("phi"), r.scalar("eta") / eta0))
    if not points:
        return False
    fig, ax = plt.subplots(figsize=(6, 4.5))
    targets = sorted({r.param("a") for r, _, _ in points})
    markers = "os^vD<>pPX*"
    for i, a in enumerate(targets):
        sel = [(p, y) for r, p, y in points if r.param("a") == a]
        ax.plot([p for p, _ in sel], [y for _, y in sel], markers[i % len(markers)], label=f"a={a:g}")
    phi = np.linspace(0, 1, 200)
    ax.plot(phi, fragmentation_paper(phi), "k-", lw=1, label="paper: 0.4 + 0.6 Phi^3.2")
    ax.set_xlim(0, 1.02)
    ax.set_xlabel("Phi (degree of fragmentation)")
    ax.set_ylabel("eta / eta0" + (" (eta0 from the paper's law)" if use_paper else " (eta0: Bo = 0 runs)"))
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out, dpi=150, bbox_inches="tight")
    plt.close(fig)
    return True


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    src = ap.add_mutually_exclusive_group(required=True)
    src.add_argument("--run", help="a run file (talus simulate --out)")
    src.add_argument("--store", help="a campaign store")
    ap.add_argument("--out", required=True, help="directory for the figures")
    ap.add_argument("--run-id", action="append", default=[], help="per-run figures only for these runs")
    args = ap.parse_args(argv)

    path = args.run or args.store
    runs = read_runs(path)
    os.makedirs(args.out, exist_ok=True)
    written = []

    def save(name, fn, *a):
        target = os.path.join(args.out, name)
        if fn(*a, target) is not False:
            written.append(target)

    for r in runs:
        if args.run_id and r.run_id not in args.run_id:
            continue
        if r.status not in FINISHED:
            print(f"figures: run {r.run_id} is {r.status or 'unknown'} ({r.failure or r.outcome}): no per-run figures")
            continue
        if r.has_deposit:
            save(f"{r.run_id}_fig6_stratigraphy.png", fig_stratigraphy, r)
            save(f"{r.run_id}_fig7_fragments.png", fig_fragments, r)
        save(f"{r.run_id}_fig3_front.png", fig_front, r)
        save(f"{r.run_id}_fig5_fines.png", fig_fines, r)
    save("fig8_grain_size.png", fig_grain_sizes, [r for r in runs if r.status in FINISHED])
    if args.store:
        save("fig4_runout_vs_a.png", fig_runout_vs_a, runs)
        save("fig9_runout_vs_phi.png", fig_runout_vs_phi, runs)
    for w in written:
        print(w)
    if not written:
        print("figures: nothing to draw", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
