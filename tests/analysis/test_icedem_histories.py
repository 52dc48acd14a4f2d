"""Verdicts on histories written by icedem itself (docs/analysis.md section 7).

The fixtures (tests/analysis/fixtures/*.h5, made by make_fixtures.sh from the
cases beside them) are committed, so these tests check the analysis on what
the binary wrote at the time, not the physics of today; the assertions are on
what the records show beyond doubt (a pile free most of the time, a load that
never drops, one failure burst), not on the decimals of a run. The untouched
strip is run here with the binary under test (ICEDEM_BINARY, set by ctest).
"""

import os
import shutil
import subprocess
import tempfile
import unittest

import synthetic_history as syn
from icedem_analysis import regime
from icedem_analysis.analysis import Settings, analyze

FIXTURES = os.path.join(syn.HERE, "fixtures")


def fixture(name):
    return analyze(os.path.join(FIXTURES, f"{name}.h5"))[0]


class Demo(unittest.TestCase):
    """inputs/demo.toml on 2 ranks: a small sheet on a stiff 10 Hz pile. The
    old verdict was continuous brittle crushing; the pile is free three
    quarters of the time, struck by separate impacts."""

    @classmethod
    def setUpClass(cls):
        cls.result = fixture("demo")

    def test_intermittent_contact(self):
        self.assertEqual(self.result["regime"], regime.INTERMITTENT_CONTACT)
        self.assertEqual(self.result["regime_confidence"], "high")

    def test_contact_evidence(self):
        # the ice bears on the pile 26 % of the window, in 17 impacts of ~9 ms, each
        # shorter than the pile's period (0.1 s); far from both contact thresholds
        c = self.result["evidence"]["contact"]
        self.assertGreater(c["share"], regime.NO_CONTACT_SHARE * 1.5)
        self.assertLess(c["share"], regime.SUSTAINED_CONTACT_SHARE * 0.7)
        self.assertGreaterEqual(c["episodes"], 10)
        self.assertLess(c["mean_episode_s"], 1.0 / self.result["pile_natural_frequency_hz"])
        # and it agrees with the no-load time of the load statistics (same 1 % level)
        self.assertAlmostEqual(c["free_share"], self.result["load_gap_share"], delta=0.01)

    def test_default_options_adapt_the_segments(self):
        # the 0.59 s steady stage holds 5.9 periods of the 10 Hz pile: 4 segments of 2
        # periods instead of pwelch's 8 (demo.sh passed --segments 4 by hand before)
        psd = self.result["psd"]
        self.assertTrue(psd["segments_adapted"])
        self.assertGreaterEqual(psd["segment_natural_periods"], 2.0)


class FastStrip(unittest.TestCase):
    """fast_strip.toml: the soft strip at 0.5 m/s: irregular crushing."""

    @classmethod
    def setUpClass(cls):
        cls.result = fixture("fast_strip")

    def test_random_crushing(self):
        r = self.result
        self.assertEqual(r["regime"], regime.CBR)
        e = r["evidence"]
        self.assertLess(e["moving_with_ice_share"], regime.ICR_MIN_SHARE)
        self.assertLess(e["load_acf_peak"], regime.PERIODIC_ACF)
        # drops at irregular spacings (CV ~0.5), less than a natural period apart:
        # saw-teeth with their failures, but too short to be a quasi-static build-up
        c = e["cycles"]
        self.assertGreater(c["period_cv"], regime.REGULAR_CV)
        self.assertLess(c["period_natural_periods"], 1.0 / regime.ICR_MAX_RATIO)

    def test_low_confidence_for_a_short_gappy_record(self):
        # 6 natural periods of window, the pile near the ice speed 6.5 % of the time,
        # the ice bearing on it only 68 % of the time: several caveats, low
        self.assertEqual(self.result["regime_confidence"], "low")
        self.assertTrue(any("short window" in c for c in self.result["regime_caveats"]))


