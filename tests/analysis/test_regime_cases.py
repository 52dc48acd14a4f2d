"""Regime verdicts on the synthetic records that the first verdict got wrong
or refused (issue 16): a saw-tooth window of two long cycles, an untouched
and a barely touched pile, a train of impacts, and short records of a slow
pile that pwelch's 8 segments cannot cover."""

import shutil
import tempfile
import unittest

import h5py
import numpy as np

import synthetic_history as syn
from icedem_analysis import cycles, regime, statistics
from icedem_analysis.analysis import Settings, analyze
from icedem_analysis.errors import InputError
from icedem_analysis.spectra import WelchOptions

#: the wind turbine's natural frequency (inputs/wind_turbine.toml)
F_N_WT = 0.282


class _Files(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="icedem-analysis-")

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)


class TwoLongSawToothCycles(_Files):
    """The record of the issue: 40 s at 0.04 m/s on the wind turbine's pile
    (f_n = 0.282 Hz), contact at 3 s, saw-tooth cycles of 18 s (85 % loading
    with the pile carried by the ice, 15 % drop with a failure burst)."""

    PERIOD = 18.0

    @classmethod
    def setUpClass(cls):
        super().setUpClass()
        cls.path = syn.intermittent_crushing(f"{cls.tmp}/icr40.h5", period=cls.PERIOD, f_n=F_N_WT,
                                             duration=40.0, contact=3.0)
        cls.result, _ = analyze(cls.path)

    def test_default_options_give_intermittent_crushing(self):
        # refused before ("record too short ... 31.9 s"); now analysed with adapted segments
        r = self.result
        self.assertEqual(r["regime"], regime.ICR)
        self.assertTrue(r["psd"]["segments_adapted"])
        self.assertLess(r["psd"]["segments"], 8)
        # each segment holds the 2 natural periods (7.09 s) the adaptation aims at
        self.assertGreaterEqual(r["psd"]["segment_natural_periods"], 2.0)

    def test_two_cycles_and_their_period(self):
        # window 13.6 .. 40 s holds the drops at 3 + 0.85 * 18 = 18.3 s and 36.3 s;
        # the zigzag times them on the load low-passed at 2 f_n (zero-phase: no lag,
        # but the corner of the saw-tooth is rounded over ~1 / (2 pi 0.56 Hz) =
        # 0.28 s, moving the peak that much earlier): peaks within 0.5 s, and the
        # period, where the rounding cancels, within 0.1 s (0.6 %)
        c = self.result["evidence"]["cycles"]
        self.assertEqual(c["count"], 2)
        self.assertAlmostEqual(c["period_s"], self.PERIOD, delta=0.1)
        for t, expected in zip(c["peak_times_s"], (18.3, 36.3)):
            self.assertAlmostEqual(t, expected, delta=0.5)

    def test_saw_tooth_and_failure_burst(self):
        # the complete rise: 10 -> 90 % of 15.3 s = 12.24 s; the drop 90 -> 10 % of
        # 2.7 s = 2.16 s: ratio 5.67; the 5 kN noise and the low-pass move each
        # crossing by < 0.1 s: tolerance 10 %. Failures 400 /s in the drop against
        # 20 /s while loading: ratio ~10 (the timed drop covers most of the burst)
        c = self.result["evidence"]["cycles"]
        self.assertAlmostEqual(c["shape_ratio"], 12.24 / 2.16, delta=0.1 * 12.24 / 2.16)
        self.assertEqual(c["rise_partial"], [True, False])  # the window cut the first rise
        self.assertGreater(c["failure_rate_ratio_drops"], regime.FAILURE_BURST_RATIO * 2)
        self.assertGreater(c["moving_with_ice_in_rises"], 0.95)

    def test_confidence_medium_with_two_cycles(self):
        self.assertEqual(self.result["regime_confidence"], "medium")
        self.assertEqual(self.result["regime_caveats"], ["two load cycles in the window"])

    def test_autocorrelation_alone_cannot_see_it(self):
        # the reason for the cycle analysis: the cycle (18 s) is longer than half the
        # window (13.2 s), so the autocorrelation finds no periodicity
        self.assertFalse(self.result["evidence"]["load_acf_period_s"])

    def test_what_the_issue_tried(self):
        # `--from 5 --segments 2` called it continuous brittle crushing before
        r, _ = analyze(self.path, Settings(t_from=5.0, welch=WelchOptions(segments=2)))
        self.assertEqual(r["regime"], regime.ICR)
        self.assertEqual(r["evidence"]["cycles"]["count"], 2)


