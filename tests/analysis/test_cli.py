"""(g) --json keys and units, (h) PNG plots, and the sweep/compare commands,
run in-process through cli.main."""

import contextlib
import io
import json
import os
import shutil
import tempfile
import unittest

import synthetic_history as syn
from icedem_analysis import cli

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


def run_main(*args):
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = cli.main(list(args))
    return code, out.getvalue(), err.getvalue()


class _Runs(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="icedem-analysis-")
        cls.icr = syn.intermittent_crushing(f"{cls.tmp}/icr.h5")
        cls.fli = syn.frequency_lock_in(f"{cls.tmp}/fli.h5", duration=40.0)
        cls.cbr = syn.continuous_brittle_crushing(f"{cls.tmp}/cbr.h5", duration=40.0)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def assertPngs(self, paths):
        import matplotlib.image as mpimg
        for path in paths:
            self.assertTrue(os.path.isfile(path), path)
            with open(path, "rb") as f:
                self.assertEqual(f.read(8), PNG_SIGNATURE, path)
            image = mpimg.imread(path)          # decodes the whole file
            self.assertGreater(image.shape[0], 100)
            self.assertGreater(image.shape[1], 100)


class JsonOutput(_Runs):
    REQUIRED = ("regime", "dominant_frequency_hz", "peak_load_max", "peak_load_mean",
                "load_mean", "mean_displacement", "amplitude", "evidence", "iso19906",
                "bond_failure_rate", "load_max", "window", "psd")

    def test_keys_and_si_units(self):
        code, out, err = run_main(self.icr, "--json")
        self.assertEqual(code, 0, err)
        r = json.loads(out)
        for key in self.REQUIRED:
            self.assertIn(key, r)
        for key in ("natural_frequency_hz", "load_acf_period_s", "load_acf_peak",
                    "moving_with_ice_share", "coherence_load_failures_at_dominant", "checks"):
            self.assertIn(key, r["evidence"])
        # SI: the saw-tooth runs from 1e5 N to 1e5 + k * 0.136 m = 6.37e5 N, so
        # the mean load is ~3.7e5 N (not kN) and the displacement < 0.14 m (not mm)
        self.assertGreater(r["load_mean"], 1e5)
        self.assertLess(r["load_mean"], 6.4e5)
        self.assertLess(r["mean_displacement"], 0.14)
        self.assertGreater(r["iso19906"]["F_G"], 1e6)            # N: 4.94e6
        # load peaks: one per 4 s cycle in the 55.5 s window, at the saw-tooth
        # top 6.37e5 N (+- the 5 kN noise, 3 sigma = 15 kN)
        self.assertIn(r["peak_count"], (13, 14))
        self.assertAlmostEqual(r["peak_load_max"], 1e5 + syn.stiffness(1.0) * 0.136, delta=2.5e4)

    def test_cr_option(self):
        # F_G is linear in C_R: the Baltic value gives 1.8/2.8 of the Arctic one
        arctic = json.loads(run_main(self.icr, "--json")[1])["iso19906"]["F_G"]
        baltic = json.loads(run_main(self.icr, "--json", "--cr", "1.8")[1])["iso19906"]["F_G"]
        self.assertAlmostEqual(baltic / arctic, 1.8 / 2.8, places=12)

    def test_from_to(self):
        code, out, _ = run_main(self.icr, "--json", "--from", "20", "--to", "50")
        w = json.loads(out)["window"]
        # the window starts/ends on the sample at or inside the bounds (5 ms grid)
        self.assertAlmostEqual(w["t_start"], 20.0, delta=syn.DT)
        self.assertAlmostEqual(w["t_end"], 50.0, delta=syn.DT)
        self.assertEqual(json.loads(out)["regime"], "intermittent_crushing")

    def test_expect(self):
        self.assertEqual(run_main(self.icr, "--expect", "self-excited")[0], 0)
        self.assertEqual(run_main(self.icr, "--expect", "CBR")[0], 1)

    def test_text_prints_evidence(self):
        code, out, _ = run_main(self.fli)
        self.assertEqual(code, 0)
        self.assertIn("frequency_lock_in", out)
        self.assertIn("self-excited", out)          # the paper's term
        self.assertIn("ISO 19906", out)
        self.assertIn("evidence", out)


