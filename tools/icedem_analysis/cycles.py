"""Load cycles in the time domain (docs/analysis.md, section 5).

The evidence of intermittent crushing is read off the load history itself,
cycle by cycle, so that a window holding only one to three long cycles is
judged as an engineer would judge it by eye: where the load builds up and
drops, how long the rise takes against the drop (a saw-tooth rises slowly and
drops suddenly), whether the bond failures burst in the drops, and whether
the pile moves with the ice while the load builds up.

Cycles are the swings of the load (low-passed at CYCLE_LOWPASS f_n) of at
least CYCLE_SWING of its range, found by a zigzag
(alternating extremes, each swing at least that large): it needs no
assumption on the number of cycles in the window.
"""

from dataclasses import dataclass, field

import numpy as np

#: a load cycle rises and drops by at least this share of the load range
#: (1st to 99th percentile of the low-passed load). The cycles of a
#: saw-tooth span the whole range; after the low-pass the bumps of single
#: bond breaks are a few per cent of it. 0.4 also keeps cycles of unequal
#: height (a peak of 70 % of the highest one over a common trough).
CYCLE_SWING = 0.4
#: rise and drop are timed between these levels of the swing (10 % / 90 %,
#: the usual rise-time definition): the slow approach to the trough after a
#: drop (the paper's Fig. 15, 223-224.5 s) does not count as drop
LOW_LEVEL, HIGH_LEVEL = 0.1, 0.9
#: the range of the low-passed load is taken between these percentiles, so
#: that a single spike does not set it
RANGE_PERCENTILES = (1.0, 99.0)
#: the load is low-passed at this many natural frequencies (zero-phase
#: Butterworth, as for the autocorrelation) before its cycles are read: the
#: regimes are about the load on the time scale the pile answers, and the
#: spikes of a collapsing contact within a failure (a whole swing up and
#: down in a fraction of a period) are not loading phases. A saw-tooth drop
#: then takes at least ~1/(4 f_n), still well under an ICR rise (> 1.25/f_n).
CYCLE_LOWPASS = 2.0
#: failure bursts: the bond failures per sample are averaged over this many
#: natural periods (a quarter: the paper's unloading, 2 s of the 3.5 s
#: period, stays one burst; the spring-back of a drop lasts about half a
#: period)
BURST_SMOOTHING = 0.25
#: a burst is where that average reaches this share of its highest value in
#: the window, and at least BURST_OVER_MEDIAN x its median: a failure rate
#: steady in time (random crushing) then has its whole window above the
#: level, one region, never a train of bursts. The failure events of one
#: record differ tenfold: the coarse wind turbine at 0.04 m/s fails with
#: 2,000-2,700 failures where a fresh edge gives way and 380-450 in a
#: partial failure (averages 11-15 % of the highest); all are cycles
BURST_LEVEL = 0.1
BURST_OVER_MEDIAN = 2.0
#: regions above the level closer than this many natural periods are one
#: burst (a failure event's rate flickers about the level)
BURST_MERGE = 0.5


@dataclass
class Cycle:
    peak: int                # sample index of the peak
    trough_before: int       # index of the trough before it (0: window start)
    trough_after: int        # index of the trough after it
    rise_s: float            # 10 % -> 90 % of the rise
    drop_s: float            # 90 % -> 10 % of the drop
    rise_partial: bool       # the rise began before the window
    drop_span: tuple         # (first, last + 1) sample of the drop, 90 % -> 10 %
    rise_span: tuple         # (trough_before, peak + 1)


@dataclass
class Cycles:
    swing: float                         # N, the swing threshold used
    cycles: list = field(default_factory=list)   # one per load drop
    peak_times: list = field(default_factory=list)   # s, record time
    period: float = None                 # s, median peak-to-peak spacing (>= 2 drops)
    period_cv: float = None              # std / mean of the spacings (>= 3 drops)
    longest_rise: float = None           # s, longest trough-to-peak time (a period lower bound)
    shape_ratio: float = None            # median rise / drop time
    shape_from_partial: bool = False     # only partial rises were available (ratio is a lower bound)
    failure_ratio: float = None          # failure rate in the drops / rate outside them
    failures_in_drops: float = None      # share of the window's failures that fall in the drops
    drop_time_share: float = None        # share of the window taken by the drops
    moving_in_rises: float = None        # share of rise time with |v_rel| < fraction V (v_rel as given)
    burst_times: list = field(default_factory=list)  # s, record time: bursts of bond failures
    burst_period: float = None           # s, median spacing of the bursts (>= 2)
    burst_cv: float = None               # std / mean of their spacings (>= 3 bursts)
    drops_with_burst: int = 0            # drops with a burst within their drop or BURST_MERGE periods

    @property
    def count(self):
        return len(self.cycles)


