"""Ice-induced vibration regime from the evidence (docs/analysis.md, section 5).

ISO 19906 (dynamic ice actions, 8.2.6 / A.8.2.6), Kärnä, Sodhi and Hendrikse distinguish, for a compliant
vertical structure crushing level ice:
  intermittent crushing (ICR), low ice speed: saw-tooth load whose period is
      much longer than the natural period; during loading the structure moves
      with the ice (relative velocity near zero), then the ice fails and the
      structure springs back;
  frequency lock-in (FLI), intermediate speed: periodic response at or just
      below the natural frequency, relative velocity near zero for part of
      every cycle;
  continuous brittle crushing (CBR), high speed: random broadband load, no
      dominant periodicity of the load.
All three presume that the ice crushes against the structure without pause.
Two verdicts say where it does not: no_interaction (the pile is barely
touched) and intermittent_contact (separate impacts, the pile free most of
the time). The paper (Section 4) uses "self-excited vibration" for its
periodic low-speed case (v = 0.04 m/s) and "random vibration" for v >= 0.2 m/s.

The rules below are applied in order; every threshold is a named constant.
Each verdict carries a confidence (high, medium, low) lowered by named
caveats: evidence near a threshold, few cycles, a short record.
"""

from dataclasses import dataclass, field

from . import cycles as cycles_mod

CBR = "continuous_brittle_crushing"
ICR = "intermittent_crushing"
FLI = "frequency_lock_in"
NO_INTERACTION = "no_interaction"
INTERMITTENT_CONTACT = "intermittent_contact"
INDETERMINATE = "indeterminate"
#: a sweep's record shorter than statistics.MIN_WINDOW_PERIODS: its loads and
#: displacements are given, its regime is not judged
TOO_SHORT = "record_too_short"
NOT_APPLICABLE = "not_applicable"

#: contact: below this share of the window with pile_contacts > 0 the pile
#: is "barely touched": the ice is away from it nine tenths of the time, the
#: few contacts carry no crushing regime (the demo's train of impacts is in
#: contact 26 % of the time, sustained crushing ~100 %)
NO_CONTACT_SHARE = 0.10
#: contact: below this share the pile is free more than it is in contact:
#: the ice strikes it in separate impacts; ICR, FLI and CBR all describe
#: ice crushing against the structure without pause
SUSTAINED_CONTACT_SHARE = 0.5
#: continuous brittle crushing keeps the ice bearing on the pile at least
#: this share of the time; less is a caveat of the CBR verdict
CONTINUOUS_CONTACT_SHARE = 0.9
#: intermittent crushing may free the pile while it springs back: the
#: paper's unloading stage is 2 s of its 8.5 s cycle (Fig. 15, 24 %), so the
#: ice bearing on the pile less than this share is a caveat of ICR
ICR_CONTACT_SHARE = 0.75
#: load periodic when its first autocorrelation peak is at least this high.
#: A periodic load over >= 5 cycles gives r ~ 1 - T/N >= 0.8 (biased
#: estimator); band-limited random crushing gives |r| < 0.2 after the
#: first zero crossing. 0.5 sits between the two.
PERIODIC_ACF = 0.5
#: load cycles (cycles.py) are regular when at least this many drops are
#: spaced with a coefficient of variation up to REGULAR_CV: the spacings of
#: the largest excursions of a random load scatter by ~50 % (evidence and an
#: ICR caveat only; periodicity is the autocorrelation's)
REGULAR_MIN_DROPS = 3
#: the failure bursts time the cycles, irregular as they are, when they
#: outnumber the drops by at least this many and every drop has its burst:
#: a drop must swing 40 % of the load range, so on a long record whose range
#: a few large events set (a fresh edge's loading to twice the cycles' load)
#: only those count as drops, and their spacing is the rare events', not the
#: cycle's (the coarse 0.04 m/s record to 228.8 s: 3 drops 51.9 s apart
#: against 14 bursts a median 13.2 s apart)
BURSTS_OUTNUMBER = 2
REGULAR_CV = 0.25
#: lock-in band of the load/response frequency relative to f_n. FLI locks
#: at or slightly below the natural frequency (ISO 19906 dynamic ice
#: actions; Kärnä, Sodhi, Hendrikse); the width of the band is this tool's
#: choice, wide enough for the shift of the apparent frequency by the ice.
LOCK_IN_BAND = (0.8, 1.1)
#: ICR: load frequency below the lock-in band ("period well above the
#: natural period")
ICR_MAX_RATIO = LOCK_IN_BAND[0]
#: |relative_velocity| below this fraction of the ice speed counts as "the
#: structure moves with the ice"
MOVING_WITH_ICE_FRACTION = 0.10
#: FLI: the structure moves with the ice for part of each cycle; a sinusoid
#: of velocity amplitude V spends 14 % of its cycle within 0.1 V of it
FLI_MIN_SHARE = 0.05
#: ICR: the structure moves with the ice during the loading phase, which is
#: most of the cycle (the paper's Fig. 15: 5.5 s of an 8.5 s cycle); random
#: crushing keeps the relative velocity near V (0 % in the paper at 0.2 m/s)
ICR_MIN_SHARE = 0.20
#: ICR in episodes: carried at least this share (but less than ICR_MIN_SHARE)
#: with saw-tooth drops whose failures burst in them is intermittent crushing
#: for part of the window and random crushing between (the transition from
#: ICR to CBR). Random crushing carries the pile ~0 % of the time (0.0 % in
#: icedem's 0.2, 0.5 and 1.0 m/s records, the paper's 0.2 m/s), an ICR cycle
#: most of its loading (the paper's Fig. 15: 5.5 s of 8.5 s); half of ICR's
#: share means ICR cycles fill at least about a sixth of the window
#: (icedem's 0.1 m/s record: 18.7 %, two saw-tooth cycles 24 s apart around
#: 13 s of random crushing)
ICR_EPISODES_MIN_SHARE = 0.10
#: saw-tooth: the load rises (10 -> 90 %) at least this many times slower
#: than it drops (90 -> 10 %); a sinusoid or a symmetric triangle gives 1,
#: the paper's cycle (Fig. 15) about 3 (rise 216-222 s, drop within ~2 s)
SAWTOOTH_RATIO = 2.0
#: failures concentrated in the drops: the failure rate inside the drops is
#: at least this many times the rate in the rest of the window (the paper:
#: "varies near a small value" while loading, a burst in the unloading)
FAILURE_BURST_RATIO = 2.0
#: the pile moves with the ice during most of the rise (the paper's loading
#: stage: relative velocity zero throughout)
MOVING_IN_RISES = 0.5
#: coherence of load and bond failures above this is reported as "failures
#: synchronised with the load" (evidence only, not a rule); it needs this
#: many Welch segments to mean anything (1/K is its value for unrelated signals)
COHERENT = 0.5
COHERENCE_MIN_SEGMENTS = 4
#: record length, in natural periods, below which a verdict built on the
#: spectrum or the autocorrelation loses confidence: 9 periods give pwelch's
#: 8 segments of 2 periods each; below 4 the autocorrelation (lags up to half
#: the window) cannot show two cycles at f_n
FULL_WINDOW_PERIODS = 9.0
SHORT_WINDOW_PERIODS = 4.0
#: a measured value within this relative margin above a threshold it has to
#: pass (or below one it must stay under) counts as "near the threshold"
NEAR = 0.5
#: caveat weights: confidence high with none, medium with one minor, low
#: with two minor or one major
MINOR, MAJOR = 1, 2

