#!/usr/bin/env python3
"""scripts/tables.py on hand-made measurements whose rows are known: bench_rl_search output
(rl_search) and parkbench_eval reports named as scripts/results.sh planners names them (planners)."""
import json
import os
import subprocess
import sys
import tempfile
import unittest

SCRIPT = os.path.join(os.path.dirname(__file__), "..", "..", "scripts", "tables.py")


def tables(*args):
    return subprocess.run([sys.executable, SCRIPT, *args], check=True, capture_output=True,
                          text=True).stdout.splitlines()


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
            return tables("rl_search", path)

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


def case(success, time_s=0.0, distance_m=0.0, pivots=0):
    return {"success": success, "time_s": time_s, "distance_m": distance_m, "pivots": pivots}


class PlannerTable(unittest.TestCase):
    def table(self, files):
        """files: file name -> parkbench_eval report; returns the table's rows, header left out."""
        with tempfile.TemporaryDirectory() as tmp:
            for name, report in files.items():
                with open(os.path.join(tmp, name), "w") as f:
                    json.dump(report, f)
            return tables("planners", tmp)[2:]

    def test_one_seed_gives_its_numbers_over_the_successes(self):
        rows = self.table({"hybrid_default.b1.json": {"sets": [{"name": "parkbench", "cases": [
            case(True, 0.010, 10.0, 1), case(True, 0.060, 14.0, 3), case(False, 9.0, 99.0, 9),
            case(True, 0.020, 12.0, 2)]}]}})
        self.assertEqual(rows, ["| Hybrid A* (default) | parkbench | 1 s | 1 | 75.0 | 20.00 | "
                                "30.00 | 12.0 | 2.00 |"])

    def test_seeds_give_mean_min_and_max_and_no_success_gives_a_dash(self):
        rows = self.table({
            "ompl_rrtconnect_s1.b10.json": {"sets": [{"name": "bundled", "cases": [
                case(True, 0.004, 8.0, 1), case(True, 0.006, 10.0, 1)]}]},
            "ompl_rrtconnect_seed2.b10.json": {"sets": [{"name": "bundled", "cases": [
                case(False), case(False)]}]}})
        self.assertEqual(rows, ["| OMPL RRT-Connect | bundled | 10 s | 1,2 | 50.0 [0.0, 100.0] | "
                                "5.00 | 5.00 | 9.0 | 1.00 |"])

    def test_parts_and_the_tpcap_car_merge_into_their_sets_in_set_order(self):
        rows = self.table({
            "tpcapcar_primitive_astar.b1.json": {"cases": [case(True, 0.1, 20.0, 4)]},
            "genset_ompl_rrtstar_s3.b10.json": {"sets": [{"name": "gen_rear_in", "cases": [
                case(False)]}]},
            "small_ompl_rrtstar_s3.b10.json": {"sets": [{"name": "parkbench", "cases": [
                case(True, 1.0, 11.0, 2)]}]},
            "no_such_row.b1.json": {"sets": [{"name": "parkbench", "cases": [case(True)]}]},
            "notes.json": {}})
        self.assertEqual([r.split(" | ")[:4] for r in rows], [
            ["| OMPL RRT*", "parkbench", "10 s", "3"],
            ["| OMPL RRT*", "gen_rear_in", "10 s", "3"],
            ["| primitive A*", "tpcap (TPCAP car)", "1 s", "1"]])
        self.assertTrue(rows[1].endswith("| 0.0 | - | - | - | - |"))


if __name__ == "__main__":
    unittest.main()
