"""tools/tick_tail.py on real runs: two runs of configs/graphs/stand.xml (the QP standing) with
--log-tick-times,
the table per component, the per-tick minimum over runs never above a run, and one-line errors
for a missing file and for runs of different graphs.

Run by CTest (tests/CMakeLists.txt); WBC_TEST_HOST names the wbc_host under test.
"""
import os
import subprocess
import sys
import tempfile
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
HOST = os.environ.get("WBC_TEST_HOST", os.path.join(ROOT, "build/bin/wbc_host"))
TOOL = os.path.join(ROOT, "tools/tick_tail.py")


def host(*args):
    r = subprocess.run([HOST, *args, "--quiet"], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr


def tool(*args):
    return subprocess.run([sys.executable, TOOL, *args], capture_output=True, text=True, timeout=120)


class TickTail(unittest.TestCase):
    def test_runs_of_one_graph_give_a_table_and_bad_inputs_one_line(self):
        graph = os.path.join(ROOT, "configs/graphs/stand.xml")
        with tempfile.TemporaryDirectory(prefix="wbc_test_tick_tail_") as d:
            runs = [os.path.join(d, r) for r in ("a", "b")]
            for r in runs:
                host(graph, "--duration", "0.5", "--log", r, "--log-tick-times")
            out = tool(*runs)
            self.assertEqual(out.returncode, 0, out.stderr)
            rows = {line.split("|")[1].strip(): [c.strip() for c in line.split("|")[2:-1]]
                    for line in out.stdout.splitlines() if line.startswith("| ") and "---" not in line}
            self.assertEqual(sorted(rows), sorted(["component", "sim", "ref", "tasks", "qp", "torque", "controller tick"]))
            for name in ("sim", "tasks", "qp", "controller tick"):
                median, p99, mx, min_median, min_p99 = (float(rows[name][i]) for i in range(5))
                self.assertGreater(median, 0.0, name)
                self.assertLessEqual(median, p99, name)
                self.assertLessEqual(min_p99, p99, name)  # the minimum over runs is never above a run
                self.assertLessEqual(min_median, median, name)
            missing = tool(os.path.join(d, "nowhere"))
            self.assertEqual(missing.returncode, 2)
            self.assertIn("executor.tick_times.csv: not found", missing.stderr)
            self.assertEqual(len(missing.stderr.strip().splitlines()), 1)
            other = os.path.join(d, "stand")
            host(os.path.join(ROOT, "configs/graphs/pd_hold.xml"), "--duration", "0.5", "--log", other,
                 "--log-tick-times")
            mixed = tool(runs[0], other)
            self.assertEqual(mixed.returncode, 2)
            self.assertIn("not a run of the same graph", mixed.stderr)


if __name__ == "__main__":
    unittest.main()
