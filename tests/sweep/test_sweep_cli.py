"""tools/sweep.py's command line: lists of numbers that start with a minus (step-down depths,
negative tilts) are taken after a space as after '=' (argparse alone refused them); a list that is
not numbers, or an unknown backend, is a one-line error before anything runs.

Run by CTest (tests/CMakeLists.txt); WBC_TEST_HOST names the wbc_host under test.
"""
import csv
import os
import subprocess
import sys
import tempfile
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
HOST = os.environ.get("WBC_TEST_HOST", os.path.join(ROOT, "build/bin/wbc_host"))


class SweepCommandLine(unittest.TestCase):
    def test_negative_lists_after_a_space(self):
        with tempfile.TemporaryDirectory(prefix="wbc_test_sweep_cli_") as out:
            r = subprocess.run([sys.executable, os.path.join(ROOT, "tools/sweep.py"), "--host", HOST,
                                "--heights", "-0.005,0", "--controllers", "impedance",
                                "--backends", "mujoco", "--jobs", "1", "--out", out],
                               capture_output=True, text=True, timeout=300)
            self.assertEqual(r.returncode, 0, r.stderr)
            with open(os.path.join(out, "sweep.csv"), newline="") as f:
                rows = list(csv.DictReader(f))
            self.assertEqual(sorted(float(row["height_m"]) for row in rows), [-0.005, 0.0])  # a pit and flat
            self.assertTrue(all(row["success"] == "True" for row in rows), rows)

    def test_bad_lists_are_one_line_errors_before_anything_runs(self):
        with tempfile.TemporaryDirectory(prefix="wbc_test_sweep_cli_") as d:
            out = os.path.join(d, "out")
            for args, msg in [(["--heights", "x"], "--heights: expects numbers separated by commas, got 'x'"),
                              (["--heights", "0.01,,abc"], "--heights: expects numbers separated by commas"),
                              (["--tilt-y", "nan"], "--tilt-y: expects numbers separated by commas, got 'nan'"),
                              (["--push-phases", ""], "--push-phases: expects numbers separated by commas"),
                              (["--backends", "mujoco,ode"], "--backends: unknown backend 'ode'")]:
                r = subprocess.run([sys.executable, os.path.join(ROOT, "tools/sweep.py"), "--host", HOST, *args,
                                    "--out", out], capture_output=True, text=True, timeout=60)
                self.assertNotEqual(r.returncode, 0, args)
                self.assertEqual(len(r.stderr.strip().splitlines()), 1, r.stderr)  # one line, no traceback
                self.assertIn(msg, r.stderr)
                self.assertFalse(os.path.exists(out), args)  # nothing ran, nothing written


if __name__ == "__main__":
    unittest.main()