PAPER_TERMS = {
    CBR: "random vibration (brittle crushing)",
    ICR: "self-excited vibration (periodic)",
    FLI: "self-excited vibration (periodic, at the natural frequency)",
    NO_INTERACTION: "no ice action (the ice does not reach the pile)",
    INTERMITTENT_CONTACT: "separate impacts, no steady crushing",
    INDETERMINATE: "not matched",
    NOT_APPLICABLE: "fixed structure",
    TOO_SHORT: "not judged (record too short)",
}
ISO_TERMS = {CBR: "CBR", ICR: "ICR", FLI: "FLI", NO_INTERACTION: "-",
             INTERMITTENT_CONTACT: "-", INDETERMINATE: "-", NOT_APPLICABLE: "-", TOO_SHORT: "-"}

#: names accepted for --expect: ours, ISO's abbreviations, the paper's words
_ALIASES = {
    CBR: {CBR, "cbr", "ccr", "continuous_crushing", "continuous", "brittle_crushing",
          "random", "random_vibration", "brittle"},
    ICR: {ICR, "icr", "intermittent"},
    FLI: {FLI, "fli", "lock_in", "lockin", "frequency_lockin", "lock"},
    NO_INTERACTION: {NO_INTERACTION, "no_contact", "untouched", "no_ice_action"},
    INTERMITTENT_CONTACT: {INTERMITTENT_CONTACT, "impacts", "separate_impacts"},
    NOT_APPLICABLE: {NOT_APPLICABLE, "fixed", "fixed_pile", "none"},
    INDETERMINATE: {INDETERMINATE},
}
#: the paper's "self-excited vibration" covers both periodic regimes
_SELF_EXCITED = {"self_excited", "self_excited_vibration", "periodic", "periodic_vibration",
                 "steady_state_vibration"}


def _normalise(name):
    return "_".join(str(name).strip().lower().replace("-", " ").replace("_", " ").split())


