"""Command line of icedem-analyze (usage: tools/README.md).

    icedem-analyze [analyze] RUN.h5 [options]      one run
    icedem-analyze sweep RUN1.h5 RUN2.h5 ...       ice-speed sweep (Fig. 13)
    icedem-analyze compare A.h5 B.h5 ...           failure models (Fig. 7, 9)

sweep and compare take a window per run as RUN.h5@FROM, RUN.h5@FROM:TO or
RUN.h5@:TO (s), over --from/--to: runs whose start-up ends at different times
are then compared over their steady stages.

Exit codes: 0 success, 1 --expect not met, 2 bad input or usage (one-line
message), 3 internal error.
"""

import argparse
import dataclasses
import json
import os
import sys

from . import regime, statistics
from .analysis import Settings, analyze
from .errors import InputError
from .spectra import WelchOptions

PROG = "icedem-analyze"
COMMANDS = ("analyze", "sweep", "compare")


class _Parser(argparse.ArgumentParser):
    """Usage errors as one line too (argparse prints the whole usage)."""

    def error(self, message):
        self.exit(2, f"{self.prog}: error: {message} (see --help)\n")


def _common_options():
    p = _Parser(add_help=False)
    w = p.add_argument_group("analysis window (default: automatic steady stage, docs/analysis.md)")
    w.add_argument("--from", dest="t_from", type=float, metavar="T",
                   help="start of the analysis window, s (default: automatic)")
    w.add_argument("--to", dest="t_to", type=float, metavar="T",
                   help="end of the analysis window, s (default: end of record)")
    w.add_argument("--settle", type=float, metavar="S",
                   help="settling time added to the automatic start, s "
                        "(default: 3 natural periods, 0 for a fixed pile)")
    s = p.add_argument_group("Welch spectrum (defaults: MATLAB pwelch)")
    s.add_argument("--segments", type=int, help="number of segments (default 8, fewer where the "
                   "record is too short for 8 that each hold 2 natural periods)")
    s.add_argument("--overlap", type=float, default=0.5, help="overlap fraction (default 0.5)")
    s.add_argument("--window", default="hamming",
                   help="window name for scipy.signal.get_window, symmetric (default hamming)")
    s.add_argument("--nperseg", type=int, help="segment length in samples (overrides --segments)")
    s.add_argument("--nfft", type=int, help="FFT length (default max(256, next pow2 of segment))")
    s.add_argument("--detrend", default="constant", choices=("constant", "linear", "none"),
                   help="per-segment detrending (default constant; none = pwelch exactly)")
    a = p.add_argument_group("load peaks and regime evidence")
    a.add_argument("--peak-prominence", type=float, default=statistics.PEAK_PROMINENCE_STD,
                   metavar="X", help="peak prominence in standard deviations of the load (default 1)")
    a.add_argument("--peak-distance", type=float, default=statistics.PEAK_DISTANCE_S, metavar="S",
                   help="minimum time between load peaks, s (default 0.1)")
    a.add_argument("--load-floor", type=float, default=statistics.LOAD_FLOOR_N / 1e3, metavar="KN",
                   help="report the share of the window with the load above KN kN (default 20: "
                        "the Bohai field record's floor, paper Fig. 6)")
    a.add_argument("--moving-threshold", type=float, default=regime.MOVING_WITH_ICE_FRACTION,
                   metavar="FRAC", help="|relative velocity| below FRAC * ice speed counts as moving "
                   "with the ice (default 0.1)")
    a.add_argument("--acf-lowpass", type=float, metavar="HZ",
                   help="low-pass of the load before its autocorrelation, Hz (default 5 f_n; 0 = off)")
    i = p.add_argument_group("ISO 19906 global crushing load")
    i.add_argument("--cr", default="2.8", metavar="MPA",
                   help="ice strength coefficient C_R in MPa (default 2.8, Arctic; 1.8 for the "
                        "Baltic), or 'file' for the attribute ice_compressive_strength")
    i.add_argument("--iso-edition", type=int, default=2019, choices=(2010, 2019),
                   help="2019 adds the aspect-ratio term f_AR (default 2019)")
    o = p.add_argument_group("output")
    o.add_argument("--json", action="store_true", help="print a JSON object instead of text")
    o.add_argument("--plots", metavar="DIR", help="write PNG figures into DIR")
    return p