class SlowStrip(unittest.TestCase):
    """slow_strip.toml: the load builds up for ~4 s (8 natural periods), the ice
    fails in a burst, the load drops to nothing and the pile rings free. A
    saw-tooth event, but the soft ice compresses while the pile follows it at
    ~80-90 % of the ice speed, so |v_rel| < 0.1 V only 10 % of the time."""

    @classmethod
    def setUpClass(cls):
        cls.result = fixture("slow_strip")

    def test_not_called_random_crushing(self):
        # continuous brittle crushing was the verdict before the burst rule
        r = self.result
        self.assertEqual(r["regime"], regime.INDETERMINATE)
        self.assertIn("not random crushing", r["regime_reason"])

    def test_one_failure_burst_after_a_long_rise(self):
        c = self.result["evidence"]["cycles"]
        self.assertEqual(c["count"], 1)
        # half the window's failures fall in the drop, 4 % of its time: 29 x the rate
        self.assertGreater(c["failure_rate_ratio_drops"], 5 * regime.FAILURE_BURST_RATIO)
        # the rise (cut by the window start) lasted 4 s = 8 natural periods
        self.assertGreater(c["longest_rise_s"] * self.result["pile_natural_frequency_hz"], 4.0)
        self.assertGreater(c["shape_ratio"], 2 * regime.SAWTOOTH_RATIO)


class StiffStrip(unittest.TestCase):
    """stiff_strip.toml: the load builds up for 3.5 s (7 natural periods) with
    the pile carried by the ice, then one failure burst and a sudden drop;
    afterwards the strip no longer bears on the pile. The first cycle of
    intermittent crushing, and only one: ICR with low confidence."""

    @classmethod
    def setUpClass(cls):
        cls.result = fixture("stiff_strip")

    def test_one_cycle_of_intermittent_crushing(self):
        r = self.result
        self.assertEqual(r["regime"], regime.ICR)
        self.assertEqual(r["regime_confidence"], "low")
        self.assertTrue(any("one load cycle" in c for c in r["regime_caveats"]))

    def test_the_evidence_that_decides(self):
        e = self.result["evidence"]
        c = e["cycles"]
        self.assertEqual(c["count"], 1)
        # carried by the ice through most of the rise (the build-up is quasi-static)
        self.assertGreater(c["moving_with_ice_in_rises"], 0.75)
        self.assertGreater(e["moving_with_ice_share"], regime.ICR_MIN_SHARE)
        # a rise of several natural periods, a drop much faster, the failures in it
        self.assertGreater(c["longest_rise_s"] * self.result["pile_natural_frequency_hz"], 4.0)
        self.assertGreater(c["shape_ratio"], 2 * regime.SAWTOOTH_RATIO)
        self.assertGreater(c["failure_rate_ratio_drops"], 5 * regime.FAILURE_BURST_RATIO)


class LoadingStrip(unittest.TestCase):
    """loading_strip.toml: 6 s of load building up with the pile carried by
    the ice and no failure burst: the tool says so rather than guess."""

    def test_indeterminate_without_a_drop(self):
        r = fixture("loading_strip")
        self.assertEqual(r["regime"], regime.INDETERMINATE)
        self.assertIn("no load drop", r["regime_reason"])
        self.assertEqual(r["evidence"]["cycles"]["count"], 0)
        # the pile moves with the ice 70 % of the window
        self.assertGreater(r["evidence"]["moving_with_ice_share"], 0.5)


VALIDATION = os.path.join(syn.REPO, "validation")