class Plots(_Runs):
    def test_single_run_plots(self):
        outdir = f"{self.tmp}/plots"
        code, out, err = run_main(self.icr, "--json", "--plots", outdir)
        self.assertEqual(code, 0, err)
        paths = json.loads(out)["plots"]
        self.assertEqual(len(paths), 3)                 # histories, PSD, four panels
        self.assertPngs(paths)

    def test_sweep(self):
        outdir = f"{self.tmp}/sweep"
        code, out, err = run_main("sweep", self.cbr, self.icr, self.fli, "--json", "--plots", outdir)
        self.assertEqual(code, 0, err)
        obj = json.loads(out)
        speeds = [r["ice_speed"] for r in obj["runs"]]
        self.assertEqual(speeds, sorted(speeds))         # sorted by ice speed
        self.assertEqual([r["regime"] for r in obj["runs"]],
                         ["intermittent_crushing", "frequency_lock_in",
                          "continuous_brittle_crushing"])
        # Fig. 13 a and b, and the Fig. 14 panel of the slowest and the fastest run
        self.assertEqual([os.path.basename(p) for p in obj["plots"]],
                         ["sweep_loads.png", "sweep_displacement.png", "sweep_interaction.png"])
        self.assertEqual(obj["panel_runs"], [self.icr, self.cbr])
        self.assertPngs(obj["plots"])

    def test_sweep_panels_chosen_by_speed(self):
        # --panels 0.1,0.04 picks the lock-in (0.1 m/s) and the saw-tooth (0.04 m/s) runs;
        # a column per run makes the figure wider: 2 columns of 4.5 in + 1 in at 110 dpi
        outdir = f"{self.tmp}/panels"
        code, out, err = run_main("sweep", self.cbr, self.icr, self.fli, "--json", "--plots", outdir,
                                  "--panels", "0.1,0.04", "--panel-span", "10")
        self.assertEqual(code, 0, err)
        obj = json.loads(out)
        self.assertEqual(sorted(obj["panel_runs"]), sorted([self.fli, self.icr]))
        import matplotlib.image as mpimg
        image = mpimg.imread(obj["plots"][-1])
        self.assertEqual(image.shape[1], int(round((4.5 * 2 + 1.0) * 110)))

    def test_sweep_window_per_run(self):
        # RUN@FROM:TO replaces --from/--to for that run only; the table shows each window
        code, out, err = run_main("sweep", f"{self.icr}@20:30", self.cbr, "--from", "15", "--json")
        self.assertEqual(code, 0, err)
        windows = {r["file"]: r["window"] for r in json.loads(out)["runs"]}
        self.assertAlmostEqual(windows[self.icr]["t_start"], 20.0, delta=syn.DT)
        self.assertAlmostEqual(windows[self.icr]["t_end"], 30.0, delta=syn.DT)
        self.assertAlmostEqual(windows[self.cbr]["t_start"], 15.0, delta=syn.DT)
        code, out, err = run_main("sweep", f"{self.icr}@:30", f"{self.cbr}@12")
        self.assertEqual(code, 0, err)
        self.assertIn("window (s)", out.splitlines()[0])
        for bad, message in ((f"{self.icr}@x", "FROM, FROM:TO or :TO"),
                             (f"{self.icr}@30:20", "ends (20 s) before it starts (30 s)"),
                             (f"{self.icr}@", "gives no window")):
            code, _, err = run_main("compare", bad, self.cbr)
            self.assertEqual(code, 2, bad)
            self.assertIn(message, err)

    def test_sweep_keeps_a_run_too_short_for_a_regime(self):
        # 1.5 natural periods of the 1 Hz pile (analyze refuses it, test_bad_input): in a
        # sweep the run keeps its loads and displacements, its regime not judged
        code, out, err = run_main("sweep", f"{self.icr}@10:11.5", self.cbr, "--json")
        self.assertEqual(code, 0, err)
        runs = {r["file"]: r for r in json.loads(out)["runs"]}
        short = runs[self.icr]
        self.assertEqual(short["regime"], "record_too_short")
        self.assertEqual(short["regime_confidence"], "low")
        self.assertIn("1.5 natural periods", short["regime_reason"])
        self.assertGreater(short["load_mean"], 0.0)
        self.assertIsNotNone(short["mean_displacement"])
        self.assertEqual(runs[self.cbr]["regime"], "continuous_brittle_crushing")

    def test_sweep_bad_panels(self):
        code, _, err = run_main("sweep", self.cbr, self.icr, "--plots", f"{self.tmp}/bad",
                                "--panels", "0.3")
        self.assertEqual(code, 2)
        self.assertIn("no run at 0.3 m/s", err)

    def test_compare_labels_by_failure_model(self):
        mc = syn.continuous_brittle_crushing(f"{self.tmp}/mc.h5", duration=40.0,
                                             failure_model="mohr_coulomb", seed=9)
        outdir = f"{self.tmp}/compare"
        code, out, err = run_main("compare", mc, self.cbr, "--json", "--plots", outdir)
        self.assertEqual(code, 0, err)
        obj = json.loads(out)
        self.assertEqual([r["label"] for r in obj["runs"]], ["mohr_coulomb", "hybrid"])
        self.assertPngs(obj["plots"])

    def test_compare_share_above_the_load_floor(self):
        # the share of the window's samples above the floor, counted here from the file
        import h5py
        import numpy as np
        with h5py.File(self.cbr, "r") as f:
            t, force = f["history/time"][:], f["history/force_x"][:]
        for floor_kn in ("20", "500"):
            code, out, err = run_main("compare", self.icr, self.cbr, "--json",
                                      "--load-floor", floor_kn)
            self.assertEqual(code, 0, err)
            r = json.loads(out)["runs"][1]
            w = r["window"]
            inside = (t >= w["t_start"] - 1e-9) & (t <= w["t_end"] + 1e-9)
            self.assertEqual(r["load_floor"], float(floor_kn) * 1e3)
            self.assertAlmostEqual(r["load_above_floor_share"],
                                   float(np.mean(force[inside] > float(floor_kn) * 1e3)),
                                   places=12)
        # the synthetic CBR load (mean 5e5 N) is above 20 kN throughout and near 500 kN
        # half of the time: the two floors must give different shares
        code, out, _ = run_main("compare", self.icr, self.cbr, "--load-floor", "20")
        self.assertIn("above 20 kN %", out.splitlines()[0])

    def test_negative_load_floor_is_an_error(self):
        code, _, err = run_main("compare", self.icr, self.cbr, "--load-floor", "-1")
        self.assertEqual(code, 2)
        self.assertIn("--load-floor", err)


if __name__ == "__main__":
    unittest.main()
