"""Spectral and correlation estimates, all from scipy.signal.

* Welch power spectral density with MATLAB pwelch's defaults (the paper used
  pwelch, MATLAB 2009a) where the record allows them: 8 segments with 50 % overlap,
  segment length L = fix(N / (8 - 7 * 0.5)) = fix(N / 4.5), noverlap =
  fix(0.5 L), a symmetric Hamming window (MATLAB's hamming(L)),
  nfft = max(256, 2^nextpow2(L)), one-sided density scaling (units^2/Hz).
  One deliberate difference, documented in docs/analysis.md: each segment's
  mean is removed (detrend='constant') so that the mean ice load does not
  leak into the low-frequency bins; --detrend none restores pwelch exactly.
  A record too short for 8 segments that each hold two natural periods gets
  fewer segments (auto_segments), and the output says so;
* magnitude-squared coherence (scipy.signal.coherence) with the same segments;
* the biased, normalised autocorrelation (scipy.signal.correlate, FFT method)
  and its first non-zero-lag peak, the periodicity evidence of the regime rules;
* a zero-phase Butterworth low-pass used before the autocorrelation.
"""

import math
from dataclasses import dataclass

import numpy as np
from scipy import signal

from .errors import InputError

#: fewest samples per Welch segment accepted; fewer gives a spectrum of a
#: handful of bins, useless for finding a peak
MIN_SEGMENT_SAMPLES = 32
#: MATLAB pwelch's segment count, used whenever the record is long enough
DEFAULT_SEGMENTS = 8


@dataclass
class WelchOptions:
    """Welch settings; the defaults are MATLAB pwelch's. segments None means
    "automatic": 8 where the record allows it (auto_segments)."""

    segments: int = None
    overlap: float = 0.5
    window: str = "hamming"
    nperseg: int = None     # overrides `segments` when given
    nfft: int = None        # default max(256, next power of two >= nperseg)
    detrend: str = "constant"

    def describe(self):
        count = self.segments or DEFAULT_SEGMENTS
        return (f"{count} segments" if not self.nperseg else f"segments of {self.nperseg} samples") + \
            f", {self.overlap * 100:g} % overlap, {self.window} window, detrend {self.detrend}"


@dataclass
class Spectrum:
    f: np.ndarray
    p: np.ndarray
    fs: float
    nperseg: int
    noverlap: int
    nfft: int
    segments: int           # segments actually averaged

    @property
    def bin_width(self):
        """Spacing of the frequency bins, fs / nfft (Hz)."""
        return self.fs / self.nfft

    @property
    def resolution(self):
        """True resolution of one segment, fs / nperseg (Hz)."""
        return self.fs / self.nperseg

    @property
    def segment_duration(self):
        return self.nperseg / self.fs


def _window(name, length):
    """MATLAB's windows are symmetric (hamming(L)); scipy's get_window is
    periodic unless fftbins=False. "tukey,0.5" passes a parameter."""
    parts = [p.strip() for p in str(name).split(",")]
    spec = parts[0] if len(parts) == 1 else (parts[0], *[float(p) for p in parts[1:]])
    try:
        return signal.get_window(spec, length, fftbins=False)
    except (ValueError, TypeError) as exc:
        raise InputError(f"unknown Welch window '{name}' ({exc})") from None


