#!/usr/bin/env python3
"""Tables of docs/ made from saved measurements (scripts/results.sh runs them; plain python3).

    scripts/tables.py planners [FOLDER]     docs/results.md, "Every planner on every set, 1 s
                                            and 10 s": parkbench_eval --json files of one folder
                                            (default out/planner_table)
    scripts/tables.py rl_search BENCH_OUT   docs/rl_search.md: one run of bench_rl_search's Set
                                            benchmarks (--benchmark_out_format=json)

planners: file names say what each run was (scripts/results.sh planners writes them):
    [PART_]ROW[_sSEED | _seedSEED].bBUDGET.json
ROW is a key of PLANNER_ROWS (in this file); _sSEED (or _seedSEED) marks one seed of a randomised planner.
PART_ (small_, genset_, gena_, genb_) marks a run over part of the suite's sets, merged with the
others. tpcapcar_ marks a folder run on TPCAP with the TPCAP car (set "tpcap (TPCAP car)"). Runs
of one row, set and budget with several seeds give the mean and [min, max] over the seeds.
Times are over the successful cases; "-" where none succeeded.

rl_search: per set, rl_search (default policy, and the ParkBench-trained one) beside Hybrid A*,
and the policy tree's expansions against the same tree with a uniform prior.
"""
import argparse
import glob
import json
import os
import re
import statistics

PLANNER_ROWS = {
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
PLANNER_SETS = ["parkbench", "gen_rear_in", "gen_head_in", "gen_parallel", "gen_angled", "tpcap",
                "tpcap (TPCAP car)", "bundled"]
PLANNER_FILE = re.compile(r"^(?:(?:small|genset|gena|genb)_)?(?P<tpcap>tpcapcar_)?(?P<row>.+?)"
                          r"(?:_s(?:eed)?(?P<seed>\d+))?\.b(?P<budget>\d+)\.json$")
RL_SEARCH_SETS = ["parkbench", "gen_rear_in", "gen_head_in", "gen_parallel", "gen_angled",
                  "lot_rear_in_test", "lot_head_in_test", "lot_parallel_test", "lot_angled_test",
                  "tpcap", "bundled"]


def planner_stats(cases):
    ok = [c for c in cases if c["success"]]
    times = [1e3 * c["time_s"] for c in ok]
    return {"success": 100.0 * len(ok) / len(cases),
            "median": statistics.median(times) if ok else None,
            "mean": statistics.mean(times) if ok else None,
            "length": statistics.mean(c["distance_m"] for c in ok) if ok else None,
            "pivots": statistics.mean(c["pivots"] for c in ok) if ok else None}


def seeds_cell(values, digits):
    """The mean over the seeds, and [min, max] when there are several."""
    values = [v for v in values if v is not None]
    if not values:
        return "-"
    mean = f"{statistics.mean(values):.{digits}f}"
    if len(values) == 1:
        return mean
    return f"{mean} [{min(values):.{digits}f}, {max(values):.{digits}f}]"


def planners(folder):
    runs = {}  # (row, set, budget) -> {seed: stats}
    for path in sorted(glob.glob(os.path.join(folder, "*.json"))):
        m = PLANNER_FILE.match(os.path.basename(path))
        if not m or m["row"] not in PLANNER_ROWS:
            continue
        with open(path) as f:
            report = json.load(f)
        if m["tpcap"]:
            sets = {"tpcap (TPCAP car)": report["cases"]}
        else:
            sets = {s["name"]: s["cases"] for s in report["sets"]}
        for name, cases in sets.items():
            key = (m["row"], name, int(m["budget"]))
            runs.setdefault(key, {})[m["seed"] or "1"] = planner_stats(cases)
    print("| planner | set | budget | seeds | success (%) | median time (ms) | mean time (ms) "
          "| length (m) | direction changes |")
    print("|---|---|---:|---:|---:|---:|---:|---:|---:|")
    for set_name in PLANNER_SETS:
        for row in PLANNER_ROWS:
            for budget in (1, 10):
                seeds = runs.get((row, set_name, budget))
                if not seeds:
                    continue
                s = list(seeds.values())
                columns = [seeds_cell([x["success"] for x in s], 1),
                           seeds_cell([x["median"] for x in s], 2),
                           seeds_cell([x["mean"] for x in s], 2),
                           seeds_cell([x["length"] for x in s], 1),
                           seeds_cell([x["pivots"] for x in s], 2)]
                print(f"| {PLANNER_ROWS[row]} | {set_name} | {budget} s | "
                      f"{','.join(sorted(seeds))} | " + " | ".join(columns) + " |")


def rl_search(path):
    with open(path) as f:
        runs = json.load(f)["benchmarks"]
    rows = {}
    for r in runs:
        parts = r["name"].split("/")  # Set/<planner>/<set>/iterations:1
        if len(parts) < 3 or parts[0] != "Set" or r.get("error_occurred"):
            continue
        rows[(parts[1], parts[2])] = r
    print("| set | planner | success (%) | mean (ms) | p90 (ms) | max (ms) | length (m) | "
          "direction changes | expansions | handed to Hybrid A* (%) |")
    print("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|")
    planners = [("hybrid_astar", "Hybrid A*"),
                ("rl_search_generalist_default", "rl_search, default policy"),
                ("rl_search_ppo_cl_chunk_demo_default", "rl_search, ParkBench-trained policy")]
    for s in RL_SEARCH_SETS:
        for key, label in planners:
            r = rows.get((key, s))
            if r is None:
                continue
            print(f"| {s} | {label} | {r['success_pct']:.1f} | {r['mean_ms']:.2f} | "
                  f"{r['p90_ms']:.2f} | {r['max_ms']:.1f} | {r.get('length_m', 0):.1f} | "
                  f"{r.get('pivots', 0):.2f} | {r['expansions']:.1f} | "
                  f"{r['fallback_pct']:.0f} |")
    print()
    print("| set | tree: success (%) | tree: expansions | uniform prior: success (%) | "
          "uniform prior: expansions | ratio |")
    print("|---|---:|---:|---:|---:|---:|")
    for s in RL_SEARCH_SETS:
        tree = rows.get(("rl_search_generalist_tree", s))
        uniform = rows.get(("rl_search_generalist_uniform_tree", s))
        if tree is None or uniform is None:
            continue
        ratio = uniform["expansions"] / max(tree["expansions"], 1e-9)
        print(f"| {s} | {tree['success_pct']:.1f} | {tree['expansions']:.1f} | "
              f"{uniform['success_pct']:.1f} | {uniform['expansions']:.1f} | {ratio:.1f} |")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0],
                                     formatter_class=argparse.RawDescriptionHelpFormatter,
                                     epilog="\n".join(__doc__.splitlines()[1:]))
    kinds = parser.add_subparsers(dest="kind", required=True)
    kinds.add_parser("planners", help="the planner table of docs/results.md").add_argument(
        "folder", nargs="?", default="out/planner_table", help="parkbench_eval --json files")
    kinds.add_parser("rl_search", help="the tables of docs/rl_search.md").add_argument(
        "bench_out", help="bench_rl_search --benchmark_out=FILE --benchmark_out_format=json")
    args = parser.parse_args()
    if args.kind == "planners":
        planners(args.folder)
    else:
        rl_search(args.bench_out)


if __name__ == "__main__":
    main()