class RingingPileCarriedByTheIce(_Files):
    """The paper's cycle (8.5 s, 2.4 natural periods of the wind turbine),
    rising for 75 % of it, with the carried pile ringing at f_n by 0.5 V, as
    the wind turbine's does at 0.04 m/s (docs/validation.md). As sampled,
    |v_rel| is below 0.1 V only where the ringing crosses zero; the ICR rule
    reads the relative velocity's running median over one natural period."""

    LOADING = 0.75

    @classmethod
    def setUpClass(cls):
        super().setUpClass()
        cls.result, _ = analyze(syn.intermittent_crushing(
            f"{cls.tmp}/ringing.h5", period=8.5, f_n=F_N_WT, loading=cls.LOADING, duration=60.0,
            contact=3.0, ringing=0.5))

    def test_intermittent_crushing(self):
        self.assertEqual(self.result["regime"], regime.ICR)

    def test_raw_share_too_short_for_the_rule(self):
        # a sinusoid of amplitude 0.5 V is within 0.1 V of its centre 2/pi asin(0.2) =
        # 12.8 % of the time; 75 % of each cycle rings: 9.6 %, below ICR's 20 %. The 1 %
        # noise on the carried pile moves this by < 0.5 %: tolerance 1 %
        share = self.result["evidence"]["moving_with_ice_share"]
        self.assertLess(share, regime.ICR_MIN_SHARE)
        self.assertAlmostEqual(share, self.LOADING * 0.128, delta=0.01)

    def test_carried_share_from_the_running_median(self):
        # the median over one natural period T is the loading value once the part of
        # the window in the loading stage holds the ringing's median within 0.1 V:
        # its quantile 1/2 + asin(0.2)/pi = 0.564 of it, so 0.5/0.564 = 0.887 of the
        # window, the centre 0.387 T inside the stage. Each loading stage keeps at
        # least 6.375 s - 2 x 0.387 x 3.546 s = 3.63 s of 8.5 s (42.7 %), at most all
        # of it (75 %)
        carried = self.result["evidence"]["carried_by_ice_share"]
        self.assertGreaterEqual(carried, 0.427)
        self.assertLessEqual(carried, self.LOADING + 0.01)
        self.assertGreater(self.result["evidence"]["cycles"]["moving_with_ice_in_rises"],
                           regime.MOVING_IN_RISES)


class PeriodMedian(_Files):
    def test_ringing_about_a_mean_gives_the_mean(self):
        # 0.3 + 2 sin(2 pi f_n t) at 200 Hz: the window is round(fs / f_n) samples made
        # odd, one sample off a whole period at most, which shifts the median by at
        # most the sinusoid's slope over half a sample: 2 x pi / 709 = 0.0089
        fs, f_n = 200.0, F_N_WT
        t = np.arange(0.0, 40.0, 1.0 / fs)
        median = statistics.period_median(0.3 + 2.0 * np.sin(2.0 * np.pi * f_n * t), fs, f_n)
        inner = slice(int(fs / f_n), -int(fs / f_n))   # the window lies within the record
        np.testing.assert_allclose(median[inner], 0.3, atol=2.0 * np.pi / 709)

    def test_random_crushing_is_never_carried(self):
        # the synthetic random crushing keeps the pile near rest: v_rel ~ V
        r, _ = analyze(syn.continuous_brittle_crushing(f"{self.tmp}/cbr.h5"))
        self.assertEqual(r["evidence"]["carried_by_ice_share"], 0.0)