def zigzag(x, delta):
    """Alternating turning points of x whose swings are all >= delta.
    Returns a list of (index, kind), kind 'max' or 'min', each confirmed by a
    later swing of delta the other way, then ('end_min', i) for the lowest
    point after the last peak when the record ends falling (so a window that
    ends mid-drop still has the drop, with its lowest point so far)."""
    x = np.asarray(x, dtype=float)
    turns = []
    i_hi = i_lo = 0
    trend = 0      # +1 rising, -1 falling, 0 not yet known
    for i in range(1, x.size):
        v = x[i]
        if trend >= 0 and v > x[i_hi]:
            i_hi = i
        if trend <= 0 and v < x[i_lo]:
            i_lo = i
        if trend >= 0 and x[i_hi] - v >= delta:
            turns.append((i_hi, "max"))
            trend, i_lo = -1, i
        elif trend <= 0 and v - x[i_lo] >= delta:
            turns.append((i_lo, "min"))
            trend, i_hi = 1, i
    if trend == -1:
        turns.append((i_lo, "end_min"))
    return turns


def _level_times(x, a, b, low, high, rising):
    """Indices (start, stop) of a rise from x[a] to x[b] (rising) or a drop
    from x[a] to x[b]: the last crossing of the start level and the first
    crossing of the end level after it."""
    seg = x[a:b + 1]
    if rising:
        lo_level, hi_level = x[a] + low * (x[b] - x[a]), x[a] + high * (x[b] - x[a])
        below = np.flatnonzero(seg <= lo_level)
        start = int(below[-1]) if below.size else 0
        above = np.flatnonzero(seg[start:] >= hi_level)
        stop = start + (int(above[0]) if above.size else seg.size - 1 - start)
    else:
        hi_level, lo_level = x[b] + high * (x[a] - x[b]), x[b] + low * (x[a] - x[b])
        below = np.flatnonzero(seg <= lo_level)
        stop = int(below[0]) if below.size else seg.size - 1
        above = np.flatnonzero(seg[:stop + 1] >= hi_level)
        start = int(above[-1]) if above.size else 0
    return a + start, a + stop


def _spacing(times):
    """(median spacing, its coefficient of variation) of event times: the
    median from 2 events, the CV (std / mean) from 3; None where too few."""
    if len(times) < 2:
        return None, None
    spacings = np.diff(times)
    cv = float(spacings.std() / spacings.mean()) if spacings.size >= 2 else None
    return float(np.median(spacings)), cv


def failure_bursts(failures, fs, natural_frequency):
    """Sample indices of the bursts of bond failures in a window: the
    failures per sample averaged over BURST_SMOOTHING natural periods, the
    regions where the average reaches the burst level (BURST_LEVEL of its
    highest value and BURST_OVER_MEDIAN x its median), merged when closer
    than BURST_MERGE periods; each burst at its highest average. The
    unloading of an intermittent-crushing cycle is such a burst (the paper's
    Fig. 15: the failures "vary near a small value" while the load builds,
    and peak when the pile springs back), also where a partial failure
    drops the load by less than a whole cycle's swing."""
    f = np.asarray(failures, dtype=float)
    if f.size < 3 or natural_frequency is None or natural_frequency <= 0 or f.max() <= 0:
        return []
    # (at most the window: np.convolve's "same" has the longer input's length)
    width = min(f.size, max(1, int(round(BURST_SMOOTHING / natural_frequency * fs))))
    rate = np.convolve(f, np.ones(width) / width, mode="same")
    level = max(BURST_LEVEL * rate.max(), BURST_OVER_MEDIAN * float(np.median(rate)))
    above = rate >= level
    if not above.any():
        return []
    change = np.flatnonzero(np.diff(above.astype(np.int8))) + 1
    edges = np.concatenate(([0], change, [above.size]))
    regions = [(a, b) for a, b in zip(edges[:-1], edges[1:]) if above[a]]
    gap = BURST_MERGE / natural_frequency * fs
    merged = []
    for a, b in regions:
        if merged and a - merged[-1][1] < gap:
            merged[-1] = (merged[-1][0], b)
        else:
            merged.append((a, b))
    return [int(a + np.argmax(rate[a:b])) for a, b in merged]


