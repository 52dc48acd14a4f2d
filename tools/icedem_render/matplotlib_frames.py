"""The matplotlib picture of one snapshot: the sheet seen from above (x in
the drift direction, y across), each element a disc of its diameter, drawn
upper layer last, coloured by the chosen field; far-field boundary rows in
grey (prescribed, not computed); the pile a dark disc at its displaced
position."""
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import EllipseCollection  # noqa: E402
from matplotlib.patches import Circle  # noqa: E402

from .run_data import FIELDS, read_snapshot  # noqa: E402


def view_box(run, snaps):
    """Fixed limits for every frame: the whole sheet of the first snapshot, the
    pile, and the bulk of the sheet in every frame (2 % of the elements on
    each side left out: debris thrown metres away would shrink the ice to a
    corner of the picture)."""
    d, r_pile = run.element_diameter, 0.5 * run.pile_diameter
    pos, _, _ = read_snapshot(run.snapshots[0], "damage")
    lo, hi = pos[:, :2].min(axis=0), pos[:, :2].max(axis=0)
    for snap in snaps:
        pos, _, _ = read_snapshot(snap, "damage")
        lo = np.minimum(lo, np.percentile(pos[:, :2], 2.0, axis=0))
        hi = np.maximum(hi, np.percentile(pos[:, :2], 98.0, axis=0))
    cx, cy = run.pile_axis
    x0, x1 = min(lo[0], cx - r_pile) - d, max(hi[0], cx + r_pile) + d
    y0, y1 = min(lo[1], cy - r_pile) - d, max(hi[1], cy + r_pile) + d
    return x0, x1, y0, y1


def draw(run, snap, field, vrange, box, path, dpi=120):
    pos, data, boundary = read_snapshot(snap, field)
    order = np.argsort(pos[:, 2], kind="stable")  # lower layer first, upper on top
    pos, data, boundary = pos[order], data[order], boundary[order]
    x0, x1, y0, y1 = box
    width = 9.0
    height = max(3.0, width * (y1 - y0) / (x1 - x0) + 0.9)
    fig, ax = plt.subplots(figsize=(width, height))
    d = run.element_diameter
    inner = ~boundary
    discs = EllipseCollection(np.full(inner.sum(), d), np.full(inner.sum(), d), 0.0, units="xy",
                              offsets=pos[inner, :2], offset_transform=ax.transData,
                              cmap="inferno" if field == "damage" else "viridis",
                              edgecolors="none")
    discs.set_array(data[inner])
    discs.set_clim(*vrange)
    ax.add_collection(discs)
    if boundary.any():
        ax.add_collection(EllipseCollection(np.full(boundary.sum(), d), np.full(boundary.sum(), d),
                                            0.0, units="xy", offsets=pos[boundary, :2],
                                            offset_transform=ax.transData, facecolors="0.75",
                                            edgecolors="none"))
    cx, cy = run.pile_centre(snap.time)
    ax.add_patch(Circle((cx, cy), 0.5 * run.pile_diameter, facecolor="0.15", edgecolor="k",
                        zorder=5))
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m] (drift direction)")
    ax.set_ylabel("y [m]")
    ax.set_title(f"{run.case_name}: t = {snap.time:.3f} s (snapshot {snap.index})")
    fig.colorbar(discs, ax=ax, label=FIELDS[field][1], shrink=0.9)
    fig.tight_layout()
    fig.savefig(path, dpi=dpi)
    plt.close(fig)
