#!/usr/bin/python3
"""Writes a synthetic Talus store (the layout of study/store/store.cpp) to test the figures and python/talus end to end.

    /usr/bin/python3 analysis/plots/make_fixture.py OUT.h5 [--particles 600]
        the grid of campaigns/paper-small.yaml (7 a x 7 Bo), seeds 2 and 3 at a = 0.61 and 2.74, columns that
        stand (status `stable`) above a made-up Bo_c(a), one failed run, and a /summary
    /usr/bin/python3 analysis/plots/make_fixture.py OUT.h5 --convergence docs/performance.md
        a convergence store (campaigns/convergence.yaml) whose settings have the means, paired errors, scatters,
        costs and failures of the speed-accuracy table in that file

The data are made up (a pile-shaped deposit, blocks whose size grows with Bo, a smooth front and a
two-phase eps(t); for the convergence store, seeds spread to reproduce the table); only their shapes and the
file layout mean anything. Not a result: do not commit the file or its figures.
"""
import argparse
import math
import os
import re
import sys

import h5py
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "python"))
from talus import laws  # noqa: E402

R0 = 0.5


def pile(n, a, eta, rng):
    """n grains in a triangular pile of runout eta, from a column of aspect ratio a."""
    L0 = math.sqrt(n * math.pi * R0 ** 2 / 0.82 / a)
    H0 = a * L0
    L_inf = L0 * (1 + eta)
    H_inf = 2 * n * math.pi * R0 ** 2 / 0.82 / L_inf
    dz = 2 * R0 * math.sqrt(3) / 2
    while True:  # grow the triangle until n lattice sites fit in it
        xs, zs = [], []
        row = 0
        while R0 + row * dz < H_inf and len(xs) < n:
            z = R0 + row * dz
            x = R0 + (row % 2) * R0
            while x < L_inf * (1 - z / H_inf) and len(xs) < n:
                xs.append(x)
                zs.append(z)
                x += 2 * R0
            row += 1
        if len(xs) == n:
            break
        H_inf *= 1.05
    x, z = np.array(xs), np.array(zs)
    r = R0 * (1 + 0.15 * (2 * rng.random(n) - 1)) * 0.98
    return L0, H0, L_inf, x, z, r


def fragments_for(x, z, bo, rng):
    """Blocks: square patches of the pile whose size grows with Bo; a share of fines that falls with Bo."""
    n = len(x)
    if bo == 0:
        return np.arange(n)
    patch = 1.0 + 0.25 * bo
    key = np.floor(x / patch).astype(np.int64) * 100000 + np.floor(z / patch).astype(np.int64)
    _, label = np.unique(key, return_inverse=True)
    fine = rng.random(n) < max(0.05, 0.9 - bo / 60) * np.exp(-z / (z.max() + 1))  # fines at the base
    label = label.astype(np.int64) + 1
    label[fine] = -(np.arange(fine.sum()) + 1)
    _, label = np.unique(label, return_inverse=True)
    return label


def grain_curve(r, size, displaced):
    v = 4 / 3 * math.pi * r ** 3
    s = np.unique(size[displaced == 1])
    F = np.array([v[(displaced == 1) & (size <= k)].sum() for k in s]) / v[displaced == 1].sum()
    return s.astype(float), F


def phi_of(s, F, n):
    """Phi = A/A0, A = integral of the step function F over ln s from 1 to N (docs/measurements.md)."""
    if len(s) == 0:
        return float("nan")
    edges = np.log(np.append(s, n))
    return float(np.sum(F * np.diff(edges)) / math.log(n))


def series_for(tau_ff, L0, L_inf, eps_inf, epot0, t_end_tff=30.0, delay_tff=0.0):
    """A smooth front and a two-phase eps(t) (t^2.7 until 2 tau_ff, then t^0.2), after `delay_tff` of standing."""
    t = np.unique(np.concatenate([0.01 * 10 ** (np.arange(0, 80) / 20), np.arange(0.05, t_end_tff, 0.05)]))
    t = np.concatenate([[0.0], t[t <= t_end_tff]])
    u = np.maximum(t - delay_tff, 0.0)
    front = L0 + (L_inf - L0) * (1 - np.exp(-(u / 2.5) ** 1.5))
    eps = np.where(u < 2, 0.8 * (u / 2) ** 2.7, np.minimum(1.0, 0.8 * (u / 2) ** 0.2)) * eps_inf
    pot = epot0 * (1 - 0.45 * (1 - np.exp(-u / 2)))
    kin = epot0 * 0.2 * (u / 2) * np.exp(-u / 2)
    diss = epot0 - pot - kin
    series = dict(t=t * tau_ff, front=front, eps=eps, kinetic=kin, potential=pot,
                  elastic=np.full_like(t, 1e-6 * epot0), bond=np.zeros_like(t), dissipated=diss,
                  broken=np.zeros_like(t))
    series["bonds_intact"] = np.zeros(len(t), dtype=np.int64)
    series["fragments"] = np.zeros(len(t), dtype=np.int64)
    series["largest_fragment"] = np.zeros(len(t), dtype=np.int64)
    return series


