"""Time-domain statistics over the steady stage (docs/analysis.md, section 1-3).

* the analysis window: automatic steady stage, or --from/--to;
* ice load: maximum, mean, load peaks (scipy.signal.find_peaks) and their
  maximum and mean (the paper's Fig. 13a), share of time without load;
* pile displacement: mean, vibration amplitude (paper's Fig. 13b);
* bond failure rate and the share of time the pile moves with the ice, on
  the relative velocity as sampled and on its running median over one
  natural period (the pile carried by the ice, its ringing taken out).
"""

import math
from dataclasses import dataclass, field

import numpy as np
from scipy import ndimage, signal

from . import startup
from .errors import InputError

#: the ice speed has "reached its target" at this fraction of it (end of ramp)
RAMP_FRACTION = 0.99
#: the load has "built up" when it first reaches this fraction of the mean
#: load of the second half of the contact period
LOAD_BUILDUP_FRACTION = 0.5
#: settling time after contact/ramp/build-up, in natural periods of the pile:
#: a free transient decays as exp(-2 pi zeta n); with zeta = 0.15 (Table 2)
#: three periods leave 6 % of it
SETTLING_PERIODS = 3.0
#: a compliant pile's window must hold this many natural periods: fewer
#: leave no vibration to speak of (one Welch segment of two periods is the
#: least that resolves the displacement peak, and a load cycle longer than
#: the natural period cannot repeat in it); the automatic window gives up
#: its settling time before it gets shorter than this
MIN_WINDOW_PERIODS = 2.0
#: default load-peak rule: prominence >= 1 standard deviation of the load,
#: peaks at least 0.1 s apart
PEAK_PROMINENCE_STD = 1.0
PEAK_DISTANCE_S = 0.1
#: load below this fraction of the mean load counts as "no load" (contact gap)
GAP_FRACTION = 0.01
#: default load floor, N: the Bohai field record's load stays above ~20 kN
#: once the ice crushes against the leg (the paper's Fig. 6), the level its
#: hybrid runs are judged by; the share of the window above it is reported
LOAD_FLOOR_N = 20.0e3


@dataclass
class Window:
    """The analysis window: rows i0 .. i1-1."""

    i0: int
    i1: int
    t_start: float
    t_end: float
    automatic: bool
    rule: str
    events: dict = field(default_factory=dict)
    shortened: str = None     # why the automatic window includes the start-up, if it does

    @property
    def n(self):
        return self.i1 - self.i0

    @property
    def duration(self):
        return self.t_end - self.t_start

    def take(self, values):
        return np.asarray(values)[self.i0:self.i1]


def _first_time(t, mask):
    idx = np.nonzero(mask)[0]
    return (float(t[idx[0]]), int(idx[0])) if idx.size else (None, None)


