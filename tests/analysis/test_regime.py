"""(a)-(c) regime verdicts on synthetic histories with known answers, and the
fixed-pile case."""

import shutil
import tempfile
import unittest

import numpy as np

import synthetic_history as syn
from icedem_analysis import contact, cycles, regime
from icedem_analysis.analysis import analyze


class _Files(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="icedem-analysis-")

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)


class IntermittentCrushing(_Files):
    """(a) saw-tooth load, period 4 s (0.25 f_n with f_n = 1 Hz), pile moving
    with the ice for 85 % of each cycle."""

    PERIOD = 4.0

    @classmethod
    def setUpClass(cls):
        super().setUpClass()
        cls.result, _ = analyze(syn.intermittent_crushing(f"{cls.tmp}/icr.h5", period=cls.PERIOD))

    def test_verdict(self):
        self.assertEqual(self.result["regime"], regime.ICR)
        # the paper's word for this case is "self-excited vibration"
        self.assertIn(self.result["regime"], regime.accepted_regimes("self-excited vibration"))

    def test_load_period_within_two_percent(self):
        # autocorrelation lag: 5 ms samples + parabolic refinement (< 0.2 %),
        # noise 1 % of the load range; the brief's tolerance is 2 %
        period = self.result["evidence"]["load_acf_period_s"]
        self.assertLess(abs(period - self.PERIOD) / self.PERIOD, 0.02)

    def test_moving_with_ice_share(self):
        # 85 % of each cycle has v_rel = 1 % V noise (< 0.1 V threshold);
        # the window holds 13.9 cycles, a partial cycle shifts the share by
        # at most 0.15 / 13.9 = 1.1 %: tolerance 2 %
        self.assertAlmostEqual(self.result["evidence"]["moving_with_ice_share"], 0.85, delta=0.02)

    def test_dominant_frequency_is_the_load_frequency(self):
        # the displacement follows the saw-tooth: PSD peak within one bin of 1/T
        f = self.result["dominant_frequency_hz"]
        self.assertLessEqual(abs(f - 1 / self.PERIOD), self.result["evidence"]["psd_bin_width_hz"])

    def test_failures_synchronised_with_load(self):
        # failure rate is a function of the cycle phase (400/s in the drop,
        # 20/s otherwise): coherence at the load frequency near 1, > 0.5
        self.assertGreater(self.result["evidence"]["coherence_load_failures_at_load_frequency"], 0.5)


class FrequencyLockIn(_Files):
    """(b) displacement sinusoid at f_n = 0.7 Hz with velocity amplitude V,
    saw-tooth load locked to it."""

    F_N = 0.7
    SPEED = 0.1

    @classmethod
    def setUpClass(cls):
        super().setUpClass()
        cls.result, _ = analyze(syn.frequency_lock_in(f"{cls.tmp}/fli.h5", f_n=cls.F_N,
                                                      speed=cls.SPEED))

    def test_verdict(self):
        self.assertEqual(self.result["regime"], regime.FLI)

    def test_dominant_frequency_within_one_bin(self):
        # Welch bins are fs/nfft = 200/4096 = 0.049 Hz apart; f_n = 0.7 Hz lies
        # between two bins, the peak is one of them
        f = self.result["dominant_frequency_hz"]
        self.assertLessEqual(abs(f - self.F_N), self.result["evidence"]["psd_bin_width_hz"])

    def test_amplitude_and_mean(self):
        # amplitude = sqrt(2) std of a sinusoid = its amplitude V/omega; the
        # 54.7 s window holds 38.3 cycles, the partial cycle changes the
        # variance by < 0.5 %: tolerance 1 %. Mean 5e5 N / k; the partial cycle
        # shifts it by < A / (pi * 38) = 0.2 mm: tolerance 0.5 mm.
        amp = self.SPEED / (2 * np.pi * self.F_N)
        self.assertAlmostEqual(self.result["amplitude"], amp, delta=0.01 * amp)
        mean = 5.0e5 / syn.stiffness(self.F_N)
        self.assertAlmostEqual(self.result["mean_displacement"], mean, delta=0.5e-3)

    def test_moving_with_ice_share(self):
        # v_rel = V (1 - cos): |v_rel| < 0.1 V for 2 acos(0.9) / 2 pi = 14.4 %
        # of the cycle; velocity noise (2 % V) blurs the edges by ~1 %: tolerance 2 %
        self.assertAlmostEqual(self.result["evidence"]["moving_with_ice_share"],
                               np.arccos(0.9) / np.pi, delta=0.02)