def accepted_regimes(name):
    """Set of regimes a user-given name stands for (empty when unknown)."""
    key = _normalise(name)
    if key in _SELF_EXCITED:
        return {ICR, FLI}
    return {regime for regime, names in _ALIASES.items() if key in names}


@dataclass
class Evidence:
    fixed: bool
    natural_frequency: float         # Hz, 0 for a fixed pile
    ice_speed: float                 # m/s
    dominant_frequency: float        # Hz, PSD peak of pile_x (force_x if fixed)
    bin_width: float                 # Hz, PSD bin spacing
    load_period: float               # s, first autocorrelation peak of the load
    load_acf: float                  # its height
    displacement_period: float = None
    displacement_acf: float = 0.0
    moving_with_ice: float = None    # share of time |v_rel| < 0.1 V
    carried_by_ice: float = None     # same, v_rel's running median over one natural period
    coherence: float = None          # load vs bond failures at dominant frequency
    coherence_load_frequency: float = None  # same, at the load frequency
    contact: object = None           # contact.Contact (None: sustained contact assumed)
    cycles: object = None            # cycles.Cycles (None: not evaluated)
    window_periods: float = None     # window length in natural periods
    welch_segments: int = 8          # segments the spectrum averaged
    segment_periods: float = None    # natural periods per Welch segment
    window_note: str = None          # why the window includes the start-up, if it does

    @property
    def acf_frequency(self):
        return 1.0 / self.load_period if self.load_period else None

    @property
    def regular_cycles(self):
        c = self.cycles
        return (c is not None and c.count >= REGULAR_MIN_DROPS and c.period_cv is not None
                and c.period_cv <= REGULAR_CV)

    @property
    def regular_bursts(self):
        """The bond failures burst at regular intervals (at least
        REGULAR_MIN_DROPS bursts, spacing CV <= REGULAR_CV) and every load
        drop has its burst: the cycles of intermittent crushing counted by
        their failures, where a partial failure drops the load by less than
        a whole swing (a drop the zigzag does not count)."""
        c = self.cycles
        return (c is not None and c.count >= 1 and len(c.burst_times) >= REGULAR_MIN_DROPS
                and len(c.burst_times) >= c.count and c.burst_cv is not None
                and c.burst_cv <= REGULAR_CV and c.drops_with_burst == c.count)

    @property
    def cycles_by_bursts(self):
        """The cycle period and count are the failure bursts' (not the
        drops'): the drops are irregular or too few, the bursts regular."""
        return not self.regular_cycles and self.regular_bursts

    @property
    def cycles_by_irregular_bursts(self):
        """The period is the failure bursts' median spacing and the count
        theirs although they are irregular: the drops are irregular or too
        few, the bursts outnumber them by BURSTS_OUTNUMBER and every drop has
        its burst (the drops then are only the largest of the cycles)."""
        c = self.cycles
        return (c is not None and not self.regular_cycles and not self.regular_bursts
                and c.count >= 1 and len(c.burst_times) >= REGULAR_MIN_DROPS
                and len(c.burst_times) >= c.count + BURSTS_OUTNUMBER
                and c.burst_period is not None and c.drops_with_burst == c.count)

    @property
    def cycles_timed_by(self):
        """What the verdict's cycle count and period are read from: "drops",
        "failure_bursts" (regular bursts) or "failure_bursts_irregular"."""
        return ("failure_bursts" if self.cycles_by_bursts else "failure_bursts_irregular"
                if self.cycles_by_irregular_bursts else "drops")

    @property
    def load_periodic(self):
        """By the autocorrelation only: three or four drops spaced evenly by
        chance are common in a random load low-passed near f_n, so regular
        cycles are evidence, not proof, of periodicity."""
        return self.load_period is not None and self.load_acf >= PERIODIC_ACF

    @property
    def load_frequency(self):
        """Frequency of the periodic load; None for a random load."""
        return self.acf_frequency if self.load_periodic else None

    @property
    def load_frequency_source(self):
        return "autocorrelation" if self.load_periodic else None


@dataclass
class Verdict:
    regime: str
    load_character: str
    reason: str
    checks: list = field(default_factory=list)    # (name, value, outcome, rule)
    caveats: list = field(default_factory=list)   # (text, weight)

    @property
    def paper_term(self):
        return PAPER_TERMS[self.regime]

    @property
    def iso_term(self):
        return ISO_TERMS[self.regime]

    @property
    def confidence(self):
        if self.regime in (INDETERMINATE, TOO_SHORT):
            return "low"
        score = sum(w for _, w in self.caveats)
        return "high" if score == 0 else "medium" if score == MINOR else "low"


def _fmt(value, spec=".3g"):
    return "n/a" if value is None else format(value, spec)


