#!/usr/bin/env python3
"""scripts/rl_search_table.py on a hand-made bench_rl_search output whose rows are known."""
import json
import os
import subprocess
import sys
import tempfile
import unittest

SCRIPT = os.path.join(os.path.dirname(__file__), "..", "..", "scripts", "rl_search_table.py")


def bench(name, **counters):
    row = {"name": f"Set/{name}/iterations:1", "success_pct": 100.0, "mean_ms": 1.0,
           "p90_ms": 2.0, "max_ms": 3.0, "expansions": 10.0, "fallback_pct": 0.0,
           "length_m": 12.0, "pivots": 1.5}
    row.update(counters)
    return row


class RlSearchTable(unittest.TestCase):
    def table(self, rows):
        with tempfile.TemporaryDirectory() as tmp:
            path = os.path.join(tmp, "sets.json")
            with open(path, "w") as f:
                json.dump({"benchmarks": rows}, f)
            return subprocess.run([sys.executable, SCRIPT, path], check=True, capture_output=True,
                                  text=True).stdout.splitlines()

    def test_rows_in_set_order_with_their_numbers(self):
        lines = self.table([
            bench("rl_search_generalist_default/parkbench", mean_ms=4.25, fallback_pct=40.0),
            bench("hybrid_astar/parkbench", mean_ms=8.5, expansions=300.0),
            bench("hybrid_astar/gen_rear_in"),
            bench("rl_search_generalist_tree/parkbench", expansions=50.0),
            bench("rl_search_generalist_uniform_tree/parkbench", expansions=1000.0,
                  success_pct=20.0),
        ])
        planner_rows = [l for l in lines if l.startswith("| parkbench |") or
                        l.startswith("| gen_rear_in |")]
        self.assertEqual(planner_rows[0],
                         "| parkbench | Hybrid A* | 100.0 | 8.50 | 2.00 | 3.0 | 12.0 | 1.50 | "
                         "300.0 | 0 |")
        self.assertEqual(planner_rows[1],
                         "| parkbench | rl_search, default policy | 100.0 | 4.25 | 2.00 | 3.0 | "
                         "12.0 | 1.50 | 10.0 | 40 |")
        self.assertTrue(planner_rows[2].startswith("| gen_rear_in | Hybrid A* |"))
        self.assertIn("| parkbench | 100.0 | 50.0 | 20.0 | 1000.0 | 20.0 |", lines)

    def test_skipped_sets_are_left_out(self):
        lines = self.table([bench("hybrid_astar/tpcap", error_occurred=True),
                            bench("hybrid_astar/bundled")])
        self.assertFalse(any(l.startswith("| tpcap |") for l in lines))
        self.assertTrue(any(l.startswith("| bundled |") for l in lines))


if __name__ == "__main__":
    unittest.main()