class ContinuousBrittleCrushing(_Files):
    """(c) low-pass white-noise load, pile response by lsim, V = 0.5 m/s."""

    @classmethod
    def setUpClass(cls):
        super().setUpClass()
        cls.result, _ = analyze(syn.continuous_brittle_crushing(f"{cls.tmp}/cbr.h5"))

    def test_verdict(self):
        self.assertEqual(self.result["regime"], regime.CBR)
        self.assertIn(self.result["regime"], regime.accepted_regimes("random"))

    def test_load_not_periodic(self):
        # noise low-passed at 3 Hz: no ACF peak near the 0.5 threshold
        # (measured ~0.1; the white-noise standard error is 1/sqrt(N) < 0.01)
        self.assertLess(self.result["evidence"]["load_acf_peak"], 0.3)

    def test_displacement_peak_still_near_natural_frequency(self):
        # a damped pile filters broadband load: its displacement peaks near
        # f_n (half-power band 2 zeta f_n = 0.3 Hz) although the regime is
        # random; this is why the verdict rests on the load, not on x
        self.assertLess(abs(self.result["dominant_frequency_hz"] - 1.0), 0.15)

    def test_never_moves_with_the_ice(self):
        # pile velocity std ~ 0.06 m/s << 0.45 m/s needed for |v_rel| < 0.05
        self.assertEqual(self.result["evidence"]["moving_with_ice_share"], 0.0)

    def test_bond_failure_rate(self):
        # Poisson, 300 /s over 56 s: 16800 +- 130 failures, i.e. 1 %;
        # tolerance 3 % (3 standard deviations)
        self.assertAlmostEqual(self.result["bond_failure_rate"], 300.0, delta=9.0)


class FixedPile(_Files):
    @classmethod
    def setUpClass(cls):
        super().setUpClass()
        cls.result, _ = analyze(syn.fixed_pile(f"{cls.tmp}/fixed.h5"))

    def test_no_vibration_regime(self):
        self.assertEqual(self.result["regime"], regime.NOT_APPLICABLE)
        self.assertIn("fixed pile", self.result["regime_note"])
        self.assertEqual(self.result["load_character"], "random")
        # no motion: exactly zero displacement statistics
        self.assertEqual(self.result["amplitude"], 0.0)
        self.assertEqual(self.result["dominant_frequency_source"], "force_x")

    def test_window_starts_at_load_build_up(self):
        # no settling time for a fixed pile; contact at 1.0 s and the load
        # exceeds half its mean at once: start within one sample of 1.0 s
        self.assertAlmostEqual(self.result["window"]["t_start"], syn.CONTACT, delta=syn.DT)


def saw_tooth_cycles(count=5, period=2.0, shape=5.0, failure_ratio=10.0):
    """Hand-made cycle evidence: `count` drops `period` apart, rising `shape`
    times as long as they drop, failures `failure_ratio` times denser in the drops."""
    c = cycles.Cycles(swing=1.0)
    c.cycles = [cycles.Cycle(peak=i, trough_before=i, trough_after=i, rise_s=shape, drop_s=1.0,
                             rise_partial=False, drop_span=(i, i), rise_span=(i, i))
                for i in range(count)]
    c.peak_times = [i * period for i in range(count)]
    c.period = period if count >= 2 else None
    c.period_cv = 0.0 if count >= 3 else None
    c.longest_rise = period * shape / (shape + 1.0)
    c.shape_ratio = shape
    c.failure_ratio = failure_ratio
    c.moving_in_rises = 0.9
    return c