def welch_parameters(n, opts, fs=None, what="the spectrum"):
    """Segment length, overlap and nfft for a record of n samples, following
    MATLAB pwelch (welchparse): L = fix(N / (K - (K - 1) r)), noverlap = fix(r L),
    nfft = max(256, 2^nextpow2(L))."""
    if not 0.0 <= opts.overlap < 1.0:
        raise InputError(f"Welch overlap must be in [0, 1), got {opts.overlap:g}")
    if opts.nperseg:
        length = int(opts.nperseg)
        if length > n:
            raise InputError(f"record too short for {what}: {n} samples in the analysis window, "
                             f"but segments of {length} samples were asked for")
    else:
        count = DEFAULT_SEGMENTS if opts.segments is None else opts.segments
        if count < 1:
            raise InputError(f"Welch needs at least 1 segment, got {count}")
        length = int(n / (count - (count - 1) * opts.overlap))
    if length < MIN_SEGMENT_SAMPLES:
        count = DEFAULT_SEGMENTS if opts.segments is None else opts.segments
        per = count - (count - 1) * opts.overlap
        needed = math.ceil(MIN_SEGMENT_SAMPLES * per) if not opts.nperseg else MIN_SEGMENT_SAMPLES
        dur = f" ({n / fs:.3g} s)" if fs else ""
        raise InputError(f"record too short for {what}: the analysis window has {n} samples{dur}, "
                         f"giving Welch segments of {length} samples; at least {MIN_SEGMENT_SAMPLES} "
                         f"per segment are needed, i.e. a window of at least {needed} samples "
                         f"({opts.describe()})")
    noverlap = int(opts.overlap * length)
    nfft = int(opts.nfft) if opts.nfft else max(256, 1 << (length - 1).bit_length())
    if nfft < length:
        raise InputError(f"Welch nfft ({nfft}) is shorter than the segment ({length} samples)")
    return length, noverlap, nfft


def segments_fitting(n, overlap, min_length):
    """Largest segment count K whose pwelch segments, L = N / (K - (K-1) r),
    hold at least min_length samples: K <= (N / min_length - r) / (1 - r)."""
    return int(math.floor((n / float(min_length) - overlap) / (1.0 - overlap) + 1e-9))


def auto_segments(n, fs, opts, natural_frequency=0.0, min_periods=2.0):
    """Welch options for a window of n samples, and a note (None when pwelch's
    defaults are kept). With automatic segments (opts.segments None, no
    nperseg) the count is 8, lowered until every segment holds min_periods
    natural periods (a compliant pile) and MIN_SEGMENT_SAMPLES samples, but
    never below 1: a short record gets fewer, shorter segments (coarser
    frequency bins, noisier estimate) rather than a refusal."""
    if opts.nperseg or opts.segments is not None:
        return opts, None
    needed = MIN_SEGMENT_SAMPLES
    reason = f"{MIN_SEGMENT_SAMPLES} samples"
    if natural_frequency > 0:
        periods = int(math.ceil(min_periods * fs / natural_frequency))
        if periods > needed:
            needed, reason = periods, f"{min_periods:g} natural periods ({periods / fs:.3g} s)"
    count = max(1, min(DEFAULT_SEGMENTS, segments_fitting(n, opts.overlap, needed)))
    adapted = WelchOptions(segments=count, overlap=opts.overlap, window=opts.window,
                           nperseg=None, nfft=opts.nfft, detrend=opts.detrend)
    if count == DEFAULT_SEGMENTS:
        return adapted, None
    note = (f"Welch segments adapted to the record: K = {count} in pwelch's rule instead of "
            f"{DEFAULT_SEGMENTS}, so that each segment holds {reason}")
    return adapted, note


def _detrend(opts):
    if opts.detrend in ("none", "false", False, None):
        return False
    if opts.detrend not in ("constant", "linear"):
        raise InputError(f"unknown detrend '{opts.detrend}' (constant, linear or none)")
    return opts.detrend


def welch(x, fs, opts, what="the spectrum"):
    """One-sided Welch PSD of x (units^2/Hz)."""
    x = np.asarray(x, dtype=float)
    length, noverlap, nfft = welch_parameters(x.size, opts, fs, what)
    f, p = signal.welch(x, fs=fs, window=_window(opts.window, length), nperseg=length,
                        noverlap=noverlap, nfft=nfft, detrend=_detrend(opts),
                        return_onesided=True, scaling="density")
    segments = (x.size - noverlap) // (length - noverlap)
    return Spectrum(f=f, p=p, fs=fs, nperseg=length, noverlap=noverlap, nfft=nfft, segments=segments)


