"""The start-up failure of a compliant pile (docs/analysis.md, section 1).

A simulated sheet meets the pile with a fresh, straight edge, as level ice
does not after its first failure: the edge bears across the whole contact
width at once, the pile is pushed and carried, and the first failure comes
at a load well above any later one (the wind turbine at 0.04-0.5 m/s: 2.7 MN
at the start-up, at most 0.5-1.2 MN after it). Left in the analysis window
it sets the maximum load and the load range, and the range then hides the
later cycles from the swing rule of the cycle count (cycles.CYCLE_SWING).
This module finds that failure so that the automatic window can begin after
it, where the record leaves room for a steady stage that can be judged.
"""

from dataclasses import dataclass

import numpy as np

from . import contact as contact_mod
from . import cycles, regime, spectra

#: the start-up peak stands out: at least this many times the highest
#: low-passed load after its drop. The regular cycles of intermittent
#: crushing differ by less (the 0.04 m/s wind turbine's later peaks span
#: 0.84-1.17 MN, a factor 1.4), random crushing's highest bursts by about
#: as much; the start-up failures measured stand 1.8-5x above the rest
STANDOUT = 1.5
#: the drop is over when the low-passed load has fallen this share of the
#: way back from the floor to the peak: floor + DROP_LEVEL (peak - floor),
#: the floor being the lower percentile of the cycles' load range
#: (cycles.RANGE_PERCENTILES) of the load after the peak. The 10 % level
#: of the cycles' drop times would wait for the slow approach to the trough
DROP_LEVEL = 0.2
#: the record after the drop must last this many times as long as the
#: start-up took to load (first contact to its peak): were the start-up
#: only the first of regular cycles, the rest would then still hold two
#: of them, and skipping it loses no cycle the verdict needs
REST_FACTOR = 2.0


@dataclass
class StartupFailure:
    t_peak: float         # s, the low-passed load's peak
    peak: float           # N, its value
    t_drop: float         # s, the load down to DROP_LEVEL of the way from its floor
    later_max: float      # N, the highest low-passed load after the drop
    loading_s: float      # s, first contact to the peak

    @property
    def standout(self):
        return self.peak / self.later_max if self.later_max > 0 else float("inf")


def find_startup_failure(hist, i_contact, i_end, natural_frequency, min_rest_s):
    """The start-up failure in rows i_contact .. i_end - 1 (first contact to
    the end of the window), or None where there is none a window should
    skip: the highest low-passed load of those rows, if it stands out
    STANDOUT times above everything after its drop, and the rest lasts at
    least max(REST_FACTOR x its loading time, min_rest_s) with the ice
    bearing on the pile for a sustained share of it (regime.SUSTAINED_CONTACT_SHARE:
    a sheet that fails once and then leaves the pile has no steady stage, its
    one failure is the record). The load is read low-passed as the cycles
    are (cycles.CYCLE_LOWPASS natural frequencies): a failure is a drop the
    pile answers, not the spike of one collapsing contact."""
    t = hist.time[:i_end]
    force = np.asarray(hist.data["force_x"][:i_end], dtype=float)
    if i_contact is None or natural_frequency <= 0 or force.size - i_contact < 3:
        return None
    smooth = spectra.lowpass(force, hist.fs, cycles.CYCLE_LOWPASS * natural_frequency)
    i_peak = i_contact + int(np.argmax(smooth[i_contact:]))
    peak = float(smooth[i_peak])
    if peak <= 0:
        return None
    floor = float(np.percentile(smooth[i_peak:], cycles.RANGE_PERCENTILES[0]))
    below = np.flatnonzero(smooth[i_peak:] < floor + DROP_LEVEL * (peak - floor))
    if not below.size:
        return None     # the record ends before the start-up load has dropped
    i_drop = i_peak + int(below[0])
    loading = float(t[i_peak] - t[i_contact])
    rest = float(t[-1] - t[i_drop])
    if rest < max(REST_FACTOR * loading, min_rest_s):
        return None
    later_max = float(smooth[i_drop:].max())
    if later_max * STANDOUT > peak:
        return None
    touching = contact_mod.contact_evidence(hist.data["pile_contacts"][i_drop:i_end],
                                            force[i_drop:], hist.fs)
    if touching.share < regime.SUSTAINED_CONTACT_SHARE:
        return None
    return StartupFailure(t_peak=float(t[i_peak]), peak=peak, t_drop=float(t[i_drop]),
                          later_max=later_max, loading_s=loading)
