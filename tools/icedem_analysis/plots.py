"""PNG figures (matplotlib, Agg backend: no display needed).

One run:   <stem>_load_displacement.png  load and displacement histories
           <stem>_psd.png                Welch PSD of the ice force (log y)
           <stem>_interaction.png        the paper's Fig. 14-15: load,
                                         displacement, relative velocity and
                                         bond failures per interval vs time
Sweep:     sweep_loads.png, sweep_displacement.png   (paper's Fig. 13 a, b)
           sweep_interaction.png         the paper's Fig. 14: F, D, v_rel and
                                         N against time, one column per
                                         chosen run (--panels)
Compare:   compare_loads.png, compare_psd.png        (paper's Fig. 7 and 9)
Axes in kN, mm, m/s, s, Hz.
"""

import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (after the backend is chosen)
import numpy as np  # noqa: E402

KN = 1e-3    # N -> kN
MM = 1e3     # m -> mm
DPI = 110


def _save(fig, outdir, name):
    os.makedirs(outdir, exist_ok=True)
    path = os.path.join(outdir, name)
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
    return path


def _stem(path):
    return os.path.splitext(os.path.basename(path))[0]


def _title(result):
    return (f"{result['case_name']} ({result['failure_model']}), "
            f"V = {result['ice_speed']:.3g} m/s")


def _log_ylim(ax, f, p, f_top):
    """Scale the log axis to the plotted band only (the bins above f_top
    would otherwise stretch it by decades)."""
    visible = p[(f > 0) & (f <= f_top)]
    visible = visible[visible > 0]
    if visible.size:
        ax.set_ylim(visible.min() / 2.0, visible.max() * 2.0)


def _shade(ax, window):
    ax.axvspan(window.t_start, window.t_end, color="0.9", zorder=0,
               label="analysis window")


def load_displacement(ctx, result, outdir):
    h, w = ctx.hist, ctx.window
    t = h.time
    fig, (ax1, ax2) = plt.subplots(2, 1, sharex=True, figsize=(9, 6))
    _shade(ax1, w)
    ax1.plot(t, h.data["force_x"] * KN, lw=0.6, color="C0", label="ice force x")
    peaks = w.i0 + np.asarray(ctx.peaks, dtype=int)
    if peaks.size:
        ax1.plot(t[peaks], h.data["force_x"][peaks] * KN, "v", ms=3, color="C3", label="load peaks")
    ax1.axhline(result["load_mean"] * KN, color="k", lw=0.8, ls="--", label="mean load")
    ax1.set_ylabel("ice load F$_x$ (kN)")
    ax1.legend(loc="best", fontsize=8, framealpha=0.8)
    _shade(ax2, w)
    ax2.plot(t, h.data["pile_x"] * MM, lw=0.6, color="C1")
    ax2.set_ylabel("pile displacement x (mm)")
    ax2.set_xlabel("time (s)")
    if h.fixed:
        ax2.text(0.5, 0.5, "fixed pile", transform=ax2.transAxes, ha="center", color="0.4")
    fig.suptitle(_title(result))
    fig.tight_layout()
    return _save(fig, outdir, f"{_stem(h.path)}_load_displacement.png")


def psd(ctx, result, outdir):
    spec = ctx.force_psd
    fig, ax = plt.subplots(figsize=(8, 5))
    keep = spec.f > 0
    ax.semilogy(spec.f[keep], spec.p[keep] * KN ** 2, lw=0.9)
    f_n = result["pile_natural_frequency_hz"]
    if f_n > 0:
        ax.axvline(f_n, color="C3", ls="--", lw=0.8, label=f"natural frequency {f_n:.3g} Hz")
    if result["dominant_frequency_hz"]:
        ax.axvline(result["dominant_frequency_hz"], color="C2", ls=":", lw=1.0,
                   label=f"dominant frequency ({result['dominant_frequency_source']}) "
                         f"{result['dominant_frequency_hz']:.3g} Hz")
    f_top = min(spec.f[-1], max(10.0, 5 * f_n))
    ax.set_xlim(0, f_top)
    _log_ylim(ax, spec.f, spec.p * KN ** 2, f_top)
    ax.set_xlabel("frequency (Hz)")
    ax.set_ylabel("PSD of ice force F$_x$ (kN$^2$/Hz)")
    ax.set_title(f"{_title(result)}\nWelch: {spec.segments} segments of {spec.nperseg} samples, "
                 f"nfft {spec.nfft}, {result['psd']['window']}", fontsize=9)
    if ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize=8)
    ax.grid(True, which="both", lw=0.3)
    fig.tight_layout()
    return _save(fig, outdir, f"{_stem(ctx.hist.path)}_psd.png")


