"""Markdown tables of a store's runs against the paper's laws, for docs/validation.md.

    /usr/bin/python3 analysis/plots/validation_table.py results/validation-granular.h5 results/validation-brittle.h5

For each run: Bo, target and measured a, N, L0, H0, eta, the paper's eta0(a) = 2.5a (a <= 3) or 3.6a^0.7
(a >= 3) and eta/eta0_paper, Phi, eps_inf, the energy closure and the outcome.
"""
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "python"))
import talus  # noqa: E402


def eta0_paper(a):
    return float(talus.eta0_paper(a))


def table(path):
    with talus.open(path) as st:
        runs = st.runs()
    print(f"\n`{path}`\n")
    print("| Bo | a target | a | N | seed | L0 [m] | H0 [m] | eta | eta0 paper | eta / eta0 paper | Phi | eps_inf | closure | outcome |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    rows = sorted(runs, key=lambda r: (r.param("bo"), r.param("particles"), r.param("a"), r.param("seed")))
    for r in rows:
        a = r.scalar("a")
        e0 = eta0_paper(a) if np.isfinite(a) else np.nan
        failed = r.status == "failed"  # measured on a state that is not the deposit: not a result
        eta = np.nan if failed else r.scalar("eta")
        phi = np.nan if failed else r.scalar("phi")
        eps = np.nan if failed else r.scalar("eps_inf")
        num = lambda v, fmt: "–" if not np.isfinite(v) else format(v, fmt)  # noqa: E731
        print(f"| {r.param('bo'):g} | {r.param('a'):g} | {a:.3f} | {int(r.param('particles'))} | {int(r.param('seed'))} | "
              f"{r.scalar('L0'):.2f} | {r.scalar('H0'):.2f} | {num(eta, '.3f')} | {e0:.3f} | {num(eta / e0, '.3f')} | "
              f"{num(phi, '.3f')} | {num(eps, '.3f')} | {r.scalar('energy_closure'):.1e} | "
              f"{r.outcome}{' (' + r.failure[:60] + '…)' if failed else ''}"
              f"{' (standing rule)' if r.ended_by == 'standing' else ''} |")


if __name__ == "__main__":
    try:
        for p in sys.argv[1:]:
            table(p)
    except talus.StoreError as e:
        print(f"validation_table: {e}", file=sys.stderr)
        sys.exit(2)
