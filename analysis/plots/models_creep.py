"""The creep of columns under a model choice (docs/models.md): for every finished run of one or more stores, the
front, the displaced volume and the broken bonds against t/tau_ff, the quiet period before failure, and a table.

    /usr/bin/python3 analysis/plots/models_creep.py results/models-creep.h5 [more stores] --out docs/models [--force]
    /usr/bin/python3 analysis/plots/models_creep.py results/models-variants.h5 --name variants --out docs/models

Per run it reports, from the run file's series (docs/store.md):
- the front's drift over the quiet period (from 2 tau_ff, after the release's first adjustment, to the failure
  or to the end), in m per tau_ff;
- t_s, the first time the displaced volume reaches 2 % (docs/stop_rule.md: the collapse criterion), or none;
- t_s * dt_factor, which stays about constant across time steps if the delay is a creep that runs on the step;
- the bonds broken by 1 tau_ff and by the end;
- t_60, the first time the front has covered 60 % of its whole advance (the paper's Fig. 3b: "after only a few
  percent of the total collapse duration, the runout has reached about 60% of its final value").
Per model (tangential law, friction cap, release) it brackets the standing edge Bo_c: (the largest Bo that
collapsed, the smallest that did not], over the model's finished runs, and it lists the failed runs with
their reason. It writes NAME.png/.pdf and NAME-table.md into --out (NAME: --name, default creep), and prints
the table.
"""
import argparse
import math

import numpy as np

import style  # noqa: F401  (puts python/ on the path; the figures' look)
import matplotlib.pyplot as plt
from output import Output, run_main
import talus

COLLAPSE_DISPLACED = 0.02   # docs/stop_rule.md: a column that displaced 2 % of its volume collapsed
QUIET_FROM_TFF = 2.0        # the release's first adjustment is over by then in every run seen (docs/models.md)
LAWS = ("spring", "paper")  # tangential_law's words; the store keeps the index (docs/campaigns.md)
CAPS = ("contact", "net")    # friction_cap's
RELEASES = ("at_bonding", "after_rest")  # release's


def model(run):
    """(tangential law, friction cap, release) of a run, in the campaign file's words."""
    return (LAWS[int(run.params.get("tangential_law", 0))], CAPS[int(run.params.get("friction_cap", 0))],
            RELEASES[int(run.params.get("release", 0))])


def sigma_ratio(bo, h0, r0=0.5):
    """sigma_T/sigma_max = (5/3) Bo R0 / H0 (docs/measurements.md)."""
    return 5.0 / 3.0 * bo * r0 / h0


def measure(run):
    """One run's creep figures, as a dict, from its series."""
    s = run.series
    tff = run.scalars["tau_ff"]
    t = np.asarray(s["t"]) / tff
    front = np.asarray(s["front"])
    disp = np.asarray(s["displaced"])
    intact = np.asarray(s["bonds_intact"])
    made = run.scalars["bonds_made"]
    crossed = np.nonzero(disp >= COLLAPSE_DISPLACED)[0]
    t_s = float(t[crossed[0]]) if len(crossed) else math.nan
    end_quiet = t_s if len(crossed) else float(t[-1])
    q = (t >= QUIET_FROM_TFF) & (t <= end_quiet)
    # a quiet period shorter than one tau_ff (a column that fails during its first adjustment) has no drift
    long_enough = end_quiet >= QUIET_FROM_TFF + 1.0 and q.sum() >= 3
    drift = float(np.polyfit(t[q], front[q], 1)[0]) if long_enough else math.nan
    at1 = intact[np.searchsorted(t, 1.0)] if t[-1] >= 1.0 else intact[-1]
    dt_factor = run.param("dt_factor")
    advance = front - front[0]
    t_60 = float(t[np.nonzero(advance >= 0.6 * advance[-1])[0][0]]) if advance[-1] > 0 else math.nan
    return {
        "run": run.run_id[:12], **dict(zip(("law", "cap", "release"), model(run))),
        "bo": run.param("bo"), "a": run.param("a"), "dt_factor": dt_factor,
        "sigma": sigma_ratio(run.param("bo"), run.scalars["H0"]),
        "t_end": float(t[-1]), "drift": drift, "t_s": t_s, "t_s_dt": t_s * dt_factor, "t_60": t_60,
        "broken_1": int(made - at1), "broken_end": int(made - intact[-1]),
        "displaced_end": float(disp[-1]), "eta": run.scalars["eta"], "phi": run.scalars["phi"],
        "status": run.status, "ended_by": run.ended_by, "series": (t, front, disp, made - intact),
    }


def table(rows):
    head = ("| run | law | cap | Bo | σ_T/σ_max | dt_factor | held to [τff] | front drift, quiet [m/τff] | t_s [τff] "
            "| t_s·dt_factor | t_60 [τff] | bonds broken by 1 τff / end | displaced at end | η | Φ | status |\n"
            "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n")

    def f(v, fmt):
        return "–" if isinstance(v, float) and math.isnan(v) else format(v, fmt)
    lines = [f"| {r['run']} | {r['law']} | {r['cap']} | {r['bo']:g} | {r['sigma']:.2f} | {r['dt_factor']:g} | {r['t_end']:.0f} "
             f"| {f(r['drift'], '.4f')} | {f(r['t_s'], '.1f')} | {f(r['t_s_dt'], '.3f')} | {f(r['t_60'], '.1f')} "
             f"| {r['broken_1']} / {r['broken_end']} | {r['displaced_end']:.3f} | {r['eta']:.3f} "
             f"| {r['phi']:.3f} | {r['status']} |" for r in rows]
    return head + "\n".join(lines) + "\n"


