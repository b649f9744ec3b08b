#!/usr/bin/python3
"""Writes a synthetic Talus store (the layout of study/store.cpp) to test the figures end to end.

    /usr/bin/python3 analysis/plots/make_fixture.py OUT.h5 [--runs-per-a 4] [--particles 600]

The data are made up (a pile-shaped deposit, blocks whose size grows with Bo, a smooth front and a
two-phase eps(t)); only their shapes and the file layout mean anything. Not a result: do not commit
the file or its figures.
"""
import argparse
import math

import h5py
import numpy as np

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


def series_for(tau_ff, L0, L_inf, eps_inf, epot0, t_end_tff=30.0):
    t = np.unique(np.concatenate([0.01 * 10 ** (np.arange(0, 60) / 20), np.arange(0.05, t_end_tff, 0.05)]))
    t = np.concatenate([[0.0], t[t <= t_end_tff]])
    u = t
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


def write_run(runs, run_id, bo, a, n, seed):
    rng = np.random.default_rng(seed)
    eta0 = 2.5 * a if a <= 3 else 3.6 * a ** 0.7
    phi_guess = 1.0 / (1.0 + bo / 25.0)
    eta = eta0 * (0.4 + 0.6 * phi_guess ** 3.2) * (1 + 0.03 * rng.standard_normal())
    L0, H0, L_inf, x, z, r = pile(n, a, eta, rng)
    H_inf = float(np.max(z + r))
    label = fragments_for(x, z, bo, rng)
    size = np.bincount(label)[label]
    displaced = ~((x < 0.5 * L0) & (z < 0.6 * H0 * (1 - x / L0)))
    s, F = grain_curve(r, size, displaced.astype(np.uint8))
    phi = phi_of(s, F, n)
    z0 = np.clip(z * H0 / H_inf + (bo / 20) * rng.standard_normal(n), 0, H0)
    tau_ff = math.sqrt(H0 / (2 * 9.81))
    m = 4 / 3 * math.pi * r ** 3 * 2500
    epot0 = float(np.sum(m * 9.81 * z0))
    eps_inf = float((4 / 3 * math.pi * r ** 3)[size == 1].sum() / (4 / 3 * math.pi * r ** 3).sum())

    g = runs.create_group(run_id)
    g.attrs["status"] = "done"
    g.attrs["outcome"] = "at_rest"
    g.attrs["failure"] = ""
    g.attrs["run_id"] = run_id
    p = g.create_group("params")
    for k, v in dict(bo=float(bo), a=float(a), particles=np.int64(n), seed=np.int64(seed), radius=R0,
                     displaced_ratio=10.0, sample_dt_tff=0.05, log_start_tff=0.01,
                     samples_per_decade=np.int64(20)).items():
        p.attrs[k] = v
    sc = g.create_group("scalars")
    order = np.argsort(-size, kind="stable")
    real = dict(L0=L0, H0=H0, a=H0 / L0, tau_ff=tau_ff, L_inf=L_inf, H_inf=H_inf, eta=(L_inf - L0) / L0, phi=phi,
                eps_inf=eps_inf, t_end=30 * tau_ff, energy_initial=epot0, energy_closure=1e-4)
    for k, v in real.items():
        sc.attrs[k] = float(v)
    ints = dict(fragments=int(label.max() + 1), largest_fragment=int(size[order[0]]), bonds_made=0 if bo == 0 else 3 * n,
                bonds_broken=0, lost=0)
    for k, v in ints.items():
        sc.attrs[k] = np.int64(v)
    sc.attrs["steps"] = np.uint64(1000000)
    sc.attrs["settle_steps"] = np.uint64(200000)
    se = g.create_group("series")
    for k, v in series_for(tau_ff, L0, L_inf, eps_inf, epot0).items():
        se.create_dataset(k, data=v)
    de = g.create_group("deposit")
    for k, v in dict(id=np.arange(n, dtype=np.int32), x=x, z=z, radius=r, z0=z0, fragment=label.astype(np.int32),
                     fragment_size=size.astype(np.int32), displaced=displaced.astype(np.uint8),
                     main_mass=np.ones(n, dtype=np.uint8)).items():
        de.create_dataset(k, data=v)
    gr = g.create_group("grain")
    gr.create_dataset("s", data=s)
    gr.create_dataset("F", data=F)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("out")
    ap.add_argument("--particles", type=int, default=600)
    args = ap.parse_args()
    with h5py.File(args.out, "w") as f:
        f.attrs["kind"] = "store"
        f.attrs["name"] = "fixture"
        runs = f.create_group("runs")
        k = 0
        for a in (0.61, 2.74, 8.0):
            for bo in (0, 10, 30, 80):
                write_run(runs, f"fixture{k:02d}", bo, a, args.particles, seed=k + 1)
                k += 1
        # A failed run: the figures must skip it.
        g = runs.create_group("fixture_failed")
        g.attrs["status"] = "failed"
        g.attrs["outcome"] = "unstable"
        g.attrs["failure"] = "runaway overlap (synthetic)"
        f.create_group("summary")
        f.create_group("fits")
    print(args.out)


if __name__ == "__main__":
    main()