def interaction(ctx, result, outdir):
    """Four panels with a shared time axis, over the analysis window."""
    h, w = ctx.hist, ctx.window
    t = w.take(h.time)
    fig, axes = plt.subplots(4, 1, sharex=True, figsize=(9, 9))
    axes[0].plot(t, w.take(h.data["force_x"]) * KN, lw=0.6)
    axes[0].set_ylabel("F (kN)")
    axes[1].plot(t, w.take(h.data["pile_x"]) * MM, lw=0.6, color="C1")
    axes[1].set_ylabel("D (mm)")
    axes[2].plot(t, w.take(h.data["relative_velocity"]), lw=0.6, color="C2")
    axes[2].axhline(0.0, color="k", lw=0.5)
    axes[2].set_ylabel("v$_{rel}$ (m/s)")
    axes[3].plot(t, w.take(h.data["bond_failures"]), lw=0.6, color="C3", drawstyle="steps-mid")
    axes[3].set_ylabel(f"N (per {h.dt:.3g} s)")
    axes[3].set_xlabel("time (s)")
    for ax in axes:
        ax.grid(True, lw=0.3)
    fig.suptitle(f"{_title(result)}: {result['regime']}")
    fig.tight_layout()
    return _save(fig, outdir, f"{_stem(h.path)}_interaction.png")


def single_run(ctx, result, outdir):
    return [load_displacement(ctx, result, outdir), psd(ctx, result, outdir),
            interaction(ctx, result, outdir)]


def _nan(v, scale):
    return np.nan if v is None else v * scale


def sweep(results, outdir):
    """Paper Fig. 13: (a) peak max, peak mean and mean load vs ice speed,
    (b) mean displacement and amplitude vs ice speed."""
    rs = sorted(results, key=lambda r: r["ice_speed"])
    v = [r["ice_speed"] for r in rs]
    fig, ax = plt.subplots(figsize=(7, 5))
    ax.plot(v, [_nan(r["peak_load_max"], KN) for r in rs], "o-", label="maximum of load peaks")
    ax.plot(v, [_nan(r["peak_load_mean"], KN) for r in rs], "s-", label="mean of load peaks")
    ax.plot(v, [r["load_mean"] * KN for r in rs], "^-", label="mean load")
    for r in rs:   # regime of each run, ISO abbreviation
        ax.annotate(r["regime_iso_term"], (r["ice_speed"], r["load_mean"] * KN),
                    textcoords="offset points", xytext=(4, -12), fontsize=7)
    ax.set_xlabel("ice speed (m/s)")
    ax.set_ylabel("ice load (kN)")
    ax.set_title("ice load vs ice speed")
    ax.legend(fontsize=8)
    ax.grid(True, lw=0.3)
    fig.tight_layout()
    paths = [_save(fig, outdir, "sweep_loads.png")]
    fig, ax = plt.subplots(figsize=(7, 5))
    ax.plot(v, [r["mean_displacement"] * MM for r in rs], "o-", label="mean displacement")
    ax.plot(v, [r["amplitude"] * MM for r in rs], "s-", label="vibration amplitude")
    ax.set_xlabel("ice speed (m/s)")
    ax.set_ylabel("pile displacement (mm)")
    ax.set_title("structural displacement vs ice speed")
    ax.legend(fontsize=8)
    ax.grid(True, lw=0.3)
    fig.tight_layout()
    paths.append(_save(fig, outdir, "sweep_displacement.png"))
    return paths


