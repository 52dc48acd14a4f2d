"""Analysis of one history file: ties io, statistics, spectra, regime and
iso19906 together and returns a JSON-ready result (SI units) plus the arrays
the plots need."""

import math
from dataclasses import dataclass, field

from . import contact as contact_mod
from . import cycles as cycles_mod
from . import iso19906, regime, spectra, statistics
from .errors import InputError
from .io import read_history

#: autocorrelation low-pass for a compliant pile, in natural frequencies:
#: all three regimes concern frequencies up to ~f_n; the content far above
#: it is the crushing noise of single bond breaks, which would only lower
#: the autocorrelation peak of a periodic load
ACF_CUTOFF_NATURAL_FREQUENCIES = 5.0
#: each Welch segment should hold this many natural periods, or the
#: displacement peak cannot be told from the leakage of its mean; automatic
#: segments are made fewer (longer) until they do
MIN_PERIODS_PER_SEGMENT = 2.0

AMPLITUDE_DEFINITION = "sqrt(2) * std(pile_x - mean(pile_x)) over the analysis window"


@dataclass
class Settings:
    t_from: float = None
    t_to: float = None
    settle: float = None
    welch: spectra.WelchOptions = field(default_factory=spectra.WelchOptions)
    peak_prominence_std: float = statistics.PEAK_PROMINENCE_STD
    peak_distance_s: float = statistics.PEAK_DISTANCE_S
    load_floor: float = statistics.LOAD_FLOOR_N     # N
    moving_fraction: float = regime.MOVING_WITH_ICE_FRACTION
    acf_cutoff: float = None       # Hz; None = automatic, 0 = off
    c_r: float = iso19906.C_R_ARCTIC   # Pa; None = attribute ice_compressive_strength
    iso_edition: int = 2019
    #: a compliant pile's window under statistics.MIN_WINDOW_PERIODS gives its
    #: statistics and the verdict regime.TOO_SHORT instead of an error (sweep,
    #: compare: one short run must not hide the others)
    short_records: bool = False


@dataclass
class Context:
    """What the plots need besides the result dictionary."""

    hist: object
    window: object
    force_psd: object
    displacement_psd: object
    peaks: object


def _clean(value):
    """JSON has no NaN/inf: map them to None."""
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def analyze(path, settings=None):
    """Analyse one history file; returns (result dict, Context)."""
    hist = read_history(path)
    try:
        return _analyze(hist, settings or Settings())
    except InputError as exc:   # name the file in every message
        text = str(exc)
        raise InputError(text if text.startswith(f"{path}:") else f"{path}: {text}") from None


