#!/usr/bin/python3
"""make bench-campaign: a fixed small campaign timed end to end (docs/performance.md, "Whole campaigns").

1. `talus run` of the campaign (campaigns/bench-campaign.yaml: jobs 2 x threads 1) into a fresh store: its
   wall time W, and the fraction of the campaign's core-time that runs were busy,
   busy = sum over runs of (the run's core-seconds) / (W x cores), cores = jobs x threads. A run's
   core-seconds are the sum of its profile's core_s (wall x threads, as its thread count changed: a run takes
   the cores of finished runs); wall_s x threads for a run file without a profile.
2. The same runs one by one (`--jobs 1 --threads 1`, another fresh store: each run alone on one core): the
   sum of their walls S, and S / W, the campaign's speed-up over running them one after the other.
3. With --compare-listed, the campaign again in its listed order (`order: listed`), for the queue's
   longest-expected-first order against the campaign's.

Options: --talus BIN, --campaign FILE, --quick (a tiny campaign of the same shape, seconds: to check the
script), --out DIR (default build/bench/campaign), --compare-listed. Prints the machine's load before and
after: on cores shared with other work, the walls are not the machine's.
"""
import argparse
import glob
import os
import re
import shutil
import subprocess
import sys
import time

import h5py

QUICK = """name: bench-campaign-quick
jobs: 2
threads: 1
fidelity: fast
defaults: {settle_rest_velocity: 0.01}
runs:
  - {particles: 100, a: 1, bo: 0, hold_tff: 0.3}
  - {particles: 100, a: 1, bo: 30, hold_tff: 0.3}
  - {particles: 200, a: 2, bo: 0, hold_tff: 0.5}
  - {particles: 600, a: 1, bo: 0, hold_tff: 1.5}
"""


def load():
    with open("/proc/loadavg") as f:
        return f.read().split()[0]


def run_campaign(talus, campaign, store, extra):
    os.makedirs(os.path.dirname(store), exist_ok=True)
    cmd = [talus, "run", campaign, "--store", store, "--checkpoint-minutes", "1000"] + extra
    t0 = time.monotonic()
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    wall = time.monotonic() - t0
    if p.returncode != 0:
        sys.exit(f"campaign_bench: {' '.join(cmd)} exited with {p.returncode}:\n{p.stdout}")
    m = re.search(r"(\d+) job\(s\) x (\d+) thread\(s\)", p.stdout)
    cores = int(m.group(1)) * int(m.group(2)) if m else os.cpu_count()
    runs = {}
    for path in sorted(glob.glob(store[:-3] + ".d/runs/*.h5")):
        with h5py.File(path, "r") as f:
            rid = list(f["runs"])[0]
            g = f["runs"][rid]
            pr = g["params"].attrs
            wall_s = float(g.attrs["wall_s"])
            threads = int(g.attrs["threads"])
            core = float(g["profile/core_s"][()].sum()) if "profile" in g else wall_s * threads
            runs[rid] = dict(N=int(pr["particles"]), a=float(pr["a"]), bo=float(pr["bo"]), wall=wall_s,
                             threads=threads, core=core, status=g.attrs["status"].decode())
    return dict(wall=wall, cores=cores, runs=runs, out=p.stdout)


def busy(r):
    return sum(x["core"] for x in r["runs"].values()) / (r["wall"] * r["cores"])


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    root = os.path.dirname(here)
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--talus", default=os.path.join(root, "build/study/talus"))
    ap.add_argument("--campaign", default=os.path.join(root, "campaigns/bench-campaign.yaml"))
    ap.add_argument("--out", default=os.path.join(root, "build/bench/campaign"))
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--compare-listed", action="store_true")
    a = ap.parse_args()
    shutil.rmtree(a.out, ignore_errors=True)
    os.makedirs(a.out)
    campaign = a.campaign
    if a.quick:
        campaign = os.path.join(a.out, "quick.yaml")
        with open(campaign, "w") as f:
            f.write(QUICK)
    commit = subprocess.run(["git", "-C", root, "describe", "--always", "--dirty"], stdout=subprocess.PIPE,
                            text=True).stdout.strip()
    print(f"campaign {os.path.relpath(campaign, root)}, {a.talus}, commit {commit}, {os.cpu_count()} cores, "
          f"load {load()} before", flush=True)

    together = run_campaign(a.talus, campaign, os.path.join(a.out, "together/c.h5"), [])
    print(f"together: {len(together['runs'])} runs in {together['wall']:.1f} s on {together['cores']} cores; "
          f"busy {100 * busy(together):.1f}% of the core-time", flush=True)
    alone = run_campaign(a.talus, campaign, os.path.join(a.out, "alone/c.h5"), ["--jobs", "1", "--threads", "1"])
    serial = sum(x["wall"] for x in alone["runs"].values())
    print(f"one by one (jobs 1 x threads 1): sum of the runs' walls {serial:.1f} s "
          f"(the command: {alone['wall']:.1f} s)", flush=True)
    listed = None
    if a.compare_listed:
        text = open(campaign).read()
        lcamp = os.path.join(a.out, "listed.yaml")
        with open(lcamp, "w") as f:
            f.write(re.sub(r"(?m)^order:.*\n", "", text) + "order: listed\n")
        listed = run_campaign(a.talus, lcamp, os.path.join(a.out, "listed/c.h5"), [])
        print(f"listed order: {listed['wall']:.1f} s, busy {100 * busy(listed):.1f}%", flush=True)

    print()
    print(f"{'run':16} {'N':>5} {'a':>5} {'bo':>4} {'status':>7} {'wall':>8} {'threads':>7} {'alone':>8}")
    for rid, x in sorted(together["runs"].items(), key=lambda kv: -kv[1]["wall"]):
        y = alone["runs"].get(rid, {})
        print(f"{rid:16} {x['N']:5d} {x['a']:5g} {x['bo']:4g} {x['status']:>7} {x['wall']:8.1f} {x['threads']:7d} "
              f"{y.get('wall', float('nan')):8.1f}")
    print()
    print(f"wall time of the campaign          {together['wall']:.1f} s (jobs x threads = {together['cores']})")
    print(f"core-time busy                     {100 * busy(together):.1f}%")
    print(f"the same runs one by one           {serial:.1f} s (sum of walls); speed-up {serial / together['wall']:.2f}x "
          f"of an ideal {together['cores']}x")
    if listed:
        print(f"in the listed order                {listed['wall']:.1f} s, busy {100 * busy(listed):.1f}%")
    print(f"load {load()} after (on cores shared with other work, the walls are not the machine's)")
    subprocess.run([a.talus, "profile", os.path.join(a.out, "together/c.h5")])


if __name__ == "__main__":
    main()
