#!/usr/bin/env python3
"""The tables of docs/rl_search.md from one run of bench_rl_search's Set benchmarks.

    build/bin/bench_rl_search --benchmark_filter=Set --benchmark_out=sets.json \\
        --benchmark_out_format=json
    scripts/rl_search_table.py sets.json

Prints, per set, rl_search (default policy, and the ParkBench-trained one) beside Hybrid A*, and
the policy tree's expansions against the same tree with a uniform prior. Plain python3.
"""
import json
import sys

SETS = ["parkbench", "gen_rear_in", "gen_head_in", "gen_parallel", "gen_angled", "tpcap",
        "bundled"]


def main(path):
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
    for s in SETS:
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
    for s in SETS:
        tree = rows.get(("rl_search_generalist_tree", s))
        uniform = rows.get(("rl_search_generalist_uniform_tree", s))
        if tree is None or uniform is None:
            continue
        ratio = uniform["expansions"] / max(tree["expansions"], 1e-9)
        print(f"| {s} | {tree['success_pct']:.1f} | {tree['expansions']:.1f} | "
              f"{uniform['success_pct']:.1f} | {uniform['expansions']:.1f} | {ratio:.1f} |")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: rl_search_table.py BENCH_OUT.json")
    main(sys.argv[1])