def standing_bo(a):
    """The made-up Bond number above which a column of aspect ratio a stands (squat columns stand first)."""
    return 30 * a ** 0.5 + 20


SUMMARY_COLUMNS = ("run_id status bo a_target a particles seed L0 H0 L_inf H_inf eta phi eps_inf steps wall_s "
                   "outcome ended_by settle_id tau_ff t_end fragments largest_fragment bonds_made bonds_broken "
                   "lost threads engine_revision energy_closure failure").split()
TEXT_COLUMNS = {"run_id", "status", "outcome", "ended_by", "settle_id", "failure"}
INT_COLUMNS = {"particles", "seed", "steps", "fragments", "largest_fragment", "bonds_made", "bonds_broken", "lost",
               "threads", "engine_revision"}


def write_run(runs, run_id, bo, a, n, seed, stable=None):
    rng = np.random.default_rng(hash((round(a * 100), int(bo), seed)) % 2 ** 32)
    col = np.random.default_rng(hash((round(a * 100), seed)) % 2 ** 32)   # a column's own scatter, any Bo
    stable = (bo >= standing_bo(a)) if stable is None else stable
    eta0 = float(laws.eta0_paper(a)) * (0.8 + 0.05 * col.standard_normal())
    phi_guess = 1.0 / (1.0 + bo / 25.0)
    eta = eta0 * float(laws.fragmentation_paper(phi_guess)) * (1 + 0.03 * rng.standard_normal())
    if stable:
        eta = 0.004
    L0, H0, L_inf, x, z, r = pile(n, a, eta, rng)
    label = fragments_for(x, z, bo, rng)
    if stable:  # the column itself: lattice in the box, one block
        per_row = max(1, int(L0 / (2 * R0)))
        k = np.arange(n)
        x = R0 + (k % per_row) * 2 * R0 + (k // per_row % 2) * R0 * 0.5
        z = R0 + (k // per_row) * 2 * R0 * 0.87
        label = np.zeros(n, dtype=np.int64)
    H_inf = float(np.max(z + r))
    size = np.bincount(label)[label]
    if stable:
        displaced = np.zeros(n, dtype=bool)
    else:
        displaced = ~((x < 0.5 * L0) & (z < 0.6 * H0 * (1 - x / L0)))
    s, F = grain_curve(r, size, displaced.astype(np.uint8)) if displaced.any() else (np.array([]), np.array([]))
    phi = phi_of(s, F, n)
    z0 = z if stable else np.clip(z * H0 / H_inf + (bo / 20) * rng.standard_normal(n), 0, H0)
    tau_ff = math.sqrt(H0 / (2 * 9.81))
    m = 4 / 3 * math.pi * r ** 3 * 2500
    epot0 = float(np.sum(m * 9.81 * z0))
    eps_inf = 0.0 if stable else float((4 / 3 * math.pi * r ** 3)[size == 1].sum() / (4 / 3 * math.pi * r ** 3).sum())
    delay = 0.0 if stable or a > 1 else 0.02 * bo ** 1.5   # squat brittle columns stand a while, then fail
    t_end = 30.0 + delay

    g = runs.create_group(run_id)
    status = "stable" if stable else "done"
    g.attrs["status"] = status
    g.attrs["outcome"] = "stable" if stable else "at_rest"
    g.attrs["failure"] = ""
    g.attrs["ended_by"] = "standing" if stable else "rest"
    g.attrs["run_id"] = run_id
    g.attrs["settle_id"] = f"col{int(a * 100):05d}s{seed}"
    g.attrs["wall_s"] = 1.0
    g.attrs["threads"] = np.int64(1)
    g.attrs["engine_revision"] = np.int64(4)
    p = g.create_group("params")
    for k, v in dict(bo=float(bo), a=float(a), particles=np.int64(n), seed=np.int64(seed), radius=R0,
                     density=2500.0, gravity=9.81, displaced_ratio=10.0, sample_dt_tff=0.05, log_start_tff=0.01,
                     samples_per_decade=np.int64(20)).items():
        p.attrs[k] = v
    sc = g.create_group("scalars")
    real = dict(L0=L0, H0=H0, a=H0 / L0, tau_ff=tau_ff, L_inf=L0 * (1 + eta), H_inf=H_inf, eta=eta, phi=phi,
                eps_inf=eps_inf, t_end=t_end * tau_ff, energy_initial=epot0, energy_closure=1e-4)
    for k, v in real.items():
        sc.attrs[k] = float(v)
    ints = dict(fragments=int(label.max() + 1), largest_fragment=int(size.max()), bonds_made=0 if bo == 0 else 3 * n,
                bonds_broken=0, lost=0)
    for k, v in ints.items():
        sc.attrs[k] = np.int64(v)
    sc.attrs["steps"] = np.uint64(1000000)
    sc.attrs["settle_steps"] = np.uint64(200000)
    se = g.create_group("series")
    L_end = L0 * (1 + eta)
    for k, v in series_for(tau_ff, L0, L_end, eps_inf, epot0, t_end, delay).items():
        se.create_dataset(k, data=v)
    de = g.create_group("deposit")
    for k, v in dict(id=np.arange(n, dtype=np.int32), x=x, z=z, radius=r, z0=z0, fragment=label.astype(np.int32),
                     fragment_size=size.astype(np.int32), displaced=displaced.astype(np.uint8),
                     main_mass=np.ones(n, dtype=np.uint8)).items():
        de.create_dataset(k, data=v)
    gr = g.create_group("grain")
    gr.create_dataset("s", data=s)
    gr.create_dataset("F", data=F)
    row = dict(run_id=run_id, status=status, bo=float(bo), a_target=float(a), particles=n, seed=seed,
               outcome=g.attrs["outcome"], ended_by=g.attrs["ended_by"], settle_id=g.attrs["settle_id"],
               wall_s=1.0, threads=1, engine_revision=4, failure="", steps=1000000, **real, **ints)
    return row


def write_failed(runs, run_id, bo, a, n, seed, outcome="unstable"):
    g = runs.create_group(run_id)
    g.attrs["status"] = "failed"
    g.attrs["outcome"] = outcome
    g.attrs["failure"] = "runaway overlap (synthetic)"
    g.attrs["settle_id"] = f"col{int(a * 100):05d}s{seed}"
    p = g.create_group("params")
    for k, v in dict(bo=float(bo), a=float(a), particles=np.int64(n), seed=np.int64(seed)).items():
        p.attrs[k] = v
    return dict(run_id=run_id, status="failed", bo=float(bo), a_target=float(a), particles=n, seed=seed,
                outcome=outcome, failure="runaway overlap (synthetic)", settle_id=g.attrs["settle_id"])


def write_summary(f, rows):
    s = f.create_group("summary")
    s.attrs["columns"] = ",".join(SUMMARY_COLUMNS)
    s.attrs["rows"] = np.int64(len(rows))
    for c in SUMMARY_COLUMNS:
        if c in TEXT_COLUMNS:
            s.create_dataset(c, data=[str(r.get(c, "")) for r in rows], dtype=h5py.string_dtype())
        elif c in INT_COLUMNS:
            s.create_dataset(c, data=np.array([int(r.get(c, 0)) for r in rows], dtype=np.int64))
        else:
            s.create_dataset(c, data=np.array([float(r.get(c, np.nan)) for r in rows]))


PAPER_A = (0.43, 0.61, 0.96, 2.74, 3.18, 8.0, 16.1)
PAPER_BO = (0, 10, 20, 30, 50, 80, 100)


def paper_small(path, n, a_values=PAPER_A, bo_values=PAPER_BO, extra_seeds=(2, 3), seeded_a=(0.61, 2.74)):
    """The grid of campaigns/paper-small.yaml (7 a x 7 Bo, seed 1), seeds 2 and 3 at a = 0.61 and 2.74 across Bo,
    columns that stand above a made-up Bo_c(a), and one failed run."""
    rows = []
    with h5py.File(path, "w") as f:
        f.attrs["kind"] = "store"
        f.attrs["name"] = "fixture"
        f.attrs["format_version"] = np.int64(1)
        f["campaign_text"] = "name: fixture\n# synthetic: analysis/plots/make_fixture.py\n"
        runs = f.create_group("runs")
        k = 0
        for a in a_values:
            seeds = (1,) + (tuple(extra_seeds) if a in seeded_a else ())
            for seed in seeds:
                for bo in bo_values:
                    rows.append(write_run(runs, f"fixture{k:03d}", bo, a, n, seed))
                    k += 1
        rows.append(write_failed(runs, "fixture_failed", 20, a_values[-1], n, 9))
        write_summary(f, rows)
        f.create_group("fits")
    return path


# --- the convergence store, from the table of docs/performance.md -------------------------------------------

def read_convergence_table(md):
    """Rows of the speed-accuracy table in docs/performance.md ("| setting | Bo | seeds | ...")."""
    rows, on = [], False
    with open(md, encoding="utf-8") as f:
        lines = f.readlines()
    for line in lines:
        if line.startswith("| setting | Bo | seeds |"):
            on = True
            continue
        if not on:
            continue
        if not line.startswith("|"):
            if rows:
                break
            continue
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if set(cells[0]) <= set("-"):
            continue
        m = re.match(r"(.*?)(?: \((\d+) failed: ([^)]*)\))?$", cells[0])
        num = lambda c: float("nan") if c.startswith("–") else float(c.split(" (")[0])  # noqa: E731
        sd = lambda c: float("nan") if "(–)" in c else float(c.split("(")[1].rstrip(")"))  # noqa: E731
        rows.append(dict(setting=m.group(1), failed=int(m.group(2) or 0), outcome=m.group(3) or "",
                         bo=float(cells[1]), seeds=int(cells[2]), eta=num(cells[4]), eta_sd=sd(cells[4]),
                         deta=num(cells[5]), deta_sd=sd(cells[5]), phi=num(cells[6]), phi_sd=sd(cells[6]),
                         dphi=num(cells[7]), dphi_sd=sd(cells[7]), cost=num(cells[8]), wall=num(cells[9])))
    if not rows:
        raise SystemExit(f"make_fixture: {md}: no '| setting | Bo | seeds |' table found")
    return rows


CONVERGENCE_REF = dict(dt_factor=0.01, kn=1e10, particles=2000, skin=0.2, sample_dt_tff=0.05)


def convergence(path, md):
    """A convergence store whose per-setting means, paired errors and scatters are those of the table: seed i of a
    setting is the reference's seed i plus d + z_i * sd(d), the z_i of mean 0 and sample sd 1."""
    table = read_convergence_table(md)
    ref = {r["bo"]: r for r in table if r["setting"] == "reference"}
    z = {1: [0.0], 2: [-1 / math.sqrt(2), 1 / math.sqrt(2)], 3: [-1.0, 0.0, 1.0]}
    text = "name: convergence\ndefaults:\n" + "".join(f"  {k}: {v}\n" for k, v in CONVERGENCE_REF.items())
    with h5py.File(path, "w") as f:
        f.attrs["kind"] = "store"
        f.attrs["name"] = "convergence-fixture"
        f["campaign_text"] = text
        runs = f.create_group("runs")
        k = 0
        for row in table:
            params = dict(CONVERGENCE_REF)
            if row["setting"] != "reference":
                for part in row["setting"].split(", "):
                    name, value = part.split(" ")
                    params[name] = float(value)
            rr = ref[row["bo"]]
            n_ok = row["seeds"]
            for i in range(n_ok + row["failed"]):
                seed = i + 1
                g = runs.create_group(f"conv{k:04d}")
                k += 1
                p = g.create_group("params")
                for name, v in dict(params, a=2.74, bo=row["bo"], seed=seed).items():
                    p.attrs[name] = np.int64(v) if name in ("particles", "seed") else float(v)
                if i >= n_ok:
                    g.attrs["status"], g.attrs["outcome"] = "failed", row["outcome"] or "unstable"
                    g.attrs["failure"] = "stopped by the stability guard (synthetic)"
                    continue
                zr, zs = z[3][i], z[n_ok][i]
                vals = {}
                for q in ("eta", "phi"):
                    ref_i = rr[q] + (rr[q + "_sd"] if np.isfinite(rr[q + "_sd"]) else 0) * zr
                    if np.isfinite(row["d" + q]):
                        vals[q] = ref_i + row["d" + q] + (row["d" + q + "_sd"] if np.isfinite(row["d" + q + "_sd"]) else 0) * zs
                    else:
                        vals[q] = row[q] + (row[q + "_sd"] if np.isfinite(row[q + "_sd"]) else 0) * zs
                collapsed = not (row["eta"] < 0.1)
                g.attrs["status"] = "done" if collapsed else "stable"
                g.attrs["outcome"] = "at_rest" if collapsed else "stable"
                g.attrs["failure"] = ""
                g.attrs["wall_s"] = row["wall"]
                g.attrs["engine_revision"] = np.int64(1)
                sc = g.create_group("scalars")
                sc.attrs["eta"] = float(vals["eta"])
                sc.attrs["phi"] = float(vals["phi"]) if collapsed else float("nan")
                sc.attrs["steps"] = np.uint64(row["cost"] / params["particles"])
                sc.attrs["settle_steps"] = np.uint64(0)
    return path


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("out")
    ap.add_argument("--particles", type=int, default=600)
    ap.add_argument("--convergence", metavar="PERFORMANCE_MD",
                    help="write a convergence store from the speed-accuracy table of this file (docs/performance.md)")
    args = ap.parse_args()
    if args.convergence:
        convergence(args.out, args.convergence)
    else:
        paper_small(args.out, args.particles)
    print(args.out)


if __name__ == "__main__":
    main()
