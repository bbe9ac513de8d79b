#!/usr/bin/env python3
"""The ablation table of issue 14 item 5 (docs/ppo_check.md): one row per run of
scripts/paper_recipe_ablations.sh, from each run's progress.csv and the JSON files its `eval`
step wrote (greedy success from 500 spawns of each curriculum stage, and on the 51 logged starts).

    python3 scripts/paper_recipe_table.py [RUN_ROOT] [NAME ...]

RUN_ROOT defaults to runs/paper_recipe_ablations; NAME defaults to every folder in it with an
eval/ folder, sorted. A run's progress.csv may be gzipped (progress.csv.gz), as the committed
runs in models/paper_recipe/ablations/runs are. All numbers are training numbers: the stages'
spawns and the logged starts are the scenes these policies trained on.
"""
import csv
import gzip
import json
import sys
from pathlib import Path

CHANGES = {
    "recipe": "none (the paper's recipe: 64 nearest points in 12 m, paper reward, gamma 1)",
    "recipe_at_13.6m": "none: the recipe's checkpoint at the budget network_2x reached",
    "sectors": "observation: nearest point in each of 64 sectors",
    "range_20m": "observation: 64 nearest points within 20 m",
    "charge_remaining_time": "reward: charge_remaining_time on",
    "gamma_0.99": "PPO: gamma 0.99",
    "network_2x": "network: every width doubled",
    "promote_at_0.6": "curriculum: promote at a success rate of 0.6",
}


def progress(run):
    plain = run / "progress.csv"
    with (open(plain) if plain.exists() else gzip.open(run / "progress.csv.gz", "rt")) as f:
        rows = list(csv.DictReader(f))
    promotions = [
        f"{int(r['stage']) - 1}>{r['stage']} {int(r['env_steps']) / 1e6:.1f}"
        for r in rows
        if r["promoted"] == "1"
    ]
    last = rows[-1]
    return int(last["env_steps"]), int(last["stage"]), float(last["success_rate"]), promotions


def success(path):
    with open(path) as f:
        s = json.load(f)
    return s["successes"], s["n"]


def main():
    root = Path(sys.argv[1]) if len(sys.argv) > 1 else Path("runs/paper_recipe_ablations")
    names = sys.argv[2:] or sorted(p.parent.name for p in root.glob("*/eval"))
    stages = range(1, 8)
    print("| run | change | steps | stage at the end (promotions: stage, M steps) "
          "| training success (last 200 episodes) | "
          + " | ".join(f"stage {k} spawns" for k in stages) + " | 51 logged starts |")
    print("|---|---|---:|---|---:|" + "---:|" * len(stages) + "---:|")
    for name in names:
        run = root / name
        steps, stage, train_success, promotions = progress(run)
        cells = []
        for k in stages:
            ok, n = success(run / "eval" / f"stage{k}.json")
            cells.append(f"{100.0 * ok / n:.1f} %")
        ok, n = success(run / "eval" / "logged.json")
        print(f"| {name} | {CHANGES.get(name, '?')} | {steps / 1e6:.1f} M "
              f"| {stage} ({', '.join(promotions) or '-'}) | {train_success:.2f} | "
              + " | ".join(cells) + f" | {ok}/{n} |")


if __name__ == "__main__":
    main()