def build_parser():
    common = _common_options()
    parser = _Parser(
        prog=PROG, description="Analyse icedem history files (docs/output-format.md): loads, "
        "displacement, Welch PSD, bond failure rate, ISO 19906 load and the ice-induced "
        "vibration regime (docs/analysis.md). 'icedem-analyze RUN.h5' is short for "
        "'icedem-analyze analyze RUN.h5'.")
    sub = parser.add_subparsers(dest="command", metavar="{analyze,sweep,compare}")
    pa = sub.add_parser("analyze", parents=[common], help="analyse one run")
    pa.add_argument("file", help="history file (HDF5)")
    pa.add_argument("--expect", metavar="REGIME",
                    help="exit 1 unless the regime is REGIME (ours, ISO's CBR/ICR/FLI, or the "
                         "paper's 'random' / 'self-excited')")
    ps = sub.add_parser("sweep", parents=[common], help="ice-speed sweep summary (paper Fig. 13)")
    ps.add_argument("files", nargs="+", metavar="RUN.h5[@FROM[:TO]]",
                    help="history files of the runs, each with its own window if given")
    ps.add_argument("--panels", metavar="V1,V2,...",
                    help="ice speeds (m/s) of the runs drawn in sweep_interaction.png, the paper's "
                         "Fig. 14 (default: the slowest and the fastest run)")
    ps.add_argument("--panel-span", type=float, metavar="S",
                    help="draw the last S seconds of each window in sweep_interaction.png "
                         "(default: the whole window)")
    pc = sub.add_parser("compare", parents=[common],
                        help="failure-model comparison (paper Fig. 7 and 9)")
    pc.add_argument("files", nargs="+", metavar="RUN.h5[@FROM[:TO]]",
                    help="two or more history files, each with its own window if given")
    return parser


def settings_from(args):
    if args.cr.strip().lower() == "file":
        c_r = None
    else:
        try:
            c_r = float(args.cr)
        except ValueError:
            raise InputError(f"--cr takes a number in MPa or 'file', got '{args.cr}'") from None
        if not 0 < c_r <= 100:
            raise InputError(f"--cr is in MPa (e.g. 2.8 Arctic, 1.8 Baltic), got {args.cr}")
        c_r *= 1e6
    for name in ("moving_threshold", "peak_distance", "load_floor"):
        if getattr(args, name) < 0:
            raise InputError(f"--{name.replace('_', '-')} must not be negative")
    return Settings(
        t_from=args.t_from, t_to=args.t_to, settle=args.settle,
        welch=WelchOptions(segments=args.segments, overlap=args.overlap, window=args.window,
                           nperseg=args.nperseg, nfft=args.nfft, detrend=args.detrend),
        peak_prominence_std=args.peak_prominence, peak_distance_s=args.peak_distance,
        load_floor=args.load_floor * 1e3,
        moving_fraction=args.moving_threshold, acf_cutoff=args.acf_lowpass,
        c_r=c_r, iso_edition=args.iso_edition)


def run_window(arg, settings):
    """(path, settings) of one sweep/compare argument: RUN.h5, or RUN.h5@FROM,
    RUN.h5@FROM:TO, RUN.h5@:TO with the window in s replacing --from/--to.
    An existing file whose name holds '@' is taken as it is."""
    if os.path.exists(arg) or "@" not in arg:
        return arg, settings
    path, spec = arg.rsplit("@", 1)
    start, _, end = spec.partition(":")
    bounds = []
    for text in (start, end):
        try:
            bounds.append(float(text) if text.strip() else None)
        except ValueError:
            raise InputError(f"{arg}: the window after '@' is FROM, FROM:TO or :TO in seconds "
                             f"(e.g. {path}@44 or {path}@44:120), got '{spec}'") from None
    t_from, t_to = bounds
    if t_from is None and t_to is None:
        raise InputError(f"{arg}: '@' gives no window; write {path}@FROM, {path}@FROM:TO or "
                         f"{path}@:TO (seconds), or leave '@' out")
    if t_from is not None and t_to is not None and t_to <= t_from:
        raise InputError(f"{arg}: the window ends ({t_to:g} s) before it starts ({t_from:g} s)")
    return path, dataclasses.replace(settings, t_from=t_from if t_from is not None else
                                     settings.t_from, t_to=t_to if t_to is not None else
                                     settings.t_to)