class ThreeLongCycles(_Files):
    def test_three_cycles_high_confidence(self):
        # 70 s at 0.04 m/s, 18 s cycles: drops at 18.3, 36.3, 54.3 s in the window
        # 13.6 .. 70 s: three regular cycles, nothing near a threshold: high
        path = syn.intermittent_crushing(f"{self.tmp}/icr70.h5", period=18.0, f_n=F_N_WT,
                                         duration=70.0, contact=3.0)
        r, _ = analyze(path)
        self.assertEqual(r["regime"], regime.ICR)
        self.assertEqual(r["evidence"]["cycles"]["count"], 3)
        self.assertEqual(r["regime_confidence"], "high")


class UntouchedPile(_Files):
    def test_no_interaction(self):
        # called continuous brittle crushing before; the pile_contacts are all 0, the
        # window runs from the ramp end (0.99 s) to the end
        r, _ = analyze(syn.untouched_pile(f"{self.tmp}/none.h5"))
        self.assertEqual(r["regime"], regime.NO_INTERACTION)
        self.assertEqual(r["regime_confidence"], "high")
        self.assertEqual(r["evidence"]["contact"]["share"], 0.0)
        self.assertEqual(r["load_max"], 0.0)
        self.assertAlmostEqual(r["window"]["t_start"], 0.99, delta=syn.DT)

    def test_barely_touched(self):
        # one 0.3 s touch at 15 s of a 20 s record: from the touch to the end is 5 s,
        # 1.4 natural periods, too short for a window; the window runs from the ramp
        # end (0.99 s) instead, contact 0.3 / 19.01 s = 1.6 %: barely touched
        r, _ = analyze(syn.untouched_pile(f"{self.tmp}/touch.h5", touch=(15.0, 15.3)))
        self.assertEqual(r["regime"], regime.NO_INTERACTION)
        self.assertAlmostEqual(r["evidence"]["contact"]["share"], 0.3 / 19.01, delta=0.001)
        self.assertEqual(r["evidence"]["contact"]["episodes"], 1)
        self.assertIn("reaches the pile only", r["window"]["shortened"])
        self.assertEqual(r["regime_confidence"], "low")     # two minor caveats

    def test_interaction_that_has_only_begun_is_refused(self):
        # contact from 17 s to the end (20 s): 3 s = 0.85 natural periods of
        # interaction, still going on: nothing to judge yet (exit code 2 on the
        # command line, test_bad_input checks the form of such messages)
        path = syn.untouched_pile(f"{self.tmp}/late.h5", touch=(17.0, 20.1))
        with self.assertRaises(InputError) as caught:
            analyze(path)
        self.assertIn("still on it when the record ends", str(caught.exception))


class TrainOfImpacts(_Files):
    """The demo's kind of record: 20 ms impacts every 64-96 ms on a 10 Hz pile,
    free about three quarters of the time."""

    @classmethod
    def setUpClass(cls):
        super().setUpClass()
        cls.result, _ = analyze(syn.intermittent_impacts(f"{cls.tmp}/impacts.h5"))

    def test_intermittent_contact(self):
        r = self.result
        self.assertEqual(r["regime"], regime.INTERMITTENT_CONTACT)
        self.assertEqual(r["regime_confidence"], "high")
        self.assertIn("separate impact", r["regime_reason"])

    def test_contact_evidence(self):
        # 20 ms of contact per 80 ms mean interval: 25 %; the jitter of the intervals
        # (+-20 %) over the ~7 impacts of the 0.6 s window moves it by a few per cent
        c = self.result["evidence"]["contact"]
        self.assertAlmostEqual(c["share"], 0.25, delta=0.05)
        self.assertGreaterEqual(c["episodes"], 6)
        self.assertAlmostEqual(c["mean_episode_s"], 0.02, delta=0.002)   # 20 samples at 1 kHz