def sweep_interaction(items, outdir, span=None):
    """Paper Fig. 14: one column per run (sorted by ice speed), rows ice load
    F, displacement D, relative velocity v_rel and bond failures N per sample
    interval against time, over the analysis window or its last `span`
    seconds. items: list of (result, ctx)."""
    items = sorted(items, key=lambda item: item[0]["ice_speed"])
    fig, axes = plt.subplots(4, len(items), sharex="col", squeeze=False,
                             figsize=(4.5 * len(items) + 1.0, 9))
    for col, (result, ctx) in enumerate(items):
        h, w = ctx.hist, ctx.window
        t = w.take(h.time)
        keep = t >= t[-1] - span if span else np.ones(t.size, dtype=bool)
        rows = [(w.take(h.data["force_x"]) * KN, "F (kN)", "C0"),
                (w.take(h.data["pile_x"]) * MM, "D (mm)", "C1"),
                (w.take(h.data["relative_velocity"]), "v$_{rel}$ (m/s)", "C2"),
                (w.take(h.data["bond_failures"]), f"N (per {h.dt:.3g} s)", "C3")]
        for row, (values, label, color) in enumerate(rows):
            ax = axes[row][col]
            ax.plot(t[keep], values[keep], lw=0.6, color=color,
                    drawstyle="steps-mid" if row == 3 else "default")
            if row == 2:
                ax.axhline(0.0, color="k", lw=0.5)
            if col == 0:
                ax.set_ylabel(label)
            ax.grid(True, lw=0.3)
        axes[0][col].set_title(f"V = {result['ice_speed']:.3g} m/s: {result['regime']}\n"
                               f"(confidence {result['regime_confidence']})", fontsize=9)
        axes[3][col].set_xlabel("time (s)")
    fig.suptitle("ice load F, displacement D, relative velocity v$_{rel}$, bond failures N")
    fig.tight_layout()
    return _save(fig, outdir, "sweep_interaction.png")


def compare(items, labels, outdir):
    """Paper Fig. 7 and 9: load histories and PSDs of several runs overlaid.
    items: list of (result, ctx)."""
    fig, ax = plt.subplots(figsize=(9, 5))
    for (result, ctx), label in zip(items, labels):
        ax.plot(ctx.hist.time, ctx.hist.data["force_x"] * KN, lw=0.6, label=label)
    ax.set_xlabel("time (s)")
    ax.set_ylabel("ice load F$_x$ (kN)")
    ax.set_title("ice load histories")
    ax.legend(fontsize=8)
    ax.grid(True, lw=0.3)
    fig.tight_layout()
    paths = [_save(fig, outdir, "compare_loads.png")]
    fig, ax = plt.subplots(figsize=(8, 5))
    f_top = min(max([10.0] + [5 * r["pile_natural_frequency_hz"] for r, _ in items]),
                min(ctx.force_psd.f[-1] for _, ctx in items))
    lows, highs = [], []
    for (result, ctx), label in zip(items, labels):
        spec = ctx.force_psd
        keep = spec.f > 0
        ax.semilogy(spec.f[keep], spec.p[keep] * KN ** 2, lw=0.9, label=label)
        _log_ylim(ax, spec.f, spec.p * KN ** 2, f_top)
        lows.append(ax.get_ylim()[0])
        highs.append(ax.get_ylim()[1])
    ax.set_ylim(min(lows), max(highs))
    ax.set_xlim(0, f_top)
    ax.set_xlabel("frequency (Hz)")
    ax.set_ylabel("PSD of ice force F$_x$ (kN$^2$/Hz)")
    ax.set_title("ice force spectra (Welch)")
    ax.legend(fontsize=8)
    ax.grid(True, which="both", lw=0.3)
    fig.tight_layout()
    paths.append(_save(fig, outdir, "compare_psd.png"))
    return paths
