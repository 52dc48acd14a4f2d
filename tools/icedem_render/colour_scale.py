"""One colour scale for every frame of a run, so a movie does not flicker:
damage 0..1; contact force and speed 0..the 99th percentile over the frames
(a few debris particles or contact spikes would wash out the rest)."""
import numpy as np

from .run_data import read_snapshot


def colour_range(snaps, field):
    if field == "damage":
        return 0.0, 1.0
    tops = []
    for s in snaps:
        _, data, boundary = read_snapshot(s, field)
        inner = data[~boundary]
        if inner.size:
            tops.append(np.percentile(inner, 99.0))
    top = max(tops) if tops else 0.0
    return 0.0, (top if top > 0.0 else 1.0)