def _analyze(hist, s):
    path = hist.path
    a = hist.attrs
    fixed = hist.fixed
    f_n = a["pile_natural_frequency_hz"]
    if not fixed and f_n <= 0:
        raise InputError(f"{path}: pile_fixed is 0 but pile_natural_frequency_hz is {f_n:g}; a "
                         f"compliant pile needs a positive natural frequency")
    window = statistics.analysis_window(hist, s.t_from, s.t_to, s.settle)
    fs = hist.fs
    force = window.take(hist.data["force_x"])
    disp = window.take(hist.data["pile_x"])
    failures = window.take(hist.data["bond_failures"])
    v_rel = window.take(hist.data["relative_velocity"])

    touching = contact_mod.contact_evidence(window.take(hist.data["pile_contacts"]), force, fs)
    periods = window.duration * f_n if not fixed else None
    sustained = touching.share >= regime.SUSTAINED_CONTACT_SHARE
    short = not fixed and sustained and periods < statistics.MIN_WINDOW_PERIODS
    if short and not s.short_records:
        needed = statistics.MIN_WINDOW_PERIODS / f_n
        raise InputError(f"{path}: record too short for a vibration regime: the analysis window "
                         f"{window.t_start:.3f} .. {window.t_end:.3f} s ({window.n} samples) holds "
                         f"{periods:.3g} natural periods of the pile (f_n = {f_n:.3g} Hz); at least "
                         f"{statistics.MIN_WINDOW_PERIODS:g} ({needed:.3g} s) are needed")
    welch_opts, welch_note = spectra.auto_segments(window.n, fs, s.welch, 0.0 if fixed else f_n,
                                                   MIN_PERIODS_PER_SEGMENT)
    force_psd = spectra.welch(force, fs, welch_opts, "the spectrum of force_x")
    disp_psd = None if fixed else spectra.welch(disp, fs, welch_opts, "the spectrum of pile_x")
    dominant_psd = force_psd if fixed else disp_psd
    f_dom = spectra.dominant_frequency(dominant_psd)
    segment_periods = force_psd.segment_duration * f_n if not fixed else None

    loads = statistics.load_statistics(force, fs, s.peak_prominence_std, s.peak_distance_s,
                                       s.load_floor)
    displacement = statistics.displacement_statistics(disp)
    rate = statistics.failure_rate(hist, window)
    share = statistics.moving_with_ice_share(v_rel, a["ice_speed"], s.moving_fraction)
    # the pile carried by the ice: v_rel with the pile's ringing taken out (ICR, CBR);
    # lock-in is a ringing at f_n, so FLI keeps the velocity as sampled
    v_carried = statistics.period_median(v_rel, fs, f_n) if not fixed else v_rel
    carried = statistics.moving_with_ice_share(v_carried, a["ice_speed"], s.moving_fraction)

    cutoff = s.acf_cutoff
    if cutoff is None:
        cutoff = ACF_CUTOFF_NATURAL_FREQUENCIES * f_n if not fixed else 0.0
    smooth = spectra.lowpass(force, fs, cutoff)
    load_acf = spectra.first_acf_peak(smooth, fs)
    disp_acf = spectra.first_acf_peak(disp, fs) if not fixed else spectra.AcfPeak(None, 0.0)
    threshold = s.moving_fraction * a["ice_speed"] if a["ice_speed"] > 0 else None
    load_cycles = None if fixed else cycles_mod.load_cycles(
        spectra.lowpass(force, fs, cycles_mod.CYCLE_LOWPASS * f_n), failures, v_carried, fs,
        threshold, window.t_start, f_n)
    evidence = regime.Evidence(
        fixed=fixed, natural_frequency=f_n, ice_speed=a["ice_speed"],
        dominant_frequency=f_dom, bin_width=dominant_psd.bin_width,
        load_period=load_acf.period, load_acf=load_acf.height,
        displacement_period=disp_acf.period, displacement_acf=disp_acf.height,
        moving_with_ice=share, carried_by_ice=carried, contact=touching, cycles=load_cycles,
        window_periods=periods, welch_segments=force_psd.segments,
        segment_periods=segment_periods, window_note=window.shortened,
    )
    coherent = force_psd.segments >= regime.COHERENCE_MIN_SEGMENTS
    if coherent:
        evidence.coherence = spectra.coherence_at(force, failures, fs, welch_opts, f_dom)
        evidence.coherence_load_frequency = spectra.coherence_at(
            force, failures, fs, welch_opts, evidence.load_frequency or evidence.acf_frequency)
    verdict = (regime.too_short(periods, statistics.MIN_WINDOW_PERIODS) if short else
               regime.classify(evidence))

    c_r = s.c_r if s.c_r is not None else a.get("ice_compressive_strength")
    if c_r is None or c_r <= 0:
        raise InputError(f"{path}: --cr file asks for attribute ice_compressive_strength, which is "
                         f"missing or not positive")
    iso = iso19906.global_crushing_load(a["ice_thickness"], a["pile_diameter"], c_r, s.iso_edition)
    iso_d = iso.as_dict()
    iso_d["ratio_load_mean"] = loads["load_mean"] / iso.force
    iso_d["ratio_peak_load_max"] = (loads["peak_load_max"] / iso.force
                                    if loads["peak_load_max"] is not None else None)

    result = {
        "file": path,
        "case_name": a["case_name"],
        "failure_model": a["failure_model"],
        "icedem_version": a.get("icedem_version"),
        "rank_count": a.get("rank_count"),
        "ice_speed": a["ice_speed"],
        "ice_thickness": a["ice_thickness"],
        "pile_diameter": a["pile_diameter"],
        "pile_fixed": int(fixed),
        "pile_natural_frequency_hz": f_n,
        "sample_interval": a["sample_interval"],
        "window": {"t_start": window.t_start, "t_end": window.t_end, "duration": window.duration,
                   "samples": window.n, "automatic": window.automatic, "rule": window.rule,
                   "natural_periods": periods, "shortened": window.shortened, **window.events},
        "regime": verdict.regime,
        "regime_confidence": verdict.confidence,
        "regime_caveats": [text for text, _ in verdict.caveats],
        "regime_iso_term": verdict.iso_term,
        "regime_paper_term": verdict.paper_term,
        "regime_reason": verdict.reason,
        "load_character": verdict.load_character,
        "dominant_frequency_hz": f_dom,
        "dominant_frequency_source": "force_x" if fixed else "pile_x",
        "load_max": loads["load_max"],
        "load_max_record": float(hist.data["force_x"].max()),
        "load_mean": loads["load_mean"],
        "load_std": loads["load_std"],
        "peak_load_max": loads["peak_load_max"],
        "peak_load_mean": loads["peak_load_mean"],
        "peak_count": loads["peak_count"],
        "peak_rule": {"prominence_N": loads["peak_prominence_N"],
                      "prominence_std": s.peak_prominence_std,
                      "distance_s": loads["peak_distance_s"]},
        "load_gap_share": loads["load_gap_share"],
        "load_floor": loads["load_floor_N"],
        "load_above_floor_share": loads["load_above_floor_share"],
        "mean_displacement": displacement["mean_displacement"],
        "amplitude": displacement["amplitude"],
        "amplitude_definition": AMPLITUDE_DEFINITION,
        "half_range": displacement["half_range"],
        "bond_failure_rate": rate,
        "psd": {"quantity": "force_x", "units": "N^2/Hz", "nperseg": force_psd.nperseg,
                "noverlap": force_psd.noverlap, "nfft": force_psd.nfft,
                "segments": force_psd.segments, "segments_adapted": welch_note is not None,
                "segments_note": welch_note, "segment_natural_periods": segment_periods,
                "window": s.welch.window,
                "detrend": s.welch.detrend, "bin_width_hz": force_psd.bin_width,
                "resolution_hz": force_psd.resolution,
                "peak_frequency_hz": spectra.dominant_frequency(force_psd)},
        "evidence": {
            "natural_frequency_hz": f_n,
            "dominant_frequency_hz": f_dom,
            "dominant_to_natural": f_dom / f_n if (f_dom and f_n > 0) else None,
            "psd_bin_width_hz": dominant_psd.bin_width,
            "load_acf_period_s": load_acf.period,
            "load_acf_peak": load_acf.height,
            "load_acf_lowpass_hz": cutoff or None,
            "load_periodic": evidence.load_periodic,
            "load_frequency_hz": evidence.load_frequency,
            "load_frequency_source": evidence.load_frequency_source,
            "load_to_natural": (evidence.load_frequency / f_n
                                if (evidence.load_frequency and f_n > 0) else None),
            "displacement_acf_period_s": disp_acf.period,
            "displacement_acf_peak": disp_acf.height,
            "moving_with_ice_share": share,
            "moving_with_ice_threshold": s.moving_fraction * a["ice_speed"],
            "carried_by_ice_share": carried,
            "coherence_load_failures_at_dominant": evidence.coherence,
            "coherence_load_failures_at_load_frequency": evidence.coherence_load_frequency,
            "contact": _contact_dict(touching),
            "cycles": _cycles_dict(load_cycles, f_n, evidence),
            "window_natural_periods": periods,
            "checks": [{"name": n, "value": v, "outcome": o, "rule": r}
                       for n, v, o, r in verdict.checks],
        },
        "iso19906": iso_d,
    }
    if fixed:
        result["regime_note"] = ("fixed pile (pile_fixed = 1): no structural vibration, so no "
                                 f"vibration regime; load character: {verdict.load_character}")
    result = _clean_tree(result)
    return result, Context(hist=hist, window=window, force_psd=force_psd,
                           displacement_psd=disp_psd, peaks=loads["peak_indices"])