def analyze_runs(args_files, settings):
    """analyze() of each sweep/compare argument with its own window."""
    return [analyze(*run_window(arg, settings)) for arg in args_files]


# ----------------------------------------------------------------- text output

def _f(value, scale=1.0, spec=".4g", unit=""):
    if value is None:
        return "n/a"
    return f"{value * scale:{spec}}{(' ' + unit) if unit else ''}"


def _kn(v):
    return _f(v, 1e-3, ".4g", "kN")


def _mm(v):
    return _f(v, 1e3, ".4g", "mm")


def format_text(r):
    w, e, iso, p = r["window"], r["evidence"], r["iso19906"], r["psd"]
    ranks = f" on {r['rank_count']} ranks" if r.get("rank_count") else ""
    version = f", icedem {r['icedem_version']}{ranks}" if r.get("icedem_version") else ranks
    pile = ("fixed pile" if r["pile_fixed"] else
            f"compliant pile, f_n = {r['pile_natural_frequency_hz']:.4g} Hz")
    rule = r["peak_rule"]
    lines = [
        f"file              {r['file']}",
        f"case              {r['case_name']}, failure model {r['failure_model']}{version}",
        f"ice / pile        V = {r['ice_speed']:.4g} m/s, h = {r['ice_thickness']:.4g} m, "
        f"D = {r['pile_diameter']:.4g} m, {pile}",
        f"analysis window   {w['t_start']:.3f} .. {w['t_end']:.3f} s ({w['duration']:.3f} s, "
        f"{w['samples']} samples); {w['rule']}",
        f"ice load x        max {_kn(r['load_max'])}, mean {_kn(r['load_mean'])} "
        f"(std {_kn(r['load_std'])}); no-load time {r['load_gap_share'] * 100:.1f} %, above "
        f"{_kn(r['load_floor'])} {r['load_above_floor_share'] * 100:.1f} %",
        f"load peaks        {r['peak_count']} peaks: max {_kn(r['peak_load_max'])}, mean "
        f"{_kn(r['peak_load_mean'])} (find_peaks: prominence >= {rule['prominence_std']:g} std = "
        f"{_kn(rule['prominence_N'])}, distance >= {rule['distance_s']:g} s)",
        f"ISO 19906         F_G = {_kn(iso['F_G'])} (p_G = {iso['p_G'] / 1e6:.4g} MPa, C_R = "
        f"{iso['C_R'] / 1e6:.3g} MPa, n = {iso['n']:.3g}, m = {iso['m']:g}, f_AR = "
        f"{iso['f_AR']:.3g}; {iso['edition']} A.8.2.4.3); mean load = "
        f"{_f(iso['ratio_load_mean'], 100, '.1f')} %, peak max = "
        f"{_f(iso['ratio_peak_load_max'], 100, '.1f')} % of F_G",
        f"displacement x    mean {_mm(r['mean_displacement'])}, amplitude {_mm(r['amplitude'])} "
        f"(sqrt(2) x std about the mean), half range {_mm(r['half_range'])}",
        f"dominant freq.    {_f(r['dominant_frequency_hz'], 1, '.4g', 'Hz')} (Welch PSD peak of "
        f"{r['dominant_frequency_source']}, bin {e['psd_bin_width_hz']:.3g} Hz)",
        f"bond failures     {_f(r['bond_failure_rate'], 1, '.4g', 'per s')}",
        f"spectrum F_x      Welch: {p['segments']} segments of {p['nperseg']} samples "
        f"({p['nperseg'] * r['sample_interval']:.4g} s), overlap {p['noverlap']}, {p['window']}, "
        f"nfft {p['nfft']}, detrend {p['detrend']}; peak {_f(p['peak_frequency_hz'], 1, '.4g', 'Hz')}",
    ]
    if p.get("segments_note"):
        lines.append(f"                  {p['segments_note']}")
    if w.get("shortened"):
        lines.append(f"window note       {w['shortened']}")
    if r["regime"] == regime.NOT_APPLICABLE:
        lines.append(f"regime            none: {r['regime_note']}")
    else:
        lines.append(f"regime            {r['regime']} (ISO 19906 {r['regime_iso_term']}; paper: "
                     f"{r['regime_paper_term']})")
        lines.append(f"                  {r['regime_reason']}")
        plain = ": no rule matched" if r["regime"] == regime.INDETERMINATE else ": no caveat"
        lines.append(f"confidence        {r['regime_confidence']}"
                     + ("" if r["regime_caveats"] else plain))
        for caveat in r["regime_caveats"]:
            lines.append(f"  caveat: {caveat}")
    for c in e["checks"]:
        lines.append(f"  evidence: {c['name']}: {c['value']} -> {c['outcome']} ({c['rule']})")
    return "\n".join(lines)