class CompliantWindTurbineAt004(unittest.TestCase):
    """validation/cpu_wtfeed_D020_V004.h5: the paper's compliant pile in a fed
    sheet of 0.20 m elements at 0.04 m/s, 100 s (docs/validation.md, "The
    compliant wind turbine on the CPU"): the start-up cycle, 29 s of load
    building up to 2.7 MN with the pile carried by the ice (few failures),
    then a drop within 0.1 s and a burst of 2,000 failures; after 44 s,
    cycles of ~0.9 MN every 14.3 s. With default options the window starts
    after the start-up failure: when it held the start-up, its 2.7 MN range
    hid all but one of the later drops (2 cycles, low confidence)."""

    @classmethod
    def setUpClass(cls):
        path = os.path.join(VALIDATION, "cpu_wtfeed_D020_V004.h5")
        cls.r = analyze(path)[0]
        cls.steady = analyze(path, Settings(t_from=44.0))[0]

    def test_default_window_after_the_start_up_failure(self):
        w = self.r["window"]
        # the low-passed start-up load peaks at 29.03 s (2.83 MN), 2.4 x anything after
        self.assertAlmostEqual(w["t_startup_peak"], 29.0, delta=0.1)
        self.assertGreater(w["startup_standout"], 2.0)
        # its drop plus 3 natural periods of settling (10.6 s)
        self.assertAlmostEqual(w["t_start"], w["t_startup_drop"] + 3 / 0.282, delta=0.01)

    def test_default_window_intermittent_crushing(self):
        # the three drops at 62.4, 76.7 and 91.0 s, 14.3 s apart
        c = self.r["evidence"]["cycles"]
        self.assertEqual(self.r["regime"], regime.ICR)
        self.assertEqual(c["count"], 3)
        self.assertAlmostEqual(c["period_s"], 14.3, delta=0.1)
        self.assertLess(c["period_cv"], regime.REGULAR_CV)

    def test_the_three_stages_evidence(self):
        c = self.r["evidence"]["cycles"]
        # failures concentrated in the drops (40 x the rate elsewhere; 2 x is the rule)
        self.assertGreater(c["failure_rate_ratio_drops"], 10.0)
        # a slow rise and a sudden drop (rise/drop 3.8; 2 is the rule)
        self.assertGreater(c["shape_ratio"], 3.0)
        self.assertGreater(self.r["evidence"]["carried_by_ice_share"], regime.ICR_MIN_SHARE)

    def test_steady_stage_three_regular_cycles(self):
        # from 44 s: drops at 62.4, 76.7 and 91.0 s, 14.3 s apart to within 0.05 s
        # (spacing CV 0.00), 4.0 natural periods: regular cycles, ICR with high confidence
        # (the ice on the pile 86 % of the window: the spring-backs free it, as ICR may;
        # a caveat below 75 %)
        r = self.steady
        c = r["evidence"]["cycles"]
        self.assertEqual(r["regime"], regime.ICR)
        self.assertEqual(c["count"], 3)
        self.assertAlmostEqual(c["period_s"], 14.3, delta=0.1)
        self.assertLess(c["period_cv"], regime.REGULAR_CV)
        self.assertEqual(r["regime_confidence"], "high")
        self.assertGreater(c["failure_rate_ratio_drops"], 10.0)   # 38 x


class CompliantWindTurbineAt004PaperSize(unittest.TestCase):
    """validation/gpu_wtfeed_V004_L11.h5: the wind turbine at the paper's
    element size (0.11 m, 30 m wide, fed 11 m sheet) at 0.04 m/s, 80 s on
    the GPU (docs/validation.md): failures at 19.8, 35, 51 and 67 s, the
    pile carried by the ice between them; the one at 35 s partial (the load
    from ~1.1 MN to ~0.3 MN with a ragged crushing phase, the pile springing
    back by 130 mm of its 500), so the load's zigzag counts three drops,
    spaced 31.6 and 15.6 s; the failures burst at all four."""

    @classmethod
    def setUpClass(cls):
        cls.r = analyze(os.path.join(VALIDATION, "gpu_wtfeed_V004_L11.h5"))[0]

    def test_intermittent_crushing_with_the_cycles_of_its_bursts(self):
        r = self.r
        c = r["evidence"]["cycles"]
        self.assertEqual(r["regime"], regime.ICR)
        self.assertEqual(c["count"], 3)
        self.assertGreater(c["period_cv"], regime.REGULAR_CV)   # 0.34: irregular drops
        bursts = c["failure_burst_times_s"]
        # 20.3, 35.9, 52.2, 67.6 s (each at its highest failure rate, averaged over 0.9 s)
        self.assertEqual(len(bursts), 4)
        for t, expected in zip(bursts, (20.3, 35.9, 52.2, 67.6)):
            self.assertAlmostEqual(t, expected, delta=0.5)
        self.assertAlmostEqual(c["failure_burst_period_s"], 15.6, delta=0.3)
        self.assertLess(c["failure_burst_cv"], 0.1)               # 0.03
        self.assertIn("4 cycles of", r["regime_reason"])
        # no caveat left: four regular cycles, saw-tooth 6 x, failures 29 x in the drops,
        # the pile carried by the ice 46 % of the window, the ice on it 89 %
        self.assertEqual(r["regime_confidence"], "high")
        self.assertGreater(c["failure_rate_ratio_drops"], 10.0)
        self.assertGreater(r["evidence"]["carried_by_ice_share"], 0.4)