def load_cycles(smooth, failures, v_rel, fs, moving_threshold=None, t0=0.0,
                natural_frequency=None):
    """Cycles of the low-passed load `smooth` (CYCLE_LOWPASS natural
    frequencies in the analysis), with the failures per sample and the
    relative velocity of the same window. moving_threshold: |v_rel| below it
    counts as moving with the ice (None: not evaluated); t0: time of the
    window's first sample (peak times are given in record time);
    natural_frequency: for the failure bursts (None: not evaluated)."""
    x = np.asarray(smooth, dtype=float)
    lo, hi = np.percentile(x, RANGE_PERCENTILES) if x.size else (0.0, 0.0)
    result = Cycles(swing=float(CYCLE_SWING * (hi - lo)))
    bursts = failure_bursts(failures, fs, natural_frequency)
    result.burst_times = [t0 + i / fs for i in bursts]
    result.burst_period, result.burst_cv = _spacing(result.burst_times)
    if x.size < 3 or hi <= lo:
        return result
    turns = zigzag(x, result.swing)
    dt = 1.0 / fs
    for k, (i, kind) in enumerate(turns):
        if kind != "max":
            continue
        # every peak is followed by a turn (a trough or the end of the record)
        after = turns[k + 1][0]
        # trough before: the previous turn, or the lowest point before the first peak
        start = turns[k - 1][0] if k > 0 else int(np.argmin(x[:i + 1]))
        # the rise is complete when the load fell into its trough by a whole swing within
        # the window; otherwise the trough may be where the window cut a rise short
        partial = bool(start == 0 or float(x[:start].max()) - x[start] < result.swing)
        r0, r1 = _level_times(x, start, i, LOW_LEVEL, HIGH_LEVEL, rising=True)
        d0, d1 = _level_times(x, i, after, LOW_LEVEL, HIGH_LEVEL, rising=False)
        result.cycles.append(Cycle(
            peak=i, trough_before=start, trough_after=after,
            rise_s=max(r1 - r0, 1) * dt, drop_s=max(d1 - d0, 1) * dt,
            rise_partial=partial, drop_span=(d0, d1 + 1), rise_span=(start, i + 1)))
    if not result.cycles:
        return result
    result.peak_times = [t0 + c.peak * dt for c in result.cycles]
    result.longest_rise = max((c.peak - c.trough_before) * dt for c in result.cycles)
    result.period, result.period_cv = _spacing(result.peak_times)
    complete = [c for c in result.cycles if not c.rise_partial]
    used = complete or result.cycles
    result.shape_from_partial = not complete
    result.shape_ratio = float(np.median([c.rise_s / c.drop_s for c in used]))
    _failures_in_drops(result, np.asarray(failures, dtype=float), x.size, fs)
    if bursts:
        near = BURST_MERGE / natural_frequency * fs
        result.drops_with_burst = sum(
            1 for c in result.cycles
            if any(c.drop_span[0] - near <= b <= c.drop_span[1] + near for b in bursts))
    if moving_threshold is not None:
        rising = np.zeros(x.size, dtype=bool)
        for c in result.cycles:
            rising[c.rise_span[0]:c.rise_span[1]] = True
        moving = np.abs(np.asarray(v_rel)) < moving_threshold
        result.moving_in_rises = float(moving[rising].mean()) if rising.any() else None
    return result


def _failures_in_drops(result, failures, n, fs):
    """Failure rate inside the drops (90 % -> 10 %) against the rate in the
    rest of the window: above 1 the failures concentrate where the load drops."""
    in_drop = np.zeros(n, dtype=bool)
    for c in result.cycles:
        in_drop[c.drop_span[0]:c.drop_span[1]] = True
    total = float(failures.sum())
    t_in = in_drop.sum() / fs
    t_out = (n - in_drop.sum()) / fs
    result.drop_time_share = float(in_drop.mean())
    if total <= 0:
        return
    f_in = float(failures[in_drop].sum())
    result.failures_in_drops = f_in / total
    rate_in = f_in / t_in if t_in > 0 else 0.0
    rate_out = (total - f_in) / t_out if t_out > 0 else 0.0
    result.failure_ratio = rate_in / rate_out if rate_out > 0 else float("inf")
