"""Ice-pile contact over the analysis window (docs/analysis.md, section 5).

Does the ice crush against the pile all the time, or does it strike it in
separate impacts with the pile free in between, or barely touch it? Read
from /history/pile_contacts (particles touching the pile at the sample time)
and /history/force_x: a sample is in contact when particles touch the pile
and the load on it exceeds LOAD_FRACTION of the window's mean load, so that
a few loose fragments resting on the pile after the ice has failed (a load of
a per cent of the crushing load) do not count as the ice bearing on it.
"""

from dataclasses import dataclass

import numpy as np

#: a contact bears load above this fraction of the window's mean load; the
#: same 1 % as the no-load time of the load statistics (statistics.GAP_FRACTION)
LOAD_FRACTION = 0.01


@dataclass
class Contact:
    share: float            # share of samples with pile_contacts > 0
    episodes: int           # runs of consecutive samples in contact
    mean_episode_s: float   # mean duration of an episode, s (None without contact)
    mean_gap_s: float       # mean free interval between two episodes, s (None if < 2 episodes)
    longest_gap_s: float    # longest free interval inside the window, s (edges included)
    touched: bool           # any contact at all in the window

    @property
    def free_share(self):
        return 1.0 - self.share


def _runs(mask):
    """(start, stop) index pairs of the runs of True in mask."""
    padded = np.concatenate(([False], mask, [False]))
    edges = np.flatnonzero(np.diff(padded.astype(np.int8)))
    return edges[0::2], edges[1::2]


def contact_evidence(pile_contacts, force, fs):
    """Contact share and episodes of the window. An episode is a run of
    consecutive samples with contact; a single free sample between two runs
    counts as a separation (samples are instantaneous, docs/output-format.md),
    so at 200 Hz two episodes are at least 5 ms apart."""
    force = np.asarray(force, dtype=float)
    level = LOAD_FRACTION * max(float(force.mean()), 0.0) if force.size else 0.0
    touching = (np.asarray(pile_contacts) > 0) & (force > level)
    n = touching.size
    starts, stops = _runs(touching)
    free_starts, free_stops = _runs(~touching)
    episodes = int(starts.size)
    lengths = (stops - starts) / fs
    inner = [(a, b) for a, b in zip(free_starts, free_stops) if a > 0 and b < n]
    gaps = np.array([(b - a) / fs for a, b in inner])
    all_gaps = (free_stops - free_starts) / fs
    return Contact(
        share=float(touching.mean()) if n else 0.0,
        episodes=episodes,
        mean_episode_s=float(lengths.mean()) if episodes else None,
        mean_gap_s=float(gaps.mean()) if gaps.size else None,
        longest_gap_s=float(all_gaps.max()) if all_gaps.size else 0.0,
        touched=episodes > 0,
    )