def _table(headers, rows):
    widths = [max(len(str(x)) for x in col) for col in zip(headers, *rows)]
    lines = [headers] + rows
    return "\n".join("  ".join(str(x).ljust(n) for x, n in zip(row, widths)).rstrip()
                     for row in lines)


def format_sweep(results):
    headers = ["V (m/s)", "window (s)", "regime", "confidence", "peak max (kN)", "peak mean (kN)",
               "mean (kN)", "mean disp (mm)", "amplitude (mm)", "f_dom (Hz)", "failures/s", "file"]
    rows = [[f"{r['ice_speed']:.4g}", f"{r['window']['t_start']:.4g}-{r['window']['t_end']:.4g}",
             r["regime"], r["regime_confidence"], _f(r["peak_load_max"], 1e-3),
             _f(r["peak_load_mean"], 1e-3), _f(r["load_mean"], 1e-3),
             _f(r["mean_displacement"], 1e3), _f(r["amplitude"], 1e3),
             _f(r["dominant_frequency_hz"]), _f(r["bond_failure_rate"]), r["file"]]
            for r in results]
    return _table(headers, rows)


def format_compare(results, labels):
    floor = f"above {results[0]['load_floor'] / 1e3:g} kN %" if results else "above floor %"
    headers = ["run", "peak max (kN)", "peak mean (kN)", "mean (kN)", "std (kN)",
               "no-load %", floor, "PSD peak (Hz)", "regime", "file"]
    rows = [[lab, _f(r["peak_load_max"], 1e-3), _f(r["peak_load_mean"], 1e-3),
             _f(r["load_mean"], 1e-3), _f(r["load_std"], 1e-3),
             f"{r['load_gap_share'] * 100:.1f}", f"{r['load_above_floor_share'] * 100:.1f}",
             _f(r["psd"]["peak_frequency_hz"]),
             r["regime"], r["file"]] for r, lab in zip(results, labels)]
    return _table(headers, rows)


def compare_labels(results):
    """Label each run by its failure_model attribute; add the file name where
    two runs share a model."""
    models = [r["failure_model"] for r in results]
    return [m if models.count(m) == 1 else f"{m} ({os.path.basename(r['file'])})"
            for m, r in zip(models, results)]


# ----------------------------------------------------------------- commands

def _emit(args, text, obj):
    print(json.dumps(obj, indent=2) if args.json else text)


def cmd_analyze(args, settings):
    wanted = None
    if args.expect:
        wanted = regime.accepted_regimes(args.expect)
        if not wanted:
            raise InputError(f"--expect: unknown regime '{args.expect}' (continuous_brittle_crushing, "
                             f"intermittent_crushing, frequency_lock_in, no_interaction, "
                             f"intermittent_contact, not_applicable, or CBR/ICR/FLI, random, "
                             f"self-excited)")
    result, ctx = analyze(args.file, settings)
    if args.plots:
        from . import plots
        result["plots"] = plots.single_run(ctx, result, args.plots)
    text = format_text(result)
    if args.plots:
        text += "\nplots             " + ", ".join(result["plots"])
    _emit(args, text, result)
    if wanted is not None and result["regime"] not in wanted:
        print(f"{PROG}: expected regime '{args.expect}', got '{result['regime']}'", file=sys.stderr)
        return 1
    return 0