class ShortRecordsOfASlowPile(_Files):
    def test_twenty_seconds_of_random_crushing(self):
        # 20 s at 0.2 m/s on the wind turbine's pile was refused ("a window of at least
        # 31.9 s"); the steady stage 11.6 .. 20 s holds 2.36 natural periods: one
        # Welch segment, CBR with low confidence (a short window is a major caveat)
        r, _ = analyze(syn.continuous_brittle_crushing(f"{self.tmp}/cbr20.h5", f_n=F_N_WT,
                                                       speed=0.2, duration=20.0))
        self.assertEqual(r["regime"], regime.CBR)
        self.assertEqual(r["psd"]["segments"], 1)
        self.assertIn("adapted", r["psd"]["segments_note"])
        self.assertEqual(r["regime_confidence"], "low")
        self.assertTrue(any("short window" in c for c in r["regime_caveats"]))
        self.assertAlmostEqual(r["window"]["natural_periods"], (20.0 - 1.0 - 3 / F_N_WT) * F_N_WT,
                               delta=0.01)

    def test_start_up_included_when_the_steady_stage_is_too_short(self):
        # 12 s: the steady stage 11.6 .. 12 s is 0.1 natural periods; the window starts
        # at the first contact (1 s) instead: 3.1 periods, with the start-up, said so
        r, _ = analyze(syn.continuous_brittle_crushing(f"{self.tmp}/cbr12.h5", f_n=F_N_WT,
                                                       speed=0.2, duration=12.0))
        self.assertEqual(r["regime"], regime.CBR)
        self.assertAlmostEqual(r["window"]["t_start"], syn.CONTACT, delta=syn.DT)
        self.assertIn("start-up", r["window"]["shortened"])
        self.assertTrue(any("start-up" in c for c in r["regime_caveats"]))


