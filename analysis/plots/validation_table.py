"""Markdown tables of a store's runs against the paper's laws, for docs/validation.md.

    /usr/bin/python3 analysis/plots/validation_table.py results/validation-granular.h5 results/validation-brittle.h5

For each run: Bo, target and measured a, N, L0, H0, eta, the paper's eta0(a) = 2.5a (a <= 3) or 3.6a^0.7
(a >= 3) and eta/eta0_paper, Phi, eps_inf, the energy closure and the outcome.
"""
import sys

import numpy as np

from talus_h5 import read_runs


def eta0_paper(a):
    return 2.5 * a if a <= 3 else 3.6 * a ** 0.7


def table(path):
    runs = read_runs(path)
    print(f"\n`{path}`\n")
    print("| Bo | a target | a | N | L0 [m] | H0 [m] | eta | eta0 paper | eta / eta0 paper | Phi | eps_inf | closure | outcome |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    rows = sorted(runs, key=lambda r: (r.param("bo"), r.param("particles"), r.param("a")))
    for r in rows:
        a = r.scalar("a")
        e0 = eta0_paper(a) if np.isfinite(a) else np.nan
        eta = r.scalar("eta")
        print(f"| {r.param('bo'):g} | {r.param('a'):g} | {a:.3f} | {int(r.param('particles'))} | {r.scalar('L0'):.2f} | "
              f"{r.scalar('H0'):.2f} | {eta:.3f} | {e0:.3f} | {eta / e0:.3f} | {r.scalar('phi'):.3f} | "
              f"{r.scalar('eps_inf'):.3f} | {r.scalar('energy_closure'):.1e} | {r.outcome} |")


if __name__ == "__main__":
    for p in sys.argv[1:]:
        table(p)
