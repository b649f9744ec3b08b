#!/usr/bin/python3
"""A movie of a collapse from a run file's snapshots (docs/store.md, "Snapshots and cracks").

    /usr/bin/python3 analysis/plots/movie.py RUN.h5 [--color fragment|height] [--out FILE] [--fps F]
    make movie RUN=RUN.h5 [COLOR=fragment|height] [OUT=FILE]

Every snapshot is one frame: the grains as circles of their true radii, coloured by the size of their
fragment at that instant (log hue; fine fragments, s = 1, darkest) or by their height at release z0
(stratigraphy, as the paper's Fig. 6). MP4 where ffmpeg is installed, GIF otherwise (Pillow); --out
chooses the file (its extension picks the format). The run needs snapshots: talus simulate --set
snapshots=100 (or snapshot_every_tff=0.2).
"""
import argparse
import os
import sys

import numpy as np


def fail(message):
    print("movie: " + message, file=sys.stderr)
    sys.exit(2)


def read_snapshots(path):
    import h5py

    if not os.path.isfile(path):
        fail(path + ": no such file")
    try:
        f = h5py.File(path, "r")
    except OSError as e:
        fail("%s is not an HDF5 run file (%s)" % (path, e))
    with f:
        if "snapshots" not in f:
            fail(path + " has no snapshots: run it with talus simulate --set snapshots=100 (or snapshot_every_tff=0.2)")
        s = f["snapshots"]
        tau_ff = float(s.attrs["tau_ff"])
        frames = []
        for k in range(int(s.attrs["count"])):
            g = s["%06d" % k]
            pos = g["position"][:]
            frames.append(dict(t=float(g.attrs["t"]), x=pos[:, 0], z=pos[:, 2], r=g["radius"][:], z0=g["z0"][:],
                               size=g["fragment_size"][:]))
    if not frames:
        fail(path + " has an empty /snapshots")
    return frames, tau_ff


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[1], formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run", help="run file with snapshots")
    ap.add_argument("--color", choices=["fragment", "height"], default="fragment")
    ap.add_argument("--out", help="output file, .mp4 or .gif (default: RUN with .mp4 where ffmpeg is, else .gif)")
    ap.add_argument("--fps", type=float, default=10)
    a = ap.parse_args()
    frames, tau_ff = read_snapshots(a.run)  # (before matplotlib: a bad file is refused at once)
    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    import style  # the figures' look and colour maps (Agg backend)
    import matplotlib.pyplot as plt
    from matplotlib import animation
    from matplotlib.collections import EllipseCollection
    from matplotlib.colors import LogNorm, Normalize

    have_ffmpeg = animation.writers.is_available("ffmpeg")
    out = a.out or os.path.splitext(a.run)[0] + "_%s.%s" % (a.color, "mp4" if have_ffmpeg else "gif")
    ext = os.path.splitext(out)[1].lower()
    if ext not in (".mp4", ".gif"):
        fail("--out %s: the name must end in .mp4 or .gif" % out)
    if ext == ".mp4" and not have_ffmpeg:
        fail("--out %s: MP4 needs ffmpeg (apt-get install ffmpeg); or write a .gif" % out)
    parent = os.path.dirname(os.path.abspath(out))
    if not os.path.isdir(parent):
        fail("--out %s: no directory %s; create it first" % (out, parent))

    n_max = max(len(f["x"]) for f in frames)
    if a.color == "fragment":
        norm, cmap, label = LogNorm(1, max(2, n_max)), plt.get_cmap(style.FRAGMENT_CMAP), style.S
        value = lambda f: f["size"]  # noqa: E731
    else:
        z0 = np.concatenate([f["z0"] for f in frames])
        norm, cmap, label = Normalize(float(np.nanmin(z0)), float(np.nanmax(z0))), plt.get_cmap(style.HEIGHT_CMAP), \
            r"height at release $z_0$ [m]"
        value = lambda f: f["z0"]  # noqa: E731

    # One frame's extent holds every frame: the view does not jump.
    rmax = max(float(np.max(f["r"])) for f in frames)
    xmax = max(float(np.max(f["x"] + f["r"])) for f in frames) + 2 * rmax
    zmax = max(float(np.max(f["z"] + f["r"])) for f in frames) + 2 * rmax
    xmin = min(0.0, min(float(np.min(f["x"] - f["r"])) for f in frames)) - 2 * rmax
    width = 10.0
    fig, ax = plt.subplots(figsize=(width, max(2.5, min(8.0, width * (zmax + rmax) / (xmax - xmin) + 1.2))), dpi=100)
    ax.set_xlim(xmin, xmax)
    ax.set_ylim(-2 * rmax, zmax)
    ax.set_aspect("equal")
    ax.axhline(0, color="k", lw=0.8)
    ax.axvline(0, color="k", lw=0.8)
    ax.grid(False)
    ax.set_xlabel(style.X_M)
    ax.set_ylabel(style.Z_M)
    sm = plt.cm.ScalarMappable(norm=norm, cmap=cmap)
    fig.colorbar(sm, ax=ax, label=label, shrink=0.8)
    title = ax.set_title("")
    coll = [None]

    def draw(k):
        f = frames[k]
        if coll[0] is not None:
            coll[0].remove()
        coll[0] = EllipseCollection(2 * f["r"], 2 * f["r"], np.zeros_like(f["r"]), units="xy",
                                    offsets=np.column_stack([f["x"], f["z"]]), offset_transform=ax.transData,
                                    facecolors=cmap(norm(value(f))), edgecolors="none")
        ax.add_collection(coll[0])
        title.set_text(r"%s   $t/\tau_{ff}$ = %.2f   (frame %d of %d)" % (os.path.basename(a.run), f["t"] / tau_ff, k + 1, len(frames)))
        return coll[0], title

    fig.tight_layout()
    anim = animation.FuncAnimation(fig, draw, frames=len(frames), blit=False)
    writer = animation.FFMpegWriter(fps=a.fps) if ext == ".mp4" else animation.PillowWriter(fps=a.fps)
    tmp = out + ".tmp" + ext  # the writer picks nothing from the name; renamed when complete
    try:
        anim.save(tmp, writer=writer)
        os.replace(tmp, out)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)
    print("movie: %d frames of %s coloured by %s -> %s" % (len(frames), a.run, a.color, out))


if __name__ == "__main__":
    main()