def steady_start(hist, settle=None):
    """Automatic start of the steady stage:
        t_start = max(max(t_contact, t_ramp) + t_settle, t_load)
    t_contact: first row with pile_contacts > 0;
    t_ramp:    first row with ice_speed >= 0.99 V (V = attribute ice_speed);
    t_load:    first row after contact with force_x >= 0.5 * the mean force_x
               of the second half of the record after contact;
    t_settle:  3 natural periods of the pile (0 for a fixed pile), or `settle`.
    The settling lets the free vibration started by the first impact and the
    end of the ramp decay; a slow load build-up (t_load well after contact,
    as in the first cycle of intermittent crushing) is quasi-static and
    starts no transient, so no settling is added after it.
    Returns (t_start, events dict); t_start is None when the ice never
    touches the pile (events["t_contact"] None)."""
    t = hist.time
    target = hist.attrs["ice_speed"]
    t_ramp = float(t[0])
    if target > 0:
        t_ramp, _ = _first_time(t, hist.data["ice_speed"] >= RAMP_FRACTION * target)
        if t_ramp is None:
            raise InputError(f"{hist.path}: no steady stage: ice_speed never reaches "
                             f"{RAMP_FRACTION:.0%} of the target {target:g} m/s in {hist.n} rows "
                             f"({t[-1] - t[0]:g} s); give --from/--to to analyse anyway")
    t_contact, i_contact = _first_time(t, hist.data["pile_contacts"] > 0)
    f_n = hist.attrs["pile_natural_frequency_hz"]
    if settle is None:
        settle = SETTLING_PERIODS / f_n if (not hist.fixed and f_n > 0) else 0.0
    events = {"t_contact": t_contact, "t_ramp": t_ramp, "t_load": None, "t_settle": settle,
              "load_reference": None}
    if t_contact is None:
        return None, events
    force = hist.data["force_x"][i_contact:]
    half = force[force.size // 2:]
    reference = float(half.mean()) if half.size else 0.0
    t_load = t_contact
    if reference > 0:
        found, _ = _first_time(t[i_contact:], force >= LOAD_BUILDUP_FRACTION * reference)
        t_load = found if found is not None else t_contact
    events.update(t_load=t_load, load_reference=reference)
    return max(max(t_contact, t_ramp) + settle, t_load), events


def _indices(hist, t_start, t_end):
    i0 = int(np.searchsorted(hist.time, t_start - 1e-9 * hist.dt, side="left"))
    i1 = int(np.searchsorted(hist.time, t_end + 1e-9 * hist.dt, side="right"))
    return i0, i1


def _periods(hist, duration):
    f_n = hist.attrs["pile_natural_frequency_hz"]
    return duration * f_n if (not hist.fixed and f_n > 0) else None


def _after_startup_failure(hist, t_start, t_end, rule, events):
    """(t_start, rule) moved past the start-up failure of a compliant pile
    (startup.py) where the record leaves room for a steady stage after it:
    its drop plus the settling time, or the drop itself where the settling
    would leave too little (the spring-back is then in the window). The
    failure's times go into events either way (None: none found)."""
    events.update(t_startup_peak=None, startup_peak=None, t_startup_drop=None,
                  startup_standout=None)
    f_n = hist.attrs["pile_natural_frequency_hz"]
    if hist.fixed or f_n <= 0 or events.get("t_contact") is None:
        return t_start, rule
    t = hist.time
    i_contact = int(np.searchsorted(t, events["t_contact"] - 1e-9 * hist.dt, side="left"))
    _, i_end = _indices(hist, t_end, t_end)
    min_rest = MIN_WINDOW_PERIODS / f_n
    failure = startup.find_startup_failure(hist, i_contact, i_end, f_n, min_rest)
    if failure is None or failure.t_drop <= t_start:
        return t_start, rule
    events.update(t_startup_peak=failure.t_peak, startup_peak=failure.peak,
                  t_startup_drop=failure.t_drop, startup_standout=failure.standout)
    needed = max(startup.REST_FACTOR * failure.loading_s, min_rest)
    settle = events["t_settle"]
    what = (f"automatic: after the start-up failure (low-passed load {failure.peak / 1e3:.4g} kN "
            f"at {failure.t_peak:.3f} s, {failure.standout:.2g} x any later load, dropped at "
            f"{failure.t_drop:.3f} s)")
    if t_end - (failure.t_drop + settle) >= needed:
        return failure.t_drop + settle, f"{what} + settling {settle:.3f} s"
    return failure.t_drop, f"{what}, no settling (the record is too short for it)"


def analysis_window(hist, t_from=None, t_to=None, settle=None):
    """The window the statistics are taken over: [--from or automatic start,
    --to or end of record]. The automatic start falls back, in this order:
    the steady stage (steady_start); where that leaves fewer than
    MIN_WINDOW_PERIODS natural periods, the first contact after the ramp
    (the start-up then lies in the window, Window.shortened says so); where
    the ice never touches the pile, or touches it so briefly and late that
    even that window is shorter, the end of the ramp, so that the pile is
    still analysed (and found barely touched). A contact that begins less than
    MIN_WINDOW_PERIODS before the end and lasts to it is refused: the
    interaction has only begun."""
    t = hist.time
    events = {}
    automatic = t_from is None
    shortened = None
    t_end = float(t[-1]) if t_to is None else float(t_to)
    if t_to is not None and not t[0] <= t_end <= t[-1] + 0.5 * hist.dt:
        raise InputError(f"{hist.path}: --to {t_end:g} s is outside the record "
                         f"({t[0]:g} .. {t[-1]:g} s)")
    if automatic:
        t_start, events = steady_start(hist, settle)
        if t_start is None:
            t_start = events["t_ramp"]
            rule = (f"automatic: the ice never touches the pile, so the window runs from the ramp "
                    f"end {t_start:.3f} s")
        else:
            rule = (f"automatic: max(max(first contact {events['t_contact']:.3f} s, ramp end "
                    f"{events['t_ramp']:.3f} s) + settling {events['t_settle']:.3f} s, load "
                    f"build-up {events['t_load']:.3f} s)")
            periods = _periods(hist, t_end - t_start)
            if t_start >= t_end or (periods is not None and periods < MIN_WINDOW_PERIODS):
                early = max(events["t_contact"], events["t_ramp"])
                left = "none" if t_start >= t_end else f"{t_end - t_start:.3g} s"
                shortened = (f"the steady stage ({rule.split(': ', 1)[1]}) would leave {left} of "
                             f"record, fewer than {MIN_WINDOW_PERIODS:g} natural periods; the window "
                             f"starts at the first contact after the ramp instead, so the start-up "
                             f"transient is in it")
                t_start = early
                rule = (f"automatic, shortened record: from max(first contact "
                        f"{events['t_contact']:.3f} s, ramp end {events['t_ramp']:.3f} s), no "
                        f"settling")
                i0, i1 = _indices(hist, t_start, t_end)
                late = _periods(hist, t_end - t_start)
                if i1 - i0 < 2 or (late is not None and late < MIN_WINDOW_PERIODS):
                    if hist.data["pile_contacts"][-1] > 0 and late is not None:
                        # the interaction has only begun when the record ends
                        raise InputError(
                            f"{hist.path}: record too short for a vibration regime: the ice reaches "
                            f"the pile at {events['t_contact']:.3f} s and is still on it when the "
                            f"record ends {t_end - t_start:.3g} s later, fewer than "
                            f"{MIN_WINDOW_PERIODS:g} natural periods "
                            f"({MIN_WINDOW_PERIODS / hist.attrs['pile_natural_frequency_hz']:.3g} s); "
                            f"run longer or give --from/--to")
                    shortened = (f"the ice reaches the pile only {t_end - t_start:.3g} s before the end "
                                 f"of the record (first contact {events['t_contact']:.3f} s), too late "
                                 f"for {MIN_WINDOW_PERIODS:g} natural periods of interaction; the "
                                 f"window runs from the ramp end")
                    t_start = events["t_ramp"]
                    rule = (f"automatic: contact only near the end of the record, from the ramp end "
                            f"{t_start:.3f} s")
        if t_start < t_end:
            moved, rule = _after_startup_failure(hist, t_start, t_end, rule, events)
            if moved > t_start and shortened is not None:
                shortened = ("the pile's spring-back after the start-up failure: the record "
                             "leaves no room to settle after its drop")
            t_start = moved
    else:
        t_start = float(t_from)
        rule = "--from"
    rule += ", to end of record" if t_to is None else ", --to"
    if not automatic and not t[0] - 0.5 * hist.dt <= t_start <= t[-1]:
        raise InputError(f"{hist.path}: --from {t_start:g} s is outside the record "
                         f"({t[0]:g} .. {t[-1]:g} s)")
    if t_start >= t_end:
        if automatic:
            raise InputError(f"{hist.path}: record too short: the window would start at "
                             f"{t_start:.3f} s ({rule.split(', to')[0]}) but the record ends at "
                             f"{t_end:.3f} s ({hist.n} samples); run longer or give --from/--to")
        raise InputError(f"{hist.path}: empty analysis window: --from {t_start:g} s is not before "
                         f"the end {t_end:g} s")
    i0, i1 = _indices(hist, t_start, t_end)
    if i1 - i0 < 2:
        raise InputError(f"{hist.path}: analysis window {t_start:g} .. {t_end:g} s holds "
                         f"{i1 - i0} sample(s); at least 2 are needed")
    return Window(i0=i0, i1=i1, t_start=float(t[i0]), t_end=float(t[i1 - 1]),
                  automatic=automatic, rule=rule, events=events, shortened=shortened)


def load_statistics(force, fs, prominence_std=PEAK_PROMINENCE_STD, distance_s=PEAK_DISTANCE_S,
                    floor=LOAD_FLOOR_N):
    """Ice load statistics. Load peaks: scipy.signal.find_peaks with
    prominence >= prominence_std * std(force) and distance >= distance_s
    (at least one sample); the share of samples with force > floor (N)."""
    force = np.asarray(force, dtype=float)
    sigma = float(force.std())
    prominence = prominence_std * sigma
    distance = max(1, int(round(distance_s * fs)))
    peaks = np.array([], dtype=int)
    if sigma > 0:
        peaks, _ = signal.find_peaks(force, prominence=prominence, distance=distance)
    mean = float(force.mean())
    gap_level = GAP_FRACTION * mean if mean > 0 else 0.0
    return {
        "load_max": float(force.max()),
        "load_mean": mean,
        "load_std": sigma,
        "peak_count": int(peaks.size),
        "peak_load_max": float(force[peaks].max()) if peaks.size else None,
        "peak_load_mean": float(force[peaks].mean()) if peaks.size else None,
        "peak_prominence_N": prominence,
        "peak_distance_s": distance / fs,
        "peak_indices": peaks,
        "load_gap_share": float(np.mean(force <= gap_level)),
        "load_floor_N": float(floor),
        "load_above_floor_share": float(np.mean(force > floor)),
    }


def displacement_statistics(x):
    """Mean displacement and vibration amplitude about the mean point.
    amplitude = sqrt(2) * std(x - mean(x)): the amplitude of a sinusoid with
    the same variance (exact for a harmonic vibration, robust to noise and to
    single extreme excursions, unlike max-min); half the range is reported too."""
    x = np.asarray(x, dtype=float)
    mean = float(x.mean())
    return {
        "mean_displacement": mean,
        "amplitude": math.sqrt(2.0) * float((x - mean).std()),
        "half_range": 0.5 * float(np.ptp(x)),
    }


def failure_rate(hist, window):
    """Bond failures per second over the window, from bond_failures_total
    (failures between the first and last row of the window / its duration)."""
    total = window.take(hist.data["bond_failures_total"])
    if window.duration <= 0:
        return None
    return float(total[-1] - total[0]) / window.duration


def moving_with_ice_share(v_rel, ice_speed, fraction):
    """Share of samples with |relative_velocity| < fraction * ice_speed
    (the structure moves with the ice); None when the ice speed is 0."""
    if ice_speed <= 0:
        return None
    return float(np.mean(np.abs(np.asarray(v_rel)) < fraction * ice_speed))


def period_median(v_rel, fs, natural_frequency):
    """Running median of the relative velocity over one natural period
    (centred, odd length, the edge samples repeated at the ends).

    A pile carried by the ice rings about the ice velocity at its natural
    frequency: the wind turbine at 0.04 m/s rings by +-0.01-0.02 m/s, a
    quarter to a half of V, while the load builds up with the pile following
    the ice (docs/validation.md), so the sampled |v_rel| is below 0.1 V only
    near the crossings. Over a whole natural period the median of a ringing about a
    mean is that mean. It is a median rather than a mean because a mean over
    a window that reaches into a spring-back (v_rel of tens of V) is spoilt
    for half a period on each side of every drop, which would take two
    natural periods out of each loading stage (the paper's is 1.6 natural
    periods long); the median follows the loading value until half the window
    lies beyond the drop (for a ringing of V/2 it loses 0.39 natural periods
    at each end of a loading stage, docs/analysis.md section 5)."""
    v = np.asarray(v_rel, dtype=float)
    width = int(round(fs / natural_frequency)) if natural_frequency > 0 else 1
    width = max(1, min(width, v.size)) | 1
    if width <= 1:
        return v
    return ndimage.median_filter(v, size=width, mode="nearest")
