#!/usr/bin/env python3
"""The planner table of docs/results.md ("Every planner on every set, 1 s and 10 s") from the
parkbench_eval --json files of one folder (default out/planner_table).

File names say what each run was (docs/results.md lists the commands):
    [PART_]ROW[_sSEED | _seedSEED].bBUDGET.json
ROW is a key of ROWS below; _sSEED (or _seedSEED) marks one seed of a randomised planner.
PART_ (small_, genset_, gena_, genb_) marks a run over part of the suite's sets, merged with the
others. tpcapcar_ marks a folder run on TPCAP with the TPCAP car (set "tpcap (TPCAP car)"). Runs
of one row, set and budget with several seeds give the mean and [min, max] over the seeds.
Times are over the successful cases; "-" where none succeeded.

    python3 scripts/planner_table.py [FOLDER]
"""
import glob
import json
import os
import re
import statistics
import sys

ROWS = {
    "hybrid_default": "Hybrid A* (default)",
    "hybrid_paper": "Hybrid A* (paper)",
    "hybrid_paper_new": "Hybrid A* (paper_new)",
    "primitive_astar": "primitive A*",
    "ompl_rrtconnect": "OMPL RRT-Connect",
    "ompl_rrtstar": "OMPL RRT*",
    "ompl_bitstar": "OMPL BIT* (no pruning)",
    "gen_rl_greedy": "generalist policy (never saw ParkBench), greedy",
    "gen_rl_shielded_shot": "generalist policy, shielded_shot",
    "gen_rl_retry": "generalist policy, retry",
    "rl_greedy": "ParkBench-trained policy, greedy",
    "rl_shielded_shot": "ParkBench-trained policy, shielded_shot",
    "rl_retry": "ParkBench-trained policy, retry",
}
SETS = ["parkbench", "gen_rear_in", "gen_head_in", "gen_parallel", "gen_angled", "tpcap",
        "tpcap (TPCAP car)", "bundled"]
NAME = re.compile(r"^(?:(?:small|genset|gena|genb)_)?(?P<tpcap>tpcapcar_)?(?P<row>.+?)"
                  r"(?:_s(?:eed)?(?P<seed>\d+))?\.b(?P<budget>\d+)\.json$")


def stats(cases):
    ok = [c for c in cases if c["success"]]
    times = [1e3 * c["time_s"] for c in ok]
    return {"success": 100.0 * len(ok) / len(cases),
            "median": statistics.median(times) if ok else None,
            "mean": statistics.mean(times) if ok else None,
            "length": statistics.mean(c["distance_m"] for c in ok) if ok else None,
            "pivots": statistics.mean(c["pivots"] for c in ok) if ok else None}


def cell(values, digits):
    values = [v for v in values if v is not None]
    if not values:
        return "-"
    mean = f"{statistics.mean(values):.{digits}f}"
    if len(values) == 1:
        return mean
    return f"{mean} [{min(values):.{digits}f}, {max(values):.{digits}f}]"


def main():
    folder = sys.argv[1] if len(sys.argv) > 1 else "out/planner_table"
    runs = {}  # (row, set, budget) -> {seed: stats}
    for path in sorted(glob.glob(os.path.join(folder, "*.json"))):
        m = NAME.match(os.path.basename(path))
        if not m or m["row"] not in ROWS:
            continue
        report = json.load(open(path))
        if m["tpcap"]:
            sets = {"tpcap (TPCAP car)": report["cases"]}
        else:
            sets = {s["name"]: s["cases"] for s in report["sets"]}
        for name, cases in sets.items():
            key = (m["row"], name, int(m["budget"]))
            runs.setdefault(key, {})[m["seed"] or "1"] = stats(cases)
    print("| planner | set | budget | seeds | success (%) | median time (ms) | mean time (ms) "
          "| length (m) | direction changes |")
    print("|---|---|---:|---:|---:|---:|---:|---:|---:|")
    for set_name in SETS:
        for row in ROWS:
            for budget in (1, 10):
                seeds = runs.get((row, set_name, budget))
                if not seeds:
                    continue
                s = list(seeds.values())
                columns = [cell([x["success"] for x in s], 1), cell([x["median"] for x in s], 2),
                           cell([x["mean"] for x in s], 2), cell([x["length"] for x in s], 1),
                           cell([x["pivots"] for x in s], 2)]
                print(f"| {ROWS[row]} | {set_name} | {budget} s | {','.join(sorted(seeds))} | "
                      + " | ".join(columns) + " |")


if __name__ == "__main__":
    main()