class RuleOrder(unittest.TestCase):
    """The rules of docs/analysis.md section 5 on hand-made evidence."""

    def evidence(self, **kw):
        base = dict(fixed=False, natural_frequency=1.0, ice_speed=0.1, dominant_frequency=1.0,
                    bin_width=0.05, load_period=1.0, load_acf=0.9, moving_with_ice=0.3,
                    cycles=saw_tooth_cycles(period=1.0), window_periods=50.0, segment_periods=10.0,
                    contact=contact.Contact(share=1.0, episodes=1, mean_episode_s=50.0,
                                            mean_gap_s=None, longest_gap_s=0.0, touched=True))
        base.update(kw)
        return regime.Evidence(**base)

    def test_thresholds(self):
        classify = regime.classify
        self.assertEqual(classify(self.evidence()).regime, regime.FLI)
        # just under the periodicity threshold, irregular cycles, the pile hardly moving
        # with the ice: random
        irregular = saw_tooth_cycles(period=1.0, shape=1.0)
        irregular.period_cv = 0.5
        self.assertEqual(classify(self.evidence(load_acf=0.49, cycles=irregular,
                                                moving_with_ice=0.02)).regime, regime.CBR)
        # the same load with the pile moving with the ice 30 % of the time is not random
        # crushing, and not ICR (no saw-tooth): neither rule
        self.assertEqual(classify(self.evidence(load_acf=0.49, cycles=irregular)).regime,
                         regime.INDETERMINATE)
        # load at 0.5 f_n with the pile moving with the ice 30 % of the time: ICR
        slow = saw_tooth_cycles(period=2.0)
        self.assertEqual(classify(self.evidence(load_period=2.0, dominant_frequency=0.5,
                                                cycles=slow)).regime, regime.ICR)
        # same, but moving with the ice only 10 %: ICR in episodes (the saw-tooth
        # drops burst; ICR_EPISODES_MIN_SHARE), said in the reason and a caveat
        episodes = classify(self.evidence(load_period=2.0, dominant_frequency=0.5, cycles=slow,
                                          moving_with_ice=0.1))
        self.assertEqual(episodes.regime, regime.ICR)
        self.assertIn("in episodes", episodes.reason)
        self.assertTrue(any("episodes" in text for text, _ in episodes.caveats))
        # just under the episodes' share: neither rule
        self.assertEqual(classify(self.evidence(load_period=2.0, dominant_frequency=0.5, cycles=slow,
                                                moving_with_ice=0.099)).regime,
                         regime.INDETERMINATE)
        # the same cycles rising as fast as they drop are no saw-tooth: not ICR
        self.assertEqual(classify(self.evidence(load_period=2.0, dominant_frequency=0.5,
                                                cycles=saw_tooth_cycles(period=2.0, shape=1.9))
                                  ).regime, regime.INDETERMINATE)
        # periodic load at 2 f_n: above the lock-in band, not ICR
        self.assertEqual(classify(self.evidence(load_period=0.5,
                                                cycles=saw_tooth_cycles(period=0.5))).regime,
                         regime.INDETERMINATE)
        # the same load at 2 f_n with the pile never near the ice speed (m = 0, so no
        # lock-in) and no slow build-up: the ice failing at its own rate, CBR with that
        # said; with m = 4.9 % too, and with m = 5 % (FLI's share) not
        fast = saw_tooth_cycles(period=0.5, shape=1.0, failure_ratio=1.0)
        for m, expected in ((0.0, regime.CBR), (0.049, regime.CBR), (0.05, regime.INDETERMINATE)):
            v = classify(self.evidence(load_period=0.5, cycles=fast, moving_with_ice=m,
                                       carried_by_ice=0.0))
            self.assertEqual(v.regime, expected, m)
        v = classify(self.evidence(load_period=0.5, cycles=fast, moving_with_ice=0.0,
                                   carried_by_ice=0.0))
        self.assertIn("failure length V / f_F = 0.05 m", " ".join(t for t, _ in v.caveats))
        # lock-in band edge 0.8 f_n is inside (load period 1.25 s), 0.79 is ICR
        self.assertEqual(classify(self.evidence(load_period=1.25, dominant_frequency=0.8,
                                                cycles=saw_tooth_cycles(period=1.25))).regime,
                         regime.FLI)
        self.assertEqual(classify(self.evidence(load_period=1 / 0.79, dominant_frequency=0.79,
                                                cycles=saw_tooth_cycles(period=1 / 0.79))).regime,
                         regime.ICR)

    def test_contact_rules_come_first(self):
        # the same lock-in evidence with the pile in contact 9.9 % of the time: barely
        # touched; 10 % .. 49.9 %: separate impacts; 50 %: the crushing rules apply
        def share(value):
            return contact.Contact(share=value, episodes=5, mean_episode_s=0.1, mean_gap_s=0.5,
                                   longest_gap_s=1.0, touched=value > 0)
        self.assertEqual(regime.classify(self.evidence(contact=share(0.099))).regime,
                         regime.NO_INTERACTION)
        self.assertEqual(regime.classify(self.evidence(contact=share(0.10))).regime,
                         regime.INTERMITTENT_CONTACT)
        self.assertEqual(regime.classify(self.evidence(contact=share(0.499))).regime,
                         regime.INTERMITTENT_CONTACT)
        self.assertEqual(regime.classify(self.evidence(contact=share(0.5))).regime, regime.FLI)
        # a fixed pile never touched: no interaction, not "fixed"
        self.assertEqual(regime.classify(self.evidence(fixed=True, contact=share(0.0))).regime,
                         regime.NO_INTERACTION)
        self.assertEqual(regime.classify(self.evidence(fixed=True)).regime, regime.NOT_APPLICABLE)

    def test_confidence_falls_with_the_cycle_count(self):
        # ICR on 3+ regular cycles and clear evidence: high; 2 cycles: medium (one minor
        # caveat); 1 cycle: low (a major caveat: the period is only bounded from below)
        def icr(count):
            v = regime.classify(self.evidence(load_period=None, load_acf=0.0, dominant_frequency=0.3,
                                              moving_with_ice=0.6,
                                              cycles=saw_tooth_cycles(count=count, period=3.0)))
            self.assertEqual(v.regime, regime.ICR)
            return v.confidence
        self.assertEqual([icr(5), icr(2), icr(1)], ["high", "medium", "low"])


class Aliases(unittest.TestCase):
    def test_paper_and_iso_names(self):
        self.assertEqual(regime.accepted_regimes("Lock-in"), {regime.FLI})
        self.assertEqual(regime.accepted_regimes("ICR"), {regime.ICR})
        self.assertEqual(regime.accepted_regimes("random vibration"), {regime.CBR})
        self.assertEqual(regime.accepted_regimes("self-excited"), {regime.ICR, regime.FLI})
        self.assertEqual(regime.accepted_regimes("untouched"), {regime.NO_INTERACTION})
        self.assertEqual(regime.accepted_regimes("impacts"), {regime.INTERMITTENT_CONTACT})
        self.assertEqual(regime.accepted_regimes("nonsense"), set())


if __name__ == "__main__":
    unittest.main()
