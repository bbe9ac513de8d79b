#!/usr/bin/env python3
"""experiments/generalist/compare_validation.py on hand-made progress files whose differences are
known."""
import gzip
import lzma
import os
import re
import subprocess
import sys
import tempfile
import unittest

SCRIPT = os.path.join(os.path.dirname(__file__), "..", "..", "experiments", "generalist",
                      "compare_validation.py")


def write_progress(path, steps_per_update, validations, updates):
    """A progress.csv with one row per update; validations maps update -> val_success."""
    opener = {".gz": gzip.open, ".xz": lzma.open}.get(path[-3:], open)
    with opener(path, "wt") as f:
        f.write("update,env_steps,success_rate,val_update,val_success\n")
        last_val = ""
        for u in range(1, updates + 1):
            if u in validations:
                last_val = u
            val = f"{validations[last_val]:.4f}" if last_val else ""
            f.write(f"{u},{u * steps_per_update},0.5,{last_val},{val}\n")


def run(*args):
    out = subprocess.run([sys.executable, SCRIPT, *args], check=True, capture_output=True,
                         text=True).stdout
    summary = re.search(r": ([+-][0-9.]+) \+- ([0-9.na]+) over ([0-9]+) evaluations", out)
    return out, float(summary.group(1)), int(summary.group(3))


class CompareValidation(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.TemporaryDirectory()
        # Run A: 4000 steps an update, validated every 200 updates (every 0.8 M steps).
        self.a = os.path.join(self.dir.name, "a.csv.gz")
        write_progress(self.a, 4000, {u: 0.6 for u in range(200, 2001, 200)}, 2000)
        # Run B: 1000 steps an update, validated every 200 updates (every 0.2 M steps); its
        # success is 0.2 at the steps where A validates and 0.9 everywhere else.
        self.b = os.path.join(self.dir.name, "b.csv")
        b_vals = {u: (0.2 if (u * 1000) % 800000 == 0 else 0.9) for u in range(200, 8001, 200)}
        write_progress(self.b, 1000, b_vals, 8000)

    def tearDown(self):
        self.dir.cleanup()

    def test_equal_updates_pairs_the_same_update(self):
        # B's updates 200..2000: 0.2 where update*1000 is a multiple of 0.8 M (800, 1600), else 0.9.
        _, diff, n = run(f"{self.a}=a", f"{self.b}=b")
        self.assertEqual(n, 10)
        self.assertAlmostEqual(diff, (2 * 0.2 + 8 * 0.9) / 10 - 0.6, places=3)

    def test_equal_steps_pairs_the_nearest_steps(self):
        # A validates at 0.8 M, 1.6 M, ... 8 M steps; B has an evaluation at each (0.2 there).
        out, diff, n = run(f"{self.a}=a", f"{self.b}=b", "--by", "steps")
        self.assertEqual(n, 10)
        self.assertAlmostEqual(diff, 0.2 - 0.6, places=3)
        self.assertIn("equal env steps", out)

    def test_equal_steps_leaves_out_what_the_other_run_did_not_reach(self):
        short = os.path.join(self.dir.name, "short.csv")
        write_progress(short, 1000, {u: 0.2 for u in range(200, 3201, 200)}, 3200)  # to 3.2 M
        _, _, n = run(f"{self.a}=a", f"{short}=short", "--by", "steps")
        self.assertEqual(n, 4)  # A's 0.8, 1.6, 2.4 and 3.2 M steps

    def test_xz_reads_as_gzip_does(self):
        a_xz = os.path.join(self.dir.name, "a.csv.xz")
        write_progress(a_xz, 4000, {u: 0.6 for u in range(200, 2001, 200)}, 2000)
        self.assertEqual(run(f"{self.a}=a", f"{self.b}=b")[0], run(f"{a_xz}=a", f"{self.b}=b")[0])

    def test_no_common_evaluation_is_an_error(self):
        late = os.path.join(self.dir.name, "late.csv")
        write_progress(late, 4000, {5000: 0.5}, 5000)
        result = subprocess.run([sys.executable, SCRIPT, self.a, late], capture_output=True,
                                text=True)
        self.assertNotEqual(result.returncode, 0)
        self.assertIn("no update has a validation in every run", result.stderr)


if __name__ == "__main__":
    unittest.main()
