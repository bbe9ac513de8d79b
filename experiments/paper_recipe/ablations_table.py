#!/usr/bin/env python3
"""The paper-recipe ablation table (docs/ppo_check.md): one row per run of
experiments/paper_recipe/ablations.sh, from each run's progress.csv, its config.json and the sweep
report its `eval` step wrote (NAME/eval.json: greedy success from 500 spawns of each curriculum
stage and on the 51 logged starts, configs/sweeps/curriculum_stages.json).

    python3 experiments/paper_recipe/ablations_table.py [RUN_ROOT] [NAME ...]

RUN_ROOT defaults to runs/paper_recipe_ablations; NAME defaults to every folder in it with an
eval.json, `recipe` first. The "change" column is the difference of the run's effective config
(config.json) from the recipe run's, so it cannot drift from what ran; a committed run (in
experiments/paper_recipe/ablations/runs, without its config.json) is compared by its config file
NAME.json beside this script against recipe.json. A run's progress.csv may be gzipped
(progress.csv.gz), as the committed runs' are.
All numbers are training numbers: the stages' spawns and the logged starts are the scenes these
policies trained on.
"""
import csv
import gzip
import json
import sys
from pathlib import Path

CONFIGS = Path(__file__).resolve().parent / "ablations"  # NAME.json, as the runs were started


def flatten(value, path=""):
    """{"a": {"b": [x, y]}} -> {"a/b/0": x, "a/b/1": y}: one entry per leaf, as config keys."""
    if isinstance(value, list):
        value = {str(i): item for i, item in enumerate(value)}
    if not isinstance(value, dict):
        return {path: value}
    out = {}
    for key, item in value.items():
        out.update(flatten(item, f"{path}/{key}" if path else key))
    return out


def config(run):
    """The run's effective config.json, else (a committed run) the config file it started from."""
    effective = run / "config.json"
    return effective if effective.exists() else CONFIGS / f"{run.name}.json"


def change(run, recipe):
    if run == recipe:
        return "none (the recipe)"
    if not config(recipe).exists():
        return "? (no recipe run to compare with)"
    if (run / "config.json").exists() != (recipe / "config.json").exists():
        return "? (one of the two runs has no config.json)"
    mine = flatten(json.loads(config(run).read_text()))
    base = flatten(json.loads(config(recipe).read_text()))
    # A key that one of two config files leaves out has the default value.
    shown = lambda c, k: json.dumps(c[k]) if k in c else "(default)"
    diffs = [f"`{k}` {shown(base, k)} → {shown(mine, k)}"
             for k in sorted(set(mine) | set(base)) if mine.get(k) != base.get(k)]
    return "; ".join(diffs) or "none"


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


def main():
    root = Path(sys.argv[1]) if len(sys.argv) > 1 else Path("runs/paper_recipe_ablations")
    names = sys.argv[2:] or sorted((p.parent.name for p in root.glob("*/eval.json")),
                                   key=lambda n: (n != "recipe", n))
    header = None
    for name in names:
        run = root / name
        settings = json.loads((run / "eval.json").read_text())["settings"]
        labels = [s["label"] for s in settings]
        if header is None:
            header = labels
            print("| run | change | steps | stage at the end (promotions: stage, M steps) "
                  "| training success (last 200 episodes) | " + " | ".join(labels) + " |")
            print("|---|---|---:|---|---:|" + "---:|" * len(labels))
        elif labels != header:
            sys.exit(f"{run}/eval.json: other settings than the first run's: {labels}")
        steps, stage, train_success, promotions = progress(run)
        cells = []
        for s in settings:
            ok, n = s["successes"], s["n"]
            # Spawned cases as a rate, the logged starts as a count.
            cells.append(f"{100.0 * ok / n:.1f} %" if "spawn_stage" in s else f"{ok}/{n}")
        print(f"| {name} | {change(run, root / 'recipe')} | {steps / 1e6:.1f} M "
              f"| {stage} ({', '.join(promotions) or '-'}) | {train_success:.2f} | "
              + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
