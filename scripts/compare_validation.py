#!/usr/bin/env python3
"""Validation success of two or more parkbench_train runs side by side, at equal updates.

Reads each run's progress.csv (or progress.csv.gz) and takes the rows where validation ran
(val_update == update). Prints the mean validation success of each run per window of WINDOW
updates, over the updates where every run has a validation, so the runs are compared on the same
evaluations.

    python3 scripts/compare_validation.py RUN_A/progress.csv[.gz][=LABEL] RUN_B/... [--window N]
        [--from UPDATE]

Below the table: for each later run, the mean difference from the first run over the common
evaluations (same update), with its standard error. --from drops the updates before UPDATE
(e.g. where a resumed run began to differ).
"""
import argparse
import csv
import gzip
import statistics


def validations(path):
    opener = gzip.open if path.endswith(".gz") else open
    out = {}
    with opener(path, "rt") as f:
        for row in csv.DictReader(f):
            update = row.get("val_update")
            if update and row["update"] == update:
                out[int(update)] = (float(row["val_success"]), int(row["env_steps"]))
    return out


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("runs", nargs="+", help="progress.csv[.gz][=LABEL]")
    parser.add_argument("--window", type=int, default=2500, help="updates per row (default 2500)")
    parser.add_argument("--from", dest="first", type=int, default=1,
                        help="compare the updates from this one on (default 1)")
    args = parser.parse_args()
    labels, runs = [], []
    for spec in args.runs:
        path, _, label = spec.partition("=")
        labels.append(label or path)
        runs.append(validations(path))
    common = sorted(u for u in set.intersection(*(set(r) for r in runs)) if u >= args.first)
    if not common:
        raise SystemExit("no update has a validation in every run")
    print("| updates | M steps (first run) | evaluations | " + " | ".join(labels) + " |")
    print("|---|---:|---:|" + "---:|" * len(labels))
    last = common[-1]
    for lo in range(0, last, args.window):
        window = [u for u in common if lo < u <= lo + args.window]
        if not window:
            continue
        means = [statistics.mean(r[u][0] for u in window) for r in runs]
        steps = runs[0][window[-1]][1] / 1e6
        print(f"| {max(lo + 1, args.first)}-{window[-1]} | {steps:.1f} | {len(window)} | "
              + " | ".join(f"{m:.3f}" for m in means) + " |")
    print()
    for label, run in zip(labels[1:], runs[1:]):
        diffs = [run[u][0] - runs[0][u][0] for u in common]
        se = statistics.stdev(diffs) / len(diffs) ** 0.5 if len(diffs) > 1 else float("nan")
        print(f"{label} - {labels[0]}: {statistics.mean(diffs):+.3f} +- {se:.3f} "
              f"over {len(diffs)} evaluations (updates {common[0]}-{common[-1]})")


if __name__ == "__main__":
    main()