def panel_runs(items, panels):
    """The (result, ctx) pairs drawn in the Fig. 14 panel: those whose ice
    speed matches one of `panels` (comma-separated m/s, 0.1 % tolerance), or
    the slowest and the fastest run."""
    ordered = sorted(items, key=lambda item: item[0]["ice_speed"])
    if not panels:
        return [ordered[0]] if len(ordered) == 1 else [ordered[0], ordered[-1]]
    chosen = []
    for text in panels.split(","):
        try:
            speed = float(text)
        except ValueError:
            raise InputError(f"--panels takes ice speeds in m/s separated by commas, got "
                             f"'{text}'") from None
        match = [item for item in ordered if abs(item[0]["ice_speed"] - speed) <= 1e-3 * speed]
        if not match:
            have = ", ".join(f"{item[0]['ice_speed']:g}" for item in ordered)
            raise InputError(f"--panels: no run at {speed:g} m/s (the runs are at {have} m/s)")
        chosen.extend(m for m in match if m not in chosen)
    return chosen


def cmd_sweep(args, settings):
    if args.panel_span is not None and args.panel_span <= 0:
        raise InputError(f"--panel-span must be positive, got {args.panel_span:g}")
    # a run too short for a regime still has its loads and displacements (Fig. 13)
    items = sorted(analyze_runs(args.files, dataclasses.replace(settings, short_records=True)),
                   key=lambda item: item[0]["ice_speed"])
    results = [r for r, _ in items]
    chosen = panel_runs(items, args.panels)
    obj = {"runs": results}
    text = format_sweep(results)
    if args.plots:
        from . import plots
        obj["plots"] = plots.sweep(results, args.plots)
        obj["plots"].append(plots.sweep_interaction(chosen, args.plots, args.panel_span))
        obj["panel_runs"] = [r["file"] for r, _ in chosen]
        text += "\nplots: " + ", ".join(obj["plots"])
    _emit(args, text, obj)
    return 0


def cmd_compare(args, settings):
    if len(args.files) < 2:
        raise InputError("compare needs at least two history files")
    items = analyze_runs(args.files, settings)
    results = [r for r, _ in items]
    labels = compare_labels(results)
    obj = {"runs": [dict(r, label=lab) for r, lab in zip(results, labels)]}
    text = format_compare(results, labels)
    if args.plots:
        from . import plots
        obj["plots"] = plots.compare(items, labels, args.plots)
        text += "\nplots: " + ", ".join(obj["plots"])
    _emit(args, text, obj)
    return 0


def main(argv=None):
    argv = list(sys.argv[1:] if argv is None else argv)
    if argv and argv[0] not in COMMANDS and argv[0] not in ("-h", "--help"):
        argv.insert(0, "analyze")
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
        if args.command is None:
            parser.print_help()
            return 2
        settings = settings_from(args)
        return {"analyze": cmd_analyze, "sweep": cmd_sweep, "compare": cmd_compare}[
            args.command](args, settings)
    except InputError as exc:
        print(f"{PROG}: error: {exc}", file=sys.stderr)
        return 2
    except SystemExit as exc:   # argparse: usage errors are exit code 2 already
        return exc.code if isinstance(exc.code, int) else 2
    except KeyboardInterrupt:
        return 130
    except BrokenPipeError:     # output piped into head & co.: stop quietly
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 1
    except Exception as exc:  # a bug, not bad input: one line unless debugging
        if os.environ.get("ICEDEM_ANALYZE_DEBUG"):
            raise
        print(f"{PROG}: internal error: {type(exc).__name__}: {exc} "
              f"(set ICEDEM_ANALYZE_DEBUG=1 for the traceback)", file=sys.stderr)
        return 3