def _pct(value):
    return "n/a" if value is None else f"{value * 100:.1f} %"


def _band_outcome(ratio, tol=0.0):
    lo, hi = LOCK_IN_BAND
    if ratio is None:
        return "no frequency"
    if lo - tol <= ratio <= hi + tol:
        return "in the lock-in band"
    return "below the lock-in band" if ratio < lo else "above the lock-in band"


def _near_above(value, threshold):
    """value passes `>= threshold` but by less than the NEAR margin"""
    return value is not None and threshold <= value < threshold * (1.0 + NEAR)


def _contact_checks(ev):
    c = ev.contact
    if c is None:
        return []
    gap = f", mean free interval {_fmt(c.mean_gap_s)} s" if c.mean_gap_s is not None else ""
    episode = f", mean contact {_fmt(c.mean_episode_s)} s" if c.mean_episode_s is not None else ""
    outcome = ("barely touched" if c.share < NO_CONTACT_SHARE else
               "separate impacts" if c.share < SUSTAINED_CONTACT_SHARE else "sustained contact")
    return [("ice-pile contact", f"in contact {_pct(c.share)} of the window, {c.episodes} contact "
             f"episode(s){episode}{gap}", outcome,
             f"barely touched below {NO_CONTACT_SHARE:.0%}, separate impacts below "
             f"{SUSTAINED_CONTACT_SHARE:.0%}")]


def _cycle_checks(ev):
    c = ev.cycles
    if c is None:
        return []
    f_n = ev.natural_frequency
    if c.count == 0:
        return [("load cycles", f"no load drop of at least {c.swing / 1e3:.4g} kN (40 % of the "
                 "load range) in the window", "no cycle", "zigzag of the load low-passed at 2 f_n")]
    if c.period is not None:
        period = (f"period {_fmt(c.period)} s = {c.period * f_n:.3g} natural periods"
                  + (f", spacing CV {_fmt(c.period_cv, '.2f')}" if c.period_cv is not None else ""))
    else:
        period = (f"one drop, the rise before it lasted {_fmt(c.longest_rise)} s = "
                  f"{c.longest_rise * f_n:.3g} natural periods (a lower bound of the period)")
    checks = [("load cycles", f"{c.count} drop(s) at {', '.join(f'{t:.3g}' for t in c.peak_times[:8])}"
               f"{' ...' if c.count > 8 else ''} s; {period}",
               "regular" if ev.regular_cycles else "too few or irregular for a period"
               if c.count < REGULAR_MIN_DROPS else "irregular",
               f"drops of >= 40 % of the load range; regular: >= {REGULAR_MIN_DROPS} drops, "
               f"spacing CV <= {REGULAR_CV}")]
    if c.burst_times:
        n = len(c.burst_times)
        spacing = (f"; spacing {_fmt(c.burst_period)} s = {c.burst_period * f_n:.3g} natural "
                   f"periods" if c.burst_period is not None else "")
        spacing += f", CV {c.burst_cv:.2f}" if c.burst_cv is not None else ""
        outcome = ("regular, a burst in every drop: the cycles by the bursts"
                   if ev.cycles_by_bursts else "regular" if ev.regular_bursts else
                   f"irregular, but {n} against {c.count} drop(s) and a burst in every drop: "
                   "the cycles by the bursts' median spacing" if ev.cycles_by_irregular_bursts else
                   "too few" if n < REGULAR_MIN_DROPS else
                   "irregular" if c.burst_cv is None or c.burst_cv > REGULAR_CV else
                   "regular, but not a burst in every drop")
        checks.append(("failure bursts", f"{n} at {', '.join(f'{t:.3g}' for t in c.burst_times[:8])}"
                       f"{' ...' if n > 8 else ''} s{spacing}; {c.drops_with_burst} of "
                       f"{c.count} drop(s) with a burst", outcome,
                       f"failures averaged over {cycles_mod.BURST_SMOOTHING:g} natural periods "
                       f"reach {cycles_mod.BURST_LEVEL:.0%} of their highest and "
                       f"{cycles_mod.BURST_OVER_MEDIAN:g} x their median; regular: >= "
                       f"{REGULAR_MIN_DROPS}, CV <= {REGULAR_CV}, a burst in every drop; irregular ones time "
                       f"the cycles when they outnumber the drops by {BURSTS_OUTNUMBER}"))
    shape = ("saw-tooth" if c.shape_ratio >= SAWTOOTH_RATIO else "not a saw-tooth")
    checks.append(("saw-tooth shape", f"median rise/drop time {c.shape_ratio:.3g}"
                   + (" (partial rises only: a lower bound)" if c.shape_from_partial else ""),
                   shape, f"saw-tooth if rise (10-90 %) >= {SAWTOOTH_RATIO:g} x drop (90-10 %)"))
    if c.failure_ratio is not None:
        ratio = "all failures" if c.failure_ratio == float("inf") else f"{c.failure_ratio:.3g} x"
        checks.append(("failures in the drops", f"rate in the drops {ratio} the rate elsewhere; "
                       f"{_pct(c.failures_in_drops)} of the failures in {_pct(c.drop_time_share)} of "
                       f"the time", "concentrated in the drops" if c.failure_ratio >=
                       FAILURE_BURST_RATIO else "not concentrated",
                       f"concentrated if >= {FAILURE_BURST_RATIO:g} x"))
    if c.moving_in_rises is not None:
        checks.append(("carried by the ice in the rises", f"{_pct(c.moving_in_rises)} of the rise time",
                       "pile carried by the ice while the load builds" if c.moving_in_rises >=
                       MOVING_IN_RISES else "pile not carried", f">= {MOVING_IN_RISES:.0%}"))
    return checks