def lowest_trusted_frequency(spec):
    """Below two segment resolutions (2 fs / L, the half-width of the Hamming
    main lobe) a bin holds leakage of the removed mean/trend, not a vibration."""
    return 2.0 * spec.resolution


def dominant_frequency(spec, f_min=None):
    """Frequency of the PSD maximum above f_min (default: lowest trusted)."""
    f_min = lowest_trusted_frequency(spec) if f_min is None else f_min
    mask = spec.f >= f_min
    if not mask.any() or not np.any(spec.p[mask] > 0):
        return None
    return float(spec.f[mask][np.argmax(spec.p[mask])])


def coherence_at(x, y, fs, opts, freq):
    """Magnitude-squared coherence of x and y at the bin nearest freq, with
    the Welch segments of `opts`; None where it is undefined (a constant
    signal has no spectrum to correlate)."""
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    if freq is None or np.ptp(x) == 0 or np.ptp(y) == 0:
        return None
    length, noverlap, nfft = welch_parameters(x.size, opts, fs, "the coherence")
    with np.errstate(invalid="ignore", divide="ignore"):
        f, c = signal.coherence(x, y, fs=fs, window=_window(opts.window, length), nperseg=length,
                                noverlap=noverlap, nfft=nfft, detrend=_detrend(opts))
    value = float(c[np.argmin(np.abs(f - freq))])
    return value if np.isfinite(value) else None


def lowpass(x, fs, cutoff):
    """Zero-phase 4th-order Butterworth low-pass (sosfiltfilt: no phase lag,
    so periods are unchanged). cutoff None or above 0.45 fs: returned as is."""
    x = np.asarray(x, dtype=float)
    if cutoff is None or cutoff <= 0 or cutoff >= 0.45 * fs:
        return x
    sos = signal.butter(4, cutoff, btype="low", fs=fs, output="sos")
    mean = x.mean()
    return signal.sosfiltfilt(sos, x - mean) + mean


def autocorrelation(x):
    """Biased autocorrelation normalised to 1 at lag 0,
    r[k] = sum_i (x_i - m)(x_{i+k} - m) / (N var); None for a constant signal.
    The biased form is used because it is the one with bounded variance at
    large lags (Box & Jenkins)."""
    x = np.asarray(x, dtype=float)
    x = x - x.mean()
    energy = float(np.dot(x, x))
    if energy == 0.0:
        return None
    r = signal.correlate(x, x, mode="full", method="fft")[x.size - 1:]
    return r / energy


@dataclass
class AcfPeak:
    period: float      # s, None when no peak
    height: float      # r at that lag, 0 when no peak


#: a bump of the autocorrelation smaller than this is estimation noise
#: (the standard error of r for white noise is 1/sqrt(N), < 0.02 here)
ACF_MIN_PROMINENCE = 0.1


def first_acf_peak(x, fs):
    """First peak of the autocorrelation after its first zero crossing, with
    a prominence of at least ACF_MIN_PROMINENCE, at lags up to N/2 (so that
    at least two periods are in the window). The period is refined by a
    parabola through the three samples at the peak."""
    r = autocorrelation(x)
    if r is None:
        return AcfPeak(None, 0.0)
    max_lag = r.size // 2
    below = np.nonzero(r[:max_lag] <= 0.0)[0]
    if below.size == 0:
        return AcfPeak(None, 0.0)
    start = int(below[0])
    peaks, _ = signal.find_peaks(r[start:max_lag], prominence=ACF_MIN_PROMINENCE)
    if peaks.size == 0:
        return AcfPeak(None, 0.0)
    k = start + int(peaks[0])
    a, b, c = r[k - 1], r[k], r[k + 1]
    denom = a - 2.0 * b + c
    shift = 0.5 * (a - c) / denom if denom != 0 else 0.0
    return AcfPeak(period=(k + shift) / fs, height=float(b))