def _contact_dict(c):
    return {"share": c.share, "free_share": c.free_share, "episodes": c.episodes,
            "mean_episode_s": c.mean_episode_s, "mean_gap_s": c.mean_gap_s,
            "longest_gap_s": c.longest_gap_s}


def _cycles_dict(c, f_n, ev):
    """Load cycles in SI units; times of the peaks in record time. timed_by:
    what the verdict's cycle count and period are read from (docs/analysis.md
    section 5)."""
    if c is None:
        return None
    return {
        "count": c.count, "swing_N": c.swing,
        "timed_by": ev.cycles_timed_by,
        "peak_times_s": list(c.peak_times),
        "period_s": c.period, "period_natural_periods": c.period * f_n if c.period else None,
        "period_cv": c.period_cv, "longest_rise_s": c.longest_rise,
        "rise_s": [x.rise_s for x in c.cycles], "drop_s": [x.drop_s for x in c.cycles],
        "rise_partial": [x.rise_partial for x in c.cycles],
        "shape_ratio": c.shape_ratio, "shape_from_partial_rises": c.shape_from_partial,
        "failure_rate_ratio_drops": c.failure_ratio,
        "failures_in_drops_share": c.failures_in_drops,
        "drop_time_share": c.drop_time_share,
        "moving_with_ice_in_rises": c.moving_in_rises,
        "failure_burst_times_s": list(c.burst_times),
        "failure_burst_period_s": c.burst_period, "failure_burst_cv": c.burst_cv,
        "drops_with_failure_burst": c.drops_with_burst,
    }


def _clean_tree(obj):
    if isinstance(obj, dict):
        return {k: _clean_tree(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_clean_tree(v) for v in obj]
    return _clean(obj)