def _window_caveats(ev, spectral):
    """Caveats of a short record; `spectral`: the verdict leans on the
    spectrum or the autocorrelation, whose quality the record length sets."""
    caveats = []
    if ev.window_note:
        caveats.append(("the window includes the start-up (" + ev.window_note + ")", MINOR))
    if spectral and ev.window_periods is not None and ev.window_periods < FULL_WINDOW_PERIODS:
        weight = MAJOR if ev.window_periods < SHORT_WINDOW_PERIODS else MINOR
        caveats.append((f"short window: {ev.window_periods:.3g} natural periods (pwelch's 8 segments "
                        f"of 2 periods need {FULL_WINDOW_PERIODS:g}); the spectrum averaged "
                        f"{ev.welch_segments} segment(s)", weight))
    if spectral and ev.segment_periods is not None and ev.segment_periods < 2.0:
        caveats.append((f"the Welch segments hold {ev.segment_periods:.3g} natural periods (< 2): the "
                        "displacement peak is not resolved", MAJOR))
    return caveats


def too_short(periods, needed):
    """The verdict of a sweep's record whose window holds fewer than
    `needed` natural periods: no regime, the statistics only."""
    return Verdict(TOO_SHORT, "not judged",
                   f"the window holds {periods:.3g} natural periods of the pile, fewer than the "
                   f"{needed:g} a regime needs: its loads and displacements are given, its regime "
                   "is not judged (a longer record would be)",
                   [], [(f"{periods:.3g} natural periods", MAJOR)])


def classify(ev):
    """Apply the rules of docs/analysis.md section 5 to the evidence.
    Each check is (name, measured value, outcome, rule)."""
    periodic = ev.load_periodic
    character = "periodic" if periodic else "random"
    checks = _contact_checks(ev)
    checks.append(("load periodicity", f"first ACF peak {_fmt(ev.load_acf, '.2f')} at lag "
                   f"{_fmt(ev.load_period)} s", "periodic" if ev.load_acf >= PERIODIC_ACF and
                   ev.load_period else "not periodic by the autocorrelation",
                   f"periodic if >= {PERIODIC_ACF} (lags up to half the window)"))
    c = ev.contact
    if c is not None and c.share < NO_CONTACT_SHARE:
        caveats = []
        if c.share > 0:
            caveats.append((f"the ice touches the pile {_pct(c.share)} of the window", MINOR))
        if ev.window_note:
            caveats.append((ev.window_note, MINOR))
        what = ("the ice never touches the pile in the window" if not c.touched else
                f"the ice touches the pile only {_pct(c.share)} of the window ({c.episodes} contact "
                f"episode(s))")
        return Verdict(NO_INTERACTION, "no load", f"{what}: no ice-structure interaction, so no ice "
                       "load to speak of and no vibration regime", checks, caveats)
    impacts = c is not None and c.share < SUSTAINED_CONTACT_SHARE
    if impacts:
        character = "separate impacts"
    if ev.fixed:
        return Verdict(NOT_APPLICABLE, character,
                       "fixed pile (pile_fixed = 1): the structure does not move, so there is no "
                       f"vibration regime; the load itself is {character}", checks)
    if impacts:
        caveats = []
        if c.share >= SUSTAINED_CONTACT_SHARE * 0.8:
            caveats.append((f"contact {_pct(c.share)} of the window, near the "
                            f"{SUSTAINED_CONTACT_SHARE:.0%} of sustained contact", MINOR))
        if c.episodes == 1:
            caveats.append(("a single contact episode in the window: one impact, not a train of "
                            "them", MAJOR))
        elif c.episodes < 3:
            caveats.append((f"only {c.episodes} contact episodes in the window", MINOR))
        gap = f", free for {_fmt(c.mean_gap_s)} s between them" if c.mean_gap_s is not None else ""
        return Verdict(INTERMITTENT_CONTACT, character,
                       f"the pile is free {_pct(c.free_share)} of the window: the ice strikes it in "
                       f"{c.episodes} separate impact(s) lasting {_fmt(c.mean_episode_s)} s on average"
                       f"{gap}; there is no sustained crushing, so none of the crushing regimes "
                       "(ICR, FLI, CBR) applies", checks, caveats)
    return _compliant(ev, checks, periodic, character)