class CompliantWindTurbineAfterStartUp(unittest.TestCase):
    """The same history over 44-65.6 s, the first cycle after the start-up: a
    rise to 1.1 MN (low-passed) from 51 to 62.4 s with the pile following the
    ice, then a drop and a failure burst. Its ringing (+-0.01-0.02 m/s at
    V = 0.04 m/s) keeps |v_rel| as sampled below 0.1 V only 17.6 % of the
    window; the verdict was indeterminate until the ICR rule read the running
    median over a natural period."""

    @classmethod
    def setUpClass(cls):
        cls.r = analyze(os.path.join(VALIDATION, "cpu_wtfeed_D020_V004.h5"),
                        Settings(t_from=44.0, t_to=65.62))[0]

    def test_intermittent_crushing(self):
        self.assertEqual(self.r["regime"], regime.ICR)

    def test_carried_although_ringing(self):
        e = self.r["evidence"]
        # as sampled 17.6 %; from the running median 30.6 % (the rise 53-61 s carried
        # throughout, 44-51 s at about half the ice speed, not carried)
        self.assertLess(e["moving_with_ice_share"], regime.ICR_MIN_SHARE)
        self.assertGreater(e["carried_by_ice_share"], regime.ICR_MIN_SHARE)


class CompliantWindTurbineAt10(unittest.TestCase):
    """validation/cpu_wtfeed_D020_V10.h5 from 2 s (after the first push): the
    pile never within 0.1 V of the ice, the load in bursts whose
    autocorrelation peaks at 1.07 s (r1 = 0.50, 3.3 f_n): the ice failing
    every 1.07 m of travel. Random crushing, with that periodicity said; it
    was indeterminate while any periodic load outside the lock-in band was."""

    def test_random_crushing_at_the_ice_failure_rate(self):
        r = analyze(os.path.join(VALIDATION, "cpu_wtfeed_D020_V10.h5"), Settings(t_from=2.0))[0]
        self.assertEqual(r["regime"], regime.CBR)
        self.assertTrue(r["evidence"]["load_periodic"])
        self.assertGreater(r["evidence"]["load_to_natural"], regime.LOCK_IN_BAND[1])
        self.assertEqual(r["evidence"]["moving_with_ice_share"], 0.0)
        self.assertTrue(any("its own rate" in c for c in r["regime_caveats"]))


class CompliantWindTurbineAt004To229(unittest.TestCase):
    """validation/cpu_wtfeed_D020_V004_240.h5, the coarse 0.04 m/s run to
    228.8 s, default window (11.6 s on): cycles of 11-14 s and, twice, a
    fresh edge loading for 27-30 s to 2.65-2.7 MN. Those two set the load
    range, so only three drops (29, 62.4, 133 s) swing 40 % of it, a median
    51.9 s apart, which the verdict printed as its period; the fourteen
    failure bursts are a median 13.2 s apart (CV 0.49)."""

    def test_the_cycle_is_the_bursts_not_the_fresh_edges(self):
        r = analyze(os.path.join(VALIDATION, "cpu_wtfeed_D020_V004_240.h5"))[0]
        c = r["evidence"]["cycles"]
        self.assertEqual(r["regime"], regime.ICR)
        self.assertEqual(c["count"], 3)
        self.assertEqual(len(c["failure_burst_times_s"]), 14)
        self.assertEqual(c["timed_by"], "failure_bursts_irregular")
        self.assertAlmostEqual(c["failure_burst_period_s"], 13.2, delta=0.3)
        self.assertIn("14 irregular cycles, a median 13.2 s", r["regime_reason"])
        self.assertEqual(r["regime_confidence"], "medium")