class StartUpFailure(_Files):
    """A fresh, straight ice edge fails first at a load well above any later
    one (the wind turbine: 2.7 MN, then at most 0.5-1.2 MN). The paper's
    cycle (8.5 s, 85 % loading with the pile carried) on the wind turbine's
    pile, contact at 3 s, the first cycle 3 periods long: its load
    (1e5 + k V 0.85 t) peaks at 3 + 0.85 x 25.5 = 24.7 s at 372 kN, the
    later cycles at 191 kN (1.95 x less), every 8.5 s from 35.7 s."""

    PERIOD, FIRST = 8.5, 3.0

    def record(self, name, duration, startup):
        return syn.intermittent_crushing(f"{self.tmp}/{name}.h5", period=self.PERIOD, f_n=F_N_WT,
                                         duration=duration, contact=3.0, startup=startup)

    def test_the_window_starts_after_it(self):
        r, _ = analyze(self.record("startup90", 90.0, self.FIRST))
        w = r["window"]
        # the zero-phase low-pass at 2 f_n rounds the saw-tooth's corner over ~0.3 s
        self.assertAlmostEqual(w["t_startup_peak"], 3.0 + 0.85 * 25.5, delta=0.5)
        # the drop lasts 0.15 x 25.5 = 3.8 s; the low-passed load is down to 20 % of
        # the way from its floor within it
        self.assertGreater(w["t_startup_drop"], w["t_startup_peak"])
        self.assertLess(w["t_startup_drop"], 3.0 + 25.5)
        # rest 61 s >= 2 x 21.7 s of loading after the settling of 3 periods: settled
        self.assertAlmostEqual(w["t_start"], w["t_startup_drop"] + 3.0 / F_N_WT, delta=syn.DT)
        self.assertIn("after the start-up failure", w["rule"])
        self.assertGreater(w["startup_standout"], 1.5)
        # the regular cycles then decide, the start-up's load is not in the statistics:
        # peaks at 44.2, 52.7, ..., 86.7 s, 6 of them, 8.5 s apart
        c = r["evidence"]["cycles"]
        self.assertEqual(r["regime"], regime.ICR)
        self.assertEqual(c["count"], 6)
        self.assertAlmostEqual(c["period_s"], self.PERIOD, delta=0.1)
        self.assertLess(r["load_max"], w["startup_peak"])

    def test_a_cycle_a_little_higher_is_not_skipped(self):
        # a first cycle 1.3 periods long peaks at 1e5 + 1.3 x 90.7 kN = 218 kN, 1.14 x the
        # later ones: cycles of intermittent crushing differ as much, the rule needs 1.5 x;
        # the usual start (3 natural periods after contact)
        r, _ = analyze(self.record("regular90", 90.0, 1.3))
        self.assertIsNone(r["window"]["t_startup_peak"])
        self.assertNotIn("start-up failure", r["window"]["rule"])
        self.assertAlmostEqual(r["window"]["t_start"], 3.0 + 3.0 / F_N_WT, delta=syn.DT)

    def test_kept_where_the_rest_is_too_short(self):
        # 50 s: 22 s after the drop, fewer than twice the 21.7 s of loading: were the first
        # cycle a regular one, the rest could not hold two of it; the window keeps it
        r, _ = analyze(self.record("startup50", 50.0, self.FIRST))
        self.assertIsNone(r["window"]["t_startup_peak"])
        self.assertLess(r["window"]["t_start"], 3.0 + 0.85 * 25.5)

    def test_no_settling_where_it_does_not_fit(self):
        # 75 s: 47 s after the drop (>= 43.4 s) but 36 s after the settling: the window
        # starts at the drop, and says the spring-back is in it
        r, _ = analyze(self.record("startup75", 75.0, self.FIRST))
        w = r["window"]
        self.assertAlmostEqual(w["t_start"], w["t_startup_drop"], delta=syn.DT)
        self.assertIn("no settling", w["rule"])

    def test_kept_where_the_ice_then_leaves_the_pile(self):
        # the first failure, then the sheet no longer bears on the pile: no steady stage to
        # skip to; the one failure is the record (the stiff strip, test_icedem_histories)
        path = self.record("leaves90", 90.0, self.FIRST)
        with h5py.File(path, "r+") as f:
            g = f["history"]
            after = g["time"][:] > 3.0 + 25.5
            for name in ("pile_contacts", "force_x"):
                values = g[name][:]
                values[after] = 0
                g[name][...] = values
        r, _ = analyze(path)
        self.assertIsNone(r["window"]["t_startup_peak"])

    def test_explicit_window_is_kept(self):
        r, _ = analyze(self.record("startup90b", 90.0, self.FIRST), Settings(t_from=5.0))
        self.assertAlmostEqual(r["window"]["t_start"], 5.0, delta=syn.DT)