def _compliant(ev, checks, periodic, character):
    f_n = ev.natural_frequency
    share = ev.moving_with_ice
    # ICR and CBR judge the pile carried by the ice on v_rel with its ringing
    # taken out; evidence without it (built by hand) falls back on the raw share
    carried = ev.carried_by_ice if ev.carried_by_ice is not None else share
    lo, hi = LOCK_IN_BAND
    f_load = ev.load_frequency
    load_ratio = f_load / f_n if f_load else None
    disp_ratio = ev.dominant_frequency / f_n if ev.dominant_frequency else None
    # the PSD peak is only known to one bin; widen the band by one bin
    tol = ev.bin_width / f_n
    load_band = _band_outcome(load_ratio)
    disp_band = _band_outcome(disp_ratio, tol)
    moving_fli = share is not None and share >= FLI_MIN_SHARE
    moving_icr = carried is not None and carried >= ICR_MIN_SHARE
    if share is None:
        moving = carried_outcome = "ice speed is 0"
    else:
        moving = "enough for FLI" if moving_fli else "too short for FLI"
        carried_outcome = "enough for ICR" if moving_icr else "too short for ICR"
    synchronised = (ev.coherence_load_frequency or 0.0) >= COHERENT
    source = ev.load_frequency_source
    checks += [
        ("load frequency / f_n", f"{_fmt(f_load)} Hz / {f_n:.3g} Hz = {_fmt(load_ratio)}"
         + (f" (from the {source})" if source else ""),
         load_band if periodic else "not used: the load is not periodic",
         f"lock-in band {lo}..{hi}; ICR below {ICR_MAX_RATIO}"),
        ("displacement PSD peak / f_n", f"{_fmt(ev.dominant_frequency)} Hz / {f_n:.3g} Hz = "
         f"{_fmt(disp_ratio)}", disp_band, f"lock-in band {lo}..{hi} +- 1 bin"),
        ("time moving with the ice", f"{_pct(share)} with |v_rel| < {MOVING_WITH_ICE_FRACTION:g} V",
         moving, f"FLI >= {FLI_MIN_SHARE:.0%}"),
        ("time carried by the ice", f"{_pct(carried)} with |v_rel| < {MOVING_WITH_ICE_FRACTION:g} V, "
         "v_rel's running median over one natural period (the pile's ringing taken out)",
         carried_outcome, f"ICR >= {ICR_MIN_SHARE:.0%}; below it and no saw-tooth bursts: CBR"),
    ]
    checks += _cycle_checks(ev)
    checks.append(("coherence load / bond failures", f"{_fmt(ev.coherence, '.2f')} at the dominant "
                   f"frequency, {_fmt(ev.coherence_load_frequency, '.2f')} at the load frequency",
                   "synchronised" if synchronised else "not synchronised" if
                   ev.coherence_load_frequency is not None else "not evaluated",
                   f">= {COHERENT} at the load frequency, with >= {COHERENCE_MIN_SEGMENTS} Welch "
                   "segments; evidence only"))
    load_in_band = load_band == "in the lock-in band"
    disp_in_band = disp_band == "in the lock-in band"
    if periodic and load_in_band and disp_in_band and moving_fli:
        caveats = _window_caveats(ev, spectral=True)
        if source == "autocorrelation" and _near_above(ev.load_acf, PERIODIC_ACF):
            caveats.append((f"load autocorrelation {ev.load_acf:.2f}, near the {PERIODIC_ACF} of a "
                            "periodic load", MINOR))
        if _near_above(share, FLI_MIN_SHARE):
            caveats.append((f"the pile moves with the ice {_pct(share)} of the time, near the "
                            f"{FLI_MIN_SHARE:.0%} of lock-in", MINOR))
        return Verdict(FLI, character, "periodic load and displacement at the natural frequency, "
                       "the pile moving with the ice for part of each cycle: frequency lock-in",
                       checks, caveats)
    icr, why_not_icr = _icr(ev, carried)
    if icr is not None:
        icr.checks = checks
        return icr
    bursts = _saw_tooth_bursts(ev)
    # a load periodic above the lock-in band while the pile never meets the ice speed
    # (no lock-in, m < 5 %) is the ice failing at its own rate, V / f_F per failure
    # length: a property of the ice, not a response of the structure
    ice_rate = (periodic and load_ratio is not None and load_ratio > hi and share is not None
                and share < FLI_MIN_SHARE)
    if ((not periodic or ice_rate) and (carried is None or carried < ICR_MIN_SHARE)
            and not bursts):
        caveats = _window_caveats(ev, spectral=True)
        if ice_rate:
            caveats.append((f"the load is periodic at {load_ratio:.3g} f_n ({f_load:.3g} Hz, first "
                            f"autocorrelation peak {ev.load_acf:.2f}): the ice failing at its own "
                            f"rate, a failure length V / f_F = {ev.ice_speed / f_load:.3g} m, not a "
                            "response of the pile", MINOR))
        if share is not None and share >= FLI_MIN_SHARE:
            caveats.append((f"the pile moves with the ice {_pct(share)} of the time: more than random "
                            f"crushing, where the relative velocity stays near V", MINOR))
        c = ev.contact
        if c is not None and c.share < CONTINUOUS_CONTACT_SHARE:
            caveats.append((f"the ice bears on the pile only {_pct(c.share)} of the window: random "
                            "crushing with contact gaps rather than continuous", MINOR))
        if not ice_rate and ev.load_period is not None and ev.load_acf >= PERIODIC_ACF * 0.8:
            caveats.append((f"load autocorrelation {ev.load_acf:.2f}, near the {PERIODIC_ACF} of a "
                            "periodic load", MINOR))
        still = ("the pile is never carried by the ice" if not carried else
                 f"the pile is carried by the ice only {_pct(carried)} of the time")
        load = ("the load's only periodicity is the ice's own failure rate, far above the "
                "natural frequency, and" if ice_rate else
                "the load has no dominant periodicity (random, broadband) and")
        return Verdict(CBR, "periodic at the ice failure rate" if ice_rate else character,
                       f"{load} {still}: continuous brittle crushing", checks, caveats)
    why = []
    if periodic and not (load_in_band and disp_in_band):
        why.append("load and displacement frequencies not both in the lock-in band")
    if periodic and load_in_band and disp_in_band and not moving_fli:
        why.append("the pile does not move with the ice long enough for lock-in")
    if bursts:
        why.append(f"not random crushing either: the load drops {bursts}")
    if ev.segment_periods is not None and ev.segment_periods < 2.0:
        why.append(f"the Welch segments hold {ev.segment_periods:.3g} natural periods (< 2): the "
                   "displacement peak is not resolved")
    why += why_not_icr
    what = ("periodic load" if periodic else
            f"the pile is carried by the ice {_pct(carried)} of the time")
    return Verdict(INDETERMINATE, character, f"{what}, but neither the FLI nor the ICR rule holds ("
                   + "; ".join(why) + ")", checks)


