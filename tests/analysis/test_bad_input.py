"""(f) bad input: exit code 2 and a one-line message that names the problem,
never a traceback. Run through the real launcher (tools/icedem-analyze)."""

import os
import shutil
import subprocess
import sys
import tempfile
import unittest

import h5py
import numpy as np

import synthetic_history as syn


def run_tool(*args, interpreter=True):
    cmd = ([sys.executable, syn.SCRIPT] if interpreter else [syn.SCRIPT]) + list(args)
    return subprocess.run(cmd, capture_output=True, text=True, timeout=120)


class BadInput(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="icedem-analysis-")

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def assertBadInput(self, proc, *fragments):
        self.assertEqual(proc.returncode, 2, proc.stderr)
        self.assertNotIn("Traceback", proc.stderr)
        lines = proc.stderr.strip().splitlines()
        self.assertEqual(len(lines), 1, proc.stderr)          # one line
        for fragment in fragments:
            self.assertIn(fragment, lines[0])
        self.assertEqual(proc.stdout, "")

    def test_missing_file(self):
        self.assertBadInput(run_tool(f"{self.tmp}/nope.h5"), "nope.h5", "no such file")

    def test_not_hdf5(self):
        path = f"{self.tmp}/text.h5"
        with open(path, "w") as f:
            f.write("not a history\n")
        self.assertBadInput(run_tool(path), "not an HDF5 file")

    def test_missing_dataset(self):
        path = syn.intermittent_crushing(f"{self.tmp}/no_pile_x.h5", duration=20.0)
        with h5py.File(path, "a") as f:
            del f["history/pile_x"]
        self.assertBadInput(run_tool(path), "/history/pile_x", "docs/output-format.md")

    def test_missing_attribute(self):
        path = f"{self.tmp}/no_fn.h5"
        syn.intermittent_crushing(path, duration=20.0)
        with h5py.File(path, "a") as f:
            del f.attrs["pile_natural_frequency_hz"]
        self.assertBadInput(run_tool(path), "pile_natural_frequency_hz", "docs/output-format.md")

    def test_unequal_lengths(self):
        path = syn.intermittent_crushing(f"{self.tmp}/ragged.h5", duration=20.0)
        with h5py.File(path, "a") as f:
            f["history/force_x"].resize((f["history/force_x"].shape[0] - 5,))
        self.assertBadInput(run_tool(path), "/history/force_x", "equal length")

    def test_missing_row(self):
        path = syn.intermittent_crushing(f"{self.tmp}/gap.h5", duration=20.0)
        with h5py.File(path, "a") as f:
            t = f["history/time"][...]
            f["history/time"][...] = np.where(np.arange(t.size) >= 1000, t + syn.DT, t)
        self.assertBadInput(run_tool(path), "non-uniform sampling")

    def test_record_too_short_for_a_vibration_regime(self):
        # contact at 1 s + 3 natural periods of settling leaves nothing of a 2.5 s record;
        # the fallback window from the first contact holds 1.5 periods of the 1 Hz pile,
        # fewer than the 2 any vibration regime needs: refused, naming the length needed
        path = syn.intermittent_crushing(f"{self.tmp}/short.h5", duration=2.5)
        self.assertBadInput(run_tool(path), "too short for a vibration regime",
                            "still on it when the record ends 1.5 s later", "2 natural periods (2 s)")
        # the same length chosen by hand in a long record: refused the same way
        path = syn.intermittent_crushing(f"{self.tmp}/long.h5", duration=20.0)
        self.assertBadInput(run_tool(path, "--from", "10", "--to", "11.5"),
                            "too short for a vibration regime", "holds 1.5 natural periods",
                            "at least 2 (2 s)")

    def test_record_too_short_for_spectrum(self):
        # a fixed pile (no natural period), 0.1 s = 21 samples: one Welch segment of 21
        # samples, fewer than the 32 a spectrum needs
        path = syn.fixed_pile(f"{self.tmp}/ok.h5", duration=20.0)
        self.assertBadInput(run_tool(path, "--from", "10", "--to", "10.1"),
                            "too short for the spectrum", "21 samples", "32 samples")

    def test_short_records_are_analysed_not_refused(self):
        # 6 s of lock-in at f_n = 0.7 Hz (4.2 periods): pwelch's 8 segments would hold
        # 1.3 periods each; the tool takes 3 segments of 2.1 periods instead, says so and
        # gives a verdict (exit 0). With --segments 8 forced, the verdict stands but is
        # marked as resting on segments too short to resolve the displacement peak.
        path = syn.frequency_lock_in(f"{self.tmp}/fli6.h5", duration=20.0)
        proc = run_tool(path, "--from", "10", "--to", "16")
        self.assertEqual(proc.returncode, 0, proc.stderr)
        self.assertIn("Welch segments adapted to the record: K = 3", proc.stdout)
        self.assertIn("confidence", proc.stdout)
        forced = run_tool(path, "--from", "10", "--to", "16", "--segments", "8", "--json")
        self.assertEqual(forced.returncode, 0, forced.stderr)
        self.assertIn("not resolved", forced.stdout)

    def test_usage_error_is_one_line(self):
        self.assertBadInput(run_tool("run.h5", "--no-such-option"), "unrecognized arguments")


class Launcher(unittest.TestCase):
    def test_runs_from_any_shell(self):
        # started through its shebang (`/usr/bin/env python3`: here a pyenv
        # build without numpy), the script re-executes itself with /usr/bin/python3
        proc = run_tool("--help", interpreter=False)
        self.assertEqual(proc.returncode, 0, proc.stderr)
        self.assertIn("sweep", proc.stdout)

    @unittest.skipUnless(os.access(syn.SCRIPT, os.X_OK), "launcher not executable")
    def test_executable_bit(self):
        self.assertTrue(os.access(syn.SCRIPT, os.X_OK))


if __name__ == "__main__":
    unittest.main()
