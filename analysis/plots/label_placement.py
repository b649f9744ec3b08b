"""Labels beside points that overlap neither each other nor any point (matplotlib has no such layout of its own,
and adjustText is not packaged for Debian).

place_labels tries, for each label in turn, offsets on widening rings around its point and keeps the first whose
box (in display pixels) meets no label already placed, no marker and stays inside the axes; a label moved away
from its point gets a thin leader line. overlaps() checks a finished axes, for the tests.
"""
import itertools

import numpy as np
from matplotlib.transforms import Bbox


def _rings(step=7, rings=14):
    yield (5, 4)
    for k in range(1, rings + 1):
        r = k * step
        for ang in np.linspace(0, 2 * np.pi, 8 + 4 * k, endpoint=False):
            yield (r * np.cos(ang), r * np.sin(ang))


def place_labels(ax, items, fontsize=6.5, marker_px=4.0, redraw=True, **text_kw):
    """items: [(x, y, text)] in data coordinates, the axes' limits already final. Returns the Text artists.
    redraw=False skips drawing the figure first (the caller drew it after the last change of layout)."""
    fig = ax.figure
    if redraw:
        fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    to_px = ax.transData.transform
    frame = ax.get_window_extent(renderer)
    points = [to_px((x, y)) for x, y, _ in items]
    blocked = [Bbox.from_bounds(px - marker_px, py - marker_px, 2 * marker_px, 2 * marker_px) for px, py in points]
    placed = []
    texts = []
    for (x, y, label), (px, py) in zip(items, points):
        t = ax.annotate(label, (x, y), xytext=(5, 4), textcoords="offset points", fontsize=fontsize, **text_kw)
        best, best_cost = None, None
        for dx, dy in _rings():
            t.set_position((dx, dy))
            t.set_ha("left" if dx >= 0 else "right")
            t.set_va("bottom" if dy >= 0 else "top")
            box = t.get_window_extent(renderer).expanded(1.04, 1.1)
            inside = frame.contains(box.x0, box.y0) and frame.contains(box.x1, box.y1)
            hits = sum(box.overlaps(b) for b in placed + blocked)
            cost = hits * 1000 + (0 if inside else 500) + np.hypot(dx, dy)
            if hits == 0 and inside:
                best = (dx, dy, box)
                break
            if best_cost is None or cost < best_cost:
                best_cost, best = cost, (dx, dy, box)
        dx, dy, box = best
        t.set_position((dx, dy))
        t.set_ha("left" if dx >= 0 else "right")
        t.set_va("bottom" if dy >= 0 else "top")
        if np.hypot(dx, dy) > 12:
            t.arrow_patch = None
            t.set_annotation_clip(False)
            ax.annotate("", (x, y), xytext=(dx, dy), textcoords="offset points",
                        arrowprops=dict(arrowstyle="-", lw=0.4, color="0.5", shrinkA=0, shrinkB=2))
        placed.append(t.get_window_extent(renderer))
        texts.append(t)
    return texts


def overlaps(texts):
    """Pairs of the given Text artists whose drawn boxes overlap (empty when the layout is clean)."""
    if not texts:
        return []
    renderer = texts[0].figure.canvas.get_renderer()
    boxes = [t.get_window_extent(renderer) for t in texts]
    return [(texts[i].get_text(), texts[j].get_text()) for i, j in itertools.combinations(range(len(texts)), 2)
            if boxes[i].overlaps(boxes[j])]