def _saw_tooth_bursts(ev):
    """Evidence against continuous brittle crushing: a slow build-up of the
    load over more than 1.25 natural periods (the ICR cycle bound), then a
    sudden drop with the failures concentrated in it, is the mechanism of
    intermittent crushing, the ice failing in bursts after a quasi-static
    loading. (Every load drop of crushing ice is a failure event, so drops
    shorter than that, with their failures, are what random crushing is made
    of.) Returns a description, or None when the cycles do not show it."""
    c = ev.cycles
    if (c is None or c.count == 0 or c.shape_ratio < SAWTOOTH_RATIO or c.failure_ratio is None
            or c.failure_ratio < FAILURE_BURST_RATIO):
        return None
    period = c.period if c.period is not None else c.longest_rise
    if period * ev.natural_frequency < 1.0 / ICR_MAX_RATIO:
        return None
    ratio = "all" if c.failure_ratio == float("inf") else f"{c.failure_ratio:.3g} x as many"
    return (f"{c.count} time(s) in a saw-tooth (rising {c.shape_ratio:.3g} x as long as it drops, "
            f"over {period * ev.natural_frequency:.3g} natural periods) with {ratio} bond failures "
            f"per second in the drops as elsewhere")


def _icr(ev, share):
    """The ICR rule: the pile is carried by the ice (`share`: |v_rel| with its
    ringing taken out below 0.1 V) >= 20 % of the time, the load
    builds up slowly and drops suddenly (saw-tooth), at least one drop, cycle
    period (or, with one drop, the rise before it) above 1.25 natural periods.
    Returns (Verdict or None, reasons it fails)."""
    c = ev.cycles
    f_n = ev.natural_frequency
    why = []
    episodes = (share is not None and ICR_EPISODES_MIN_SHARE <= share < ICR_MIN_SHARE
                and _saw_tooth_bursts(ev) is not None)
    if (share is None or share < ICR_MIN_SHARE) and not episodes:
        why.append(f"the pile is carried by the ice {_pct(share)} of the time (ICR needs "
                   f"{ICR_MIN_SHARE:.0%}"
                   + (f", or {ICR_EPISODES_MIN_SHARE:.0%} with saw-tooth drops that burst)"
                      if share is not None and share >= ICR_EPISODES_MIN_SHARE else ")"))
    if c is None or c.count == 0:
        why.append("no load drop in the window (a load still building up: run longer)")
        return None, why
    if c.shape_ratio < SAWTOOTH_RATIO:
        why.append(f"the load rises {c.shape_ratio:.3g} x as long as it drops, not a saw-tooth "
                   f"(>= {SAWTOOTH_RATIO:g})")
    irregular_bursts = ev.cycles_timed_by == "failure_bursts_irregular"
    by_bursts = ev.cycles_timed_by != "drops"
    period = (c.burst_period if by_bursts else c.period if c.period is not None
              else c.longest_rise)
    count = len(c.burst_times) if by_bursts else c.count
    if period * f_n < 1.0 / ICR_MAX_RATIO:
        why.append(f"load cycle {period:.3g} s = {period * f_n:.3g} natural periods, not above "
                   f"{1.0 / ICR_MAX_RATIO:.3g}")
    if why:
        return None, why
    caveats = [w for w in _window_caveats(ev, spectral=False)]
    if count == 1:
        caveats.append(("one load cycle in the window: the period is only bounded from below; a "
                        "longer record would show whether the cycle repeats", MAJOR))
    elif count == 2:
        caveats.append(("two load cycles in the window", MINOR))
    if not by_bursts and c.period_cv is not None and c.period_cv > REGULAR_CV:
        caveats.append((f"irregular cycles (spacing CV {c.period_cv:.2f})", MINOR))
    if irregular_bursts:
        caveats.append((f"irregular cycles (failure-burst spacing CV {c.burst_cv:.2f}; the period "
                        f"is their median spacing, the {c.count} load drop(s) of a whole swing "
                        f"the largest of them)", MINOR))
    if episodes:
        caveats.append((f"the pile is carried by the ice only {_pct(share)} of the window (ICR "
                        f"{ICR_MIN_SHARE:.0%}): the saw-tooth cycles come in episodes, random "
                        "crushing between them (the transition to continuous crushing)", MINOR))
    elif _near_above(share, ICR_MIN_SHARE):
        caveats.append((f"the pile is carried by the ice {_pct(share)} of the time, near the "
                        f"{ICR_MIN_SHARE:.0%} of ICR", MINOR))
    if _near_above(c.shape_ratio, SAWTOOTH_RATIO) or c.shape_from_partial:
        caveats.append((f"saw-tooth shape weak or from partial rises only (rise/drop "
                        f"{c.shape_ratio:.3g})", MINOR))
    if c.failure_ratio is None or c.failure_ratio < FAILURE_BURST_RATIO:
        caveats.append(("the bond failures are not concentrated in the load drops", MINOR))
    touching = ev.contact
    if touching is not None and touching.share < ICR_CONTACT_SHARE:
        caveats.append((f"the ice bears on the pile only {_pct(touching.share)} of the window",
                        MINOR))
    if c.moving_in_rises is not None and c.moving_in_rises < MOVING_IN_RISES:
        caveats.append((f"the pile is carried by the ice only {_pct(c.moving_in_rises)} of the rise time",
                        MINOR))
    cycle = (f"{count} irregular cycles, a median {period:.3g} s ({period * f_n:.3g} natural "
             f"periods) apart, by the failure bursts, {c.count} with a load drop of a whole swing"
             if irregular_bursts else
             f"{count} cycles of {period:.3g} s ({period * f_n:.3g} natural periods) by the "
             f"failure bursts, {c.count} with a load drop of a whole swing" if by_bursts else
             f"{c.count} cycles of {c.period:.3g} s ({c.period * f_n:.3g} natural periods)"
             if c.period is not None else
             f"one cycle, its rise {c.longest_rise:.3g} s ({c.longest_rise * f_n:.3g} natural periods)")
    burst = ("; the bond failures burst in the drops" if c.failure_ratio is not None and
             c.failure_ratio >= FAILURE_BURST_RATIO else "")
    return Verdict(ICR, "periodic saw-tooth" if count >= 2 else "saw-tooth",
                   f"saw-tooth load ({cycle}, rising {c.shape_ratio:.3g} x as long as it drops), the "
                   f"pile carried by the ice {_pct(share)} of the window"
                   + (f" and {_pct(c.moving_in_rises)} of the rise time" if c.moving_in_rises
                      is not None else "")
                   + f"{burst}: intermittent crushing"
                   + (" in episodes, continuous crushing between them" if episodes else ""),
                   [], caveats), []
