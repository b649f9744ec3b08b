#!/usr/bin/python3
"""How the kernel's cost grows with the column: the table of bench/scaling.sh, plotted.

Particle-steps per second against N, one line per thread count, each point marked by the cache level its
step's working set fits in; and the working set per grain and the peak memory per grain against N.

  /usr/bin/python3 analysis/plots/bench_scaling.py build/bench/scaling.tsv --out docs/figures [--force]

Like the other figure scripts it writes PNG and PDF, never over a file git tracks unless --force.
"""
import argparse
import csv
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import style  # noqa: E402,F401  (first: python/ on the path)
from output import Output, fail  # noqa: E402

import matplotlib.pyplot as plt  # noqa: E402

LEVEL_MARKER = {"L1": "o", "L2": "s", "L3": "^", "memory": "D"}
COLUMNS = ("N", "threads", "particle_steps_per_s", "bytes_per_grain", "fits_in", "peak_kib")


def load(path):
    try:
        with open(path, newline="", encoding="utf-8") as f:
            rows = list(csv.DictReader(f, delimiter="\t"))
    except OSError as e:
        fail("bench_scaling", f"{path}: {e.strerror}; run bench/scaling.sh (make bench-scaling) first")
    if not rows or any(c not in rows[0] for c in COLUMNS):
        fail("bench_scaling", f"{path}: not a table of bench/scaling.sh (columns {', '.join(COLUMNS)})")
    out = []
    for r in rows:
        try:
            out.append({"N": int(r["N"]), "threads": int(r["threads"]), "rate": float(r["particle_steps_per_s"]),
                        "bytes": float(r["bytes_per_grain"]), "fits": r["fits_in"],
                        "peak": float(r["peak_kib"]) * 1024.0})
        except ValueError:
            fail("bench_scaling", f"{path}: a row that is not numbers where numbers belong: {r}")
    return out


def figure(rows):
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(8.0, 3.2))
    for i, t in enumerate(sorted({r["threads"] for r in rows})):
        pts = sorted((r for r in rows if r["threads"] == t), key=lambda r: r["N"])
        colour = style.OKABE_ITO[i % len(style.OKABE_ITO)]
        ax.plot([r["N"] for r in pts], [r["rate"] for r in pts], "-", color=colour, label=f"{t} thread(s)")
        for r in pts:
            ax.plot(r["N"], r["rate"], LEVEL_MARKER.get(r["fits"], "x"), color=colour, ms=6)
    for level, m in LEVEL_MARKER.items():
        if any(r["fits"] == level for r in rows):
            ax.plot([], [], m, color="0.4", label=f"working set in {level}")
    ax.set_xscale("log")
    ax.set_xlabel(r"mobile grains $N$")
    ax.set_ylabel("particle-steps per second")
    ax.set_ylim(bottom=0)
    ax.legend()
    one = sorted((r for r in rows if r["threads"] == min(x["threads"] for x in rows)), key=lambda r: r["N"])
    bx.plot([r["N"] for r in one], [r["bytes"] for r in one], "o-", label="step's working set")
    bx.plot([r["N"] for r in one], [r["peak"] / r["N"] for r in one], "s--", label="peak memory of the process")
    bx.set_xscale("log")
    bx.set_yscale("log")
    bx.set_xlabel(r"mobile grains $N$")
    bx.set_ylabel("bytes per grain (one thread)")
    bx.legend()
    return fig


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("table", help="build/bench/scaling.tsv (bench/scaling.sh)")
    p.add_argument("--out", default="build/bench", help="directory of the figure (default build/bench)")
    p.add_argument("--force", action="store_true", help="overwrite files git tracks")
    a = p.parse_args(argv)
    rows = load(a.table)
    out = Output(a.out, force=a.force, prog="bench_scaling")
    out.figure("bench_scaling", figure(rows))
    out.write()


if __name__ == "__main__":
    main()