class PartialFailure(_Files):
    """Cycles of 15 s on the wind turbine's pile, every failure a burst,
    the third only partial: the pile springs back to 65 % of its peak, the
    load drops by 35 % of a normal cycle (21 % of the record's range, less
    than the 40 % swing of a counted drop), and the next cycle peaks 1.65 x
    higher. In the window (13.6-80 s): failures at 15.75 + 15 j s, drops
    counted at 4 of them, spaced 15, 30, 15 s (CV 0.35)."""

    def test_the_cycles_are_counted_by_their_failure_bursts(self):
        r, _ = analyze(syn.partial_failure_cycles(f"{self.tmp}/partial.h5"))
        c = r["evidence"]["cycles"]
        self.assertEqual(r["regime"], regime.ICR)
        self.assertEqual(c["count"], 4)
        self.assertGreater(c["period_cv"], regime.REGULAR_CV)
        # one burst per failure, each within its drop (1.95 s from 15.75 + 15 j s)
        self.assertEqual(len(c["failure_burst_times_s"]), 5)
        for j, t in enumerate(c["failure_burst_times_s"]):
            self.assertGreaterEqual(t, 15.75 + 15.0 * j - 0.5)
            self.assertLessEqual(t, 15.75 + 2.25 + 15.0 * j + 0.5)
        # the spacing of the bursts: 15 s to within the smoothing's 0.9 s
        self.assertAlmostEqual(c["failure_burst_period_s"], 15.0, delta=0.5)
        self.assertLess(c["failure_burst_cv"], 0.05)
        self.assertEqual(c["drops_with_failure_burst"], 4)
        self.assertIn("5 cycles of", r["regime_reason"])
        self.assertIn("by the failure bursts", r["regime_reason"])
        self.assertFalse(any("irregular" in text for text in r["regime_caveats"]))

    def test_regular_drops_keep_their_own_period(self):
        r, _ = analyze(syn.partial_failure_cycles(f"{self.tmp}/full.h5", partial=None))
        c = r["evidence"]["cycles"]
        self.assertEqual(r["regime"], regime.ICR)
        self.assertEqual(c["count"], 5)
        self.assertLess(c["period_cv"], regime.REGULAR_CV)
        self.assertNotIn("by the failure bursts", r["regime_reason"])

    def test_a_steady_failure_rate_has_no_train_of_bursts(self):
        # random crushing with contact gaps: 300 failures/s (Poisson), none for 3 s of
        # every 8 s. The gaps split the record into regions above a level of 10 % of the
        # highest average (seven of them, 8 s apart: a false train of bursts); the level's
        # other bound, 2 x the median average (~600/s), lies above every average
        rng = np.random.default_rng(7)
        t = np.arange(int(60.0 / syn.DT)) * syn.DT
        rate = np.where(np.mod(t, 8.0) < 5.0, 300.0, 0.0)
        steady = rng.poisson(rate * syn.DT)
        self.assertLessEqual(len(cycles.failure_bursts(steady, 1.0 / syn.DT, F_N_WT)), 1)


class FreshEdges(_Files):
    """Twelve saw-tooth cycles of 12-15 s with two long loadings (40 s, to
    2.7 x the others' load: a fresh edge) among them. The long loadings set
    the load range, so only their two drops swing 40 % of it; the twelve
    failure bursts are irregular (CV ~0.5, the two long spacings) but
    outnumber the drops, a burst in every drop."""

    def test_the_period_is_the_bursts_median_spacing(self):
        r, _ = analyze(syn.cycles_with_fresh_edges(f"{self.tmp}/edges.h5"))
        c = r["evidence"]["cycles"]
        self.assertEqual(r["regime"], regime.ICR)
        self.assertEqual(c["count"], 2)   # the two fresh edges' drops only
        self.assertGreater(c["failure_burst_cv"], regime.REGULAR_CV)
        self.assertGreaterEqual(len(c["failure_burst_times_s"]), 11)
        self.assertEqual(c["timed_by"], "failure_bursts_irregular")
        # the median spacing of the bursts is a 12-15 s cycle's, not the drops' (~80 s)
        self.assertGreaterEqual(c["failure_burst_period_s"], 12.0)
        self.assertLessEqual(c["failure_burst_period_s"], 15.0)
        self.assertRegex(r["regime_reason"], r"1[12] irregular cycles, a median 1[2-5]\.?\d* s")
        self.assertTrue(any("failure-burst spacing CV" in text for text in r["regime_caveats"]))
        self.assertEqual(r["regime_confidence"], "medium")

    def test_regular_bursts_are_not_called_irregular(self):
        r, _ = analyze(syn.partial_failure_cycles(f"{self.tmp}/partial.h5"))
        self.assertEqual(r["evidence"]["cycles"]["timed_by"], "failure_bursts")


if __name__ == "__main__":
    unittest.main()
