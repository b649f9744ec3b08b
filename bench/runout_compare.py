"""Measures the Talus and LAMMPS dumps of bench/runout_compare.sh the same way and prints them side by side.
front: x of the right end of the continuous deposit (grains sorted by x; the deposit ends at the first gap
wider than 2 R_max between the right edge reached so far and the next grain's left edge), and the runout
eta = (front - L0) / L0; also the centre of mass and the highest grain."""
import glob, math, re, sys

out, n, seeds = sys.argv[1], sys.argv[2], sys.argv[3].split()

def measure(path):
    g = [tuple(map(float, l.split()[1:4])) for l in open(path) if l.strip() and not l.startswith("ITEM")]
    g = [t for t in g if len(t) == 3]
    g.sort()
    reach = g[0][0] + g[0][2]
    for x, z, r in g[1:]:
        if x - r > reach + 2 * 0.575:
            break
        reach = max(reach, x + r)
    m = [r ** 3 for _, _, r in g]
    cx = sum(mi * x for mi, (x, _, _) in zip(m, g)) / sum(m)
    cz = sum(mi * z for mi, (_, z, _) in zip(m, g)) / sum(m)
    return reach, cx, cz, max(z + r for _, z, r in g)

def lammps_rows(path):  # LAMMPS custom dump: skip the ITEM headers and the 3 box lines
    lines = open(path).read().splitlines()
    i = lines.index("ITEM: ATOMS id x y radius")
    tmp = path + ".atoms"
    open(tmp, "w").write("\n".join(lines[i + 1:]) + "\n")
    return tmp

print(f"{'seed':>4} {'step':>8} {'code':>7} {'front[m]':>9} {'eta':>7} {'com_x':>8} {'com_z':>8} {'top':>7}")
for seed in seeds:
    pre = f"{out}/n{n}-s{seed}"
    L0 = float(re.search(r"variable L0 equal (\S+)", open(pre + ".vars").read()).group(1))
    steps = sorted({int(p.split(".")[-2]) for p in glob.glob(pre + ".talus.*.txt")})
    for s in steps:
        for code, path in (("Talus", f"{pre}.talus.{s}.txt"), ("LAMMPS", f"{pre}.lammps.{s}.txt")):
            try:
                if code == "LAMMPS":
                    path = lammps_rows(path)
                f, cx, cz, top = measure(path)
            except (FileNotFoundError, ValueError):
                print(f"{seed:>4} {s:>8} {code:>7}   (missing)")
                continue
            print(f"{seed:>4} {s:>8} {code:>7} {f:9.3f} {(f - L0) / L0:7.4f} {cx:8.3f} {cz:8.3f} {top:7.2f}")