class CompliantWindTurbineAt05PaperSize(unittest.TestCase):
    """validation/gpu_wtfeed_V05_L11.h5 from 2 s: the wind turbine at the
    paper's element size at 0.5 m/s, fed, 20 s on the GPU. The relative
    velocity stays between 0.38 and 0.61 m/s (never below 0.75 V), the ice
    bears on the pile 98.5 % of the window, the load is broadband (its
    autocorrelation's first peak 0.08) and the pile rings at its own
    0.28 Hz: the paper's random vibration."""

    def test_random_crushing_never_carried(self):
        r = analyze(os.path.join(VALIDATION, "gpu_wtfeed_V05_L11.h5"), Settings(t_from=2.0))[0]
        self.assertEqual(r["regime"], regime.CBR)
        ev = r["evidence"]
        self.assertEqual(ev["moving_with_ice_share"], 0.0)
        self.assertEqual(ev["carried_by_ice_share"], 0.0)
        self.assertFalse(ev["load_periodic"])
        # 18 s hold 5.1 natural periods: 4 Welch segments of 2 periods, said as a caveat
        self.assertTrue(r["psd"]["segments_adapted"])
        self.assertEqual(r["regime_confidence"], "medium")
        # the displacement's peak is the pile's own mode (0.293 Hz bin of 0.098 Hz
        # around f_n = 0.282 Hz): the ice excites the structure, it does not drive it
        self.assertAlmostEqual(ev["dominant_frequency_hz"], ev["natural_frequency_hz"],
                               delta=ev["psd_bin_width_hz"])


class CompliantWindTurbineAt01PaperSize(unittest.TestCase):
    """validation/gpu_wtfeed_V01_L11.h5 from 2 s: the wind turbine at the
    paper's element size at 0.1 m/s, fed, 40 s on the GPU. Two saw-tooth
    cycles (the load to 1.4 and 1.7 MN over 7 and 19 s with the pile carried
    by the ice, then a failure burst, the load falling in ~2.5 s and the
    pile springing back 700 mm) around a stretch of random crushing
    (10-25 s): the pile carried 18.7 % of the window, below ICR's 20 %, so
    before the episodes rule this record was `indeterminate`."""

    @classmethod
    def setUpClass(cls):
        cls.r = analyze(os.path.join(VALIDATION, "gpu_wtfeed_V01_L11.h5"),
                        Settings(t_from=2.0))[0]

    def test_intermittent_crushing_in_episodes(self):
        r = self.r
        ev = r["evidence"]
        c = ev["cycles"]
        self.assertEqual(r["regime"], regime.ICR)
        self.assertIn("in episodes, continuous crushing between them", r["regime_reason"])
        # the share that decides: between the episodes' 10 % and ICR's 20 %
        self.assertGreaterEqual(ev["carried_by_ice_share"], regime.ICR_EPISODES_MIN_SHARE)
        self.assertLess(ev["carried_by_ice_share"], regime.ICR_MIN_SHARE)
        # two drops of a whole swing, 24 s apart, the second after a 19 s rise
        self.assertEqual(c["count"], 2)
        self.assertAlmostEqual(c["peak_times_s"][1] - c["peak_times_s"][0], 24.1, delta=0.5)
        self.assertGreater(c["shape_ratio"], 2 * regime.SAWTOOTH_RATIO)          # 8.0
        self.assertGreater(c["failure_rate_ratio_drops"], 2 * regime.FAILURE_BURST_RATIO)  # 6.0
        # caveats: the episodes, the pile carried only 27 % of the rise time: low
        self.assertEqual(r["regime_confidence"], "low")
        self.assertTrue(any("episodes" in text for text in r["regime_caveats"]))


