#!/usr/bin/python3
"""Figures of a Talus run file or campaign store, after Langlois et al. (2015).

    make figures RUN=run.h5 | STORE=results/x.h5 [OUT=DIR] [FORCE=1]
    /usr/bin/python3 analysis/plots/figures.py --run RUN.h5     --out DIR [--force] [--formats png,pdf]
    /usr/bin/python3 analysis/plots/figures.py --store STORE.h5 --out DIR [--run-id ID ...]

Each figure as PNG and PDF (--formats png,svg for SVG). Per finished run (every one of the file, or those named
by --run-id):
    <id>_fig6_stratigraphy  deposit coloured by the height at release z0 (paper Fig. 6)
    <id>_fig7_fragments     deposit coloured by fragment size, log hue; not displaced in grey (Fig. 7)
    <id>_fig3_front         (x_f - L0)/(L_inf - L0) against t/tau_ff, log time (Fig. 3)
    <id>_fig5_fines         eps/eps_inf against t/tau_ff, log-log, both phases fitted (Fig. 5)
For the file:
    fig8_grain_size         cumulative grain-size curves F(s) of its runs (Fig. 8)
For a store also:
    fig4_runout_vs_a        eta against a, the Bo = 0 fits with bands beside eq. 8 (Fig. 4)
    fig9_runout_vs_phi      eta/eta0 against Phi, the fit with its band beside eq. 10 (Fig. 9)
The whole paper from one store: analysis/plots/paper.py (make paper). Definitions: docs/measurements.md.
A file that git tracks is not overwritten without --force; nothing is written then.
"""
import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import style  # noqa: E402,F401  (first: python/ on the path)
import deposits  # noqa: E402
import grain_size  # noqa: E402
import runout  # noqa: E402
import time_series  # noqa: E402
from output import Output, fail, run_main  # noqa: E402

import talus  # noqa: E402


def parse_formats(text, prog):
    formats = [f.strip() for f in text.split(",") if f.strip()]
    if not formats or any(f not in ("png", "pdf", "svg") for f in formats):
        fail(prog, f"--formats {text}: use png, pdf and/or svg")
    return formats


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    src = ap.add_mutually_exclusive_group(required=True)
    src.add_argument("--run", help="a run file (talus simulate --out)")
    src.add_argument("--store", help="a campaign store")
    ap.add_argument("--out", required=True, help="directory for the figures")
    ap.add_argument("--run-id", action="append", default=[], help="per-run figures only for these runs")
    ap.add_argument("--force", action="store_true", help="overwrite files tracked by git")
    ap.add_argument("--formats", default="png,pdf", help="comma-separated: png, pdf, svg (default png,pdf)")
    args = ap.parse_args(argv)
    out = Output(args.out, parse_formats(args.formats, "figures"), args.force)

    with talus.open(args.run or args.store) as st:
        runs = st.runs()
        unknown = sorted(set(args.run_id) - set(st.run_ids))
        if unknown:
            fail("figures", f"{st.path}: no run {', '.join(unknown)}; runs: {', '.join(st.run_ids[:8])}")
        for r in runs:
            if args.run_id and r.run_id not in args.run_id:
                continue
            if not r.finished:
                print(f"figures: run {r.run_id} is {r.status or 'unknown'} ({r.failure or r.outcome}): no per-run figures")
                continue
            if r.has_deposit:
                out.figure(f"{r.run_id}_fig6_stratigraphy", deposits.deposit_figure(r, "height"))
                out.figure(f"{r.run_id}_fig7_fragments", deposits.deposit_figure(r, "fragments"))
            if r.status == "done":
                out.figure(f"{r.run_id}_fig3_front", time_series.fig_front([(style.run_label(r), [r])]))
                if r.param("bo") != 0:
                    out.figure(f"{r.run_id}_fig5_fines", time_series.fig_fines([r], style.run_label(r))[0])
        finished = [r for r in runs if r.finished]
        if finished:
            out.figure("fig8_grain_size", grain_size.fig_grain_size(finished, "grain-size curves of the deposits"))
        if args.store and finished:
            out.figure("fig4_runout_vs_a", runout.fig_runout_vs_a(runs)[0])
            out.figure("fig9_runout_vs_phi", runout.fig_runout_vs_phi(runs)[0])
        if not out.items:
            fail("figures", f"{st.path}: no finished run: nothing to draw (talus status {st.path})", 1)
        for w in out.write():
            print(os.path.relpath(w))
    return 0


if __name__ == "__main__":
    sys.exit(run_main("figures", main))
