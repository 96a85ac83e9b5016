"""tools/sweep.py's command line: lists of numbers that start with a minus (step-down depths,
negative tilts) are taken after a space as after '=' (argparse alone refused them).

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


if __name__ == "__main__":
    unittest.main()