class CompliantWindTurbineAt02And10PaperSize(unittest.TestCase):
    """validation/gpu_wtfeed_V02_L11.h5 and gpu_wtfeed_V10_L11.h5 from 2 s:
    the fed wind turbine at 0.2 and 1.0 m/s, 20 s each on the GPU. Random
    crushing, the pile never carried (the paper's "relative velocity always
    greater than zero" at 0.2 m/s). At 0.2 m/s the load turns lateral after
    14 s (F_y ~100 kN against F_x 30-45 kN, docs/validation.md): the stable
    crushing stage is 2-14 s."""

    def test_random_crushing_never_carried(self):
        for name, window in (("gpu_wtfeed_V02_L11.h5", Settings(t_from=2.0, t_to=14.0)),
                             ("gpu_wtfeed_V02_L11.h5", Settings(t_from=2.0)),
                             ("gpu_wtfeed_V10_L11.h5", Settings(t_from=2.0))):
            with self.subTest(name=name, to=window.t_to):
                r = analyze(os.path.join(VALIDATION, name), window)[0]
                ev = r["evidence"]
                self.assertEqual(r["regime"], regime.CBR)
                self.assertEqual(ev["carried_by_ice_share"], 0.0)
                self.assertEqual(ev["moving_with_ice_share"], 0.0)
                self.assertFalse(ev["load_periodic"])

    def test_faster_ice_loads_harder_and_shakes_less(self):
        # the paper's Fig. 13 from 0.2 to 1.0 m/s: mean load and mean displacement
        # rise, the amplitude falls (302 -> 589 kN, 127 -> 243 mm, 71 -> 31 mm; the
        # margins are far outside a rerun's scatter, which is 0: the runs are exact)
        slow = analyze(os.path.join(VALIDATION, "gpu_wtfeed_V02_L11.h5"),
                       Settings(t_from=2.0, t_to=14.0))[0]
        fast = analyze(os.path.join(VALIDATION, "gpu_wtfeed_V10_L11.h5"),
                       Settings(t_from=2.0))[0]
        self.assertGreater(fast["load_mean"], 1.5 * slow["load_mean"])
        self.assertGreater(fast["mean_displacement"], 1.5 * slow["mean_displacement"])
        self.assertLess(fast["amplitude"], 0.6 * slow["amplitude"])


def _binary():
    path = os.environ.get("ICEDEM_BINARY") or os.path.join(syn.REPO, "build", "icedem")
    return path if os.access(path, os.X_OK) else None


@unittest.skipUnless(_binary(), "no icedem binary (ctest sets ICEDEM_BINARY)")
class UntouchedStripFromTheBinary(unittest.TestCase):
    """untouched_strip.toml run now: 1.5 s, the ice 2 m from the pile."""

    def test_no_interaction(self):
        out = tempfile.mkdtemp(prefix="icedem-analysis-")
        try:
            proc = subprocess.run([_binary(), "run", os.path.join(FIXTURES, "untouched_strip.toml"),
                                   "--out", out, "--overwrite", "--quiet"], capture_output=True,
                                  text=True, timeout=300, env=dict(os.environ, OMP_NUM_THREADS="1"))
            self.assertEqual(proc.returncode, 0, proc.stderr)
            r, _ = analyze(os.path.join(out, "history.h5"))
        finally:
            shutil.rmtree(out, ignore_errors=True)
        self.assertEqual(r["regime"], regime.NO_INTERACTION)
        self.assertEqual(r["regime_confidence"], "high")
        self.assertEqual(r["evidence"]["contact"]["share"], 0.0)
        self.assertEqual(r["load_max"], 0.0)


if __name__ == "__main__":
    unittest.main()