def collapsed(r):
    """The collapse criterion of docs/stop_rule.md, on the run's own series: 2 % of the volume displaced."""
    return not math.isnan(r["t_s"])


def brackets(rows):
    """{(law, cap, release, dt_factor): (largest Bo that collapsed or None, smallest Bo that did not or None)}."""
    out = {}
    for r in rows:
        key = (r["law"], r["cap"], r["release"], r["dt_factor"])
        lo, hi = out.get(key, (None, None))
        if collapsed(r):
            lo = r["bo"] if lo is None else max(lo, r["bo"])
        else:
            hi = r["bo"] if hi is None else min(hi, r["bo"])
        out[key] = (lo, hi)
    return out


def bracket_lines(rows, failed):
    lines = ["", "| law | cap | release | dt_factor | Bo_c in | runs |", "|---|---|---|---|---|---|"]
    for key, (lo, hi) in sorted(brackets(rows).items()):
        n = sum(1 for r in rows if (r["law"], r["cap"], r["release"], r["dt_factor"]) == key)
        if hi is None:
            span = f"> {lo:g} (none stood)"
        elif lo is None:
            span = f"≤ {hi:g} (none collapsed)"
        else:
            span = f"({lo:g}, {hi:g}]"
        if lo is not None and hi is not None and lo > hi:
            span += " (not monotonic in Bo)"
        lines.append(f"| {key[0]} | {key[1]} | {key[2]} | {key[3]:g} | {span} | {n} |")
    for run, m, bo, why in failed:
        lines.append(f"\nFailed: {run} ({', '.join(m)}, Bo {bo:g}): {why}")
    return "\n".join(lines) + "\n"


def figure(rows):
    fig, ax = plt.subplots(3, 1, figsize=(8.5, 7.5), sharex=True)
    # one colour a model and one line style a Bo where several models share the figure; else a colour a run
    models = sorted({(r["law"], r["cap"]) for r in rows})
    bos = sorted({r["bo"] for r in rows})
    by_model = len(models) > 1 and len(bos) <= 4
    styles = ("-", "--", "-.", ":")
    if by_model:
        palette = plt.get_cmap("viridis")(np.linspace(0, 0.85, len(models)))
        colours = [palette[models.index((r["law"], r["cap"]))] for r in rows]
    else:
        colours = plt.get_cmap("viridis")(np.linspace(0, 0.9, max(len(rows), 1)))
    for r, c in zip(rows, colours):
        t, front, disp, broken = r["series"]
        ls = styles[bos.index(r["bo"])] if by_model else "-"
        at = f"a {r['a']:g}, " if len({q["a"] for q in rows}) > 1 else ""  # (several columns: say which)
        lab = f"{at}Bo {r['bo']:g}, dt_factor {r['dt_factor']:g} ({r['law']}, cap {r['cap']})"
        ax[0].plot(t, front - front[0], color=c, ls=ls, label=lab)
        ax[1].plot(t, disp, color=c, ls=ls)
        ax[2].plot(t, broken, color=c, ls=ls)
    ax[1].axhline(COLLAPSE_DISPLACED, color="0.4", ls="--", lw=0.8)
    ax[1].text(0.01, COLLAPSE_DISPLACED, " 2 %: collapsed", va="bottom", fontsize=7, transform=ax[1].get_yaxis_transform())
    ax[0].set_ylabel("front drift $x_f - x_f(0)$ [m]")
    ax[1].set_ylabel("displaced volume fraction")
    ax[2].set_ylabel("bonds broken")
    ax[2].set_xlabel(style.T_TFF)
    ax[0].legend(loc="upper left", bbox_to_anchor=(1.01, 1.0))
    ax[0].set_title("Columns under the tangential law of each run, from release (front: farthest grain in "
                    "contact with the main mass)", fontsize=8)
    return fig


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("stores", nargs="+")
    ap.add_argument("--out", default="docs/models")
    ap.add_argument("--force", action="store_true")
    ap.add_argument("--name", default="creep", help="stem of the figure and the table (default creep)")
    a = ap.parse_args()
    rows, failed = [], []
    for path in a.stores:
        for run in talus.open(path).runs():
            if run.status in ("done", "stable"):
                rows.append(measure(run))
            elif run.status == "failed":
                failed.append((run.run_id[:12], model(run), run.param("bo"), run.failure))
    rows.sort(key=lambda r: (r["law"], r["cap"], r["bo"], r["dt_factor"]))
    if not rows:
        print("models_creep: no finished runs in " + ", ".join(a.stores))
        return 0
    md = table(rows) + bracket_lines(rows, failed)
    print(md, end="")
    out = Output(a.out, force=a.force, prog="models_creep")
    out.figure(a.name, figure(rows))
    out.text(f"{a.name}-table.md", md)
    out.write()
    return 0


if __name__ == "__main__":
    raise SystemExit(run_main("models_creep", main))
