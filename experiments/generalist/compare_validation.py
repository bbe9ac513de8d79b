#!/usr/bin/env python3
"""Validation success of two or more parkbench_train runs side by side, at equal updates or steps.

Reads each run's progress.csv (or progress.csv.gz, progress.csv.xz) and takes the rows where validation ran
(val_update == update). Prints the mean validation success of each run per window of WINDOW
updates, over the updates where every run has a validation, so the runs are compared on the same
evaluations.

    python3 experiments/generalist/compare_validation.py RUN_A/progress.csv[.gz][=LABEL] RUN_B/... [--window N]
        [--from UPDATE] [--by steps]

Below the table: for each later run, the mean difference from the first run over the common
evaluations (same update), with its standard error. --from drops the updates before UPDATE
(e.g. where a resumed run began to differ).

--by steps pairs evaluations at equal primitive env steps instead, for runs whose updates hold
different numbers of steps (chunk horizons differ): each evaluation of the first run is paired
with every other run's evaluation nearest in steps, if one lies within half the first run's
spacing between evaluations. WINDOW is then in millions of steps (default 10).
"""
import argparse
import bisect
import csv
import gzip
import lzma
import statistics


def validations(path):
    opener = {".gz": gzip.open, ".xz": lzma.open}.get(path[-3:], open)
    out = {}
    with opener(path, "rt") as f:
        for row in csv.DictReader(f):
            update = row.get("val_update")
            if update and row["update"] == update:
                out[int(update)] = (float(row["val_success"]), int(row["env_steps"]))
    return out


def paired_by_steps(runs):
    """Re-keys every run by the first run's updates: each other run keeps, for each of the first
    run's evaluations, its own evaluation nearest in env steps (within half a spacing)."""
    first = runs[0]
    updates = sorted(first)
    steps = [first[u][1] for u in updates]
    spacing = statistics.median(b - a for a, b in zip(steps, steps[1:])) if len(steps) > 1 else 0
    out = [first]
    for run in runs[1:]:
        theirs = sorted(run.values(), key=lambda v: v[1])
        their_steps = [v[1] for v in theirs]
        keyed = {}
        for u, s in zip(updates, steps):
            i = bisect.bisect_left(their_steps, s)  # the nearest is theirs[i - 1] or theirs[i]
            nearest = min(theirs[max(i - 1, 0):i + 1], key=lambda v: abs(v[1] - s), default=None)
            if nearest and abs(nearest[1] - s) <= spacing / 2:
                keyed[u] = nearest
        out.append(keyed)
    return out


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("runs", nargs="+", help="progress.csv[.gz|.xz][=LABEL]")
    parser.add_argument("--window", type=float, default=None,
                        help="updates per row (default 2500), or M steps with --by steps (10)")
    parser.add_argument("--by", choices=("updates", "steps"), default="updates",
                        help="pair evaluations at equal updates (default) or equal env steps")
    parser.add_argument("--from", dest="first", type=int, default=1,
                        help="compare the updates from this one on (default 1)")
    args = parser.parse_args()
    labels, runs = [], []
    for spec in args.runs:
        path, _, label = spec.partition("=")
        labels.append(label or path)
        runs.append(validations(path))
    if args.by == "steps":
        runs = paired_by_steps(runs)
        window = (args.window or 10) * 1e6
    else:
        window = args.window or 2500
    common = sorted(u for u in set.intersection(*(set(r) for r in runs)) if u >= args.first)
    if not common:
        raise SystemExit("no update has a validation in every run")
    print("| updates (first run) | M steps (first run) | evaluations | " + " | ".join(labels) + " |")
    print("|---|---:|---:|" + "---:|" * len(labels))
    # The window's key: updates, or the first run's steps.
    key = (lambda u: runs[0][u][1]) if args.by == "steps" else (lambda u: u)
    lo = 0
    while lo < key(common[-1]):
        rows = [u for u in common if lo < key(u) <= lo + window]
        lo += window
        if not rows:
            continue
        means = [statistics.mean(r[u][0] for u in rows) for r in runs]
        steps = runs[0][rows[-1]][1] / 1e6
        print(f"| {rows[0]}-{rows[-1]} | {steps:.1f} | {len(rows)} | "
              + " | ".join(f"{m:.3f}" for m in means) + " |")
    print()
    unit = "equal env steps" if args.by == "steps" else "equal updates"
    for label, run in zip(labels[1:], runs[1:]):
        diffs = [run[u][0] - runs[0][u][0] for u in common]
        se = statistics.stdev(diffs) / len(diffs) ** 0.5 if len(diffs) > 1 else float("nan")
        print(f"{label} - {labels[0]}: {statistics.mean(diffs):+.3f} +- {se:.3f} "
              f"over {len(diffs)} evaluations at {unit} (first run's updates "
              f"{common[0]}-{common[-1]})")


if __name__ == "__main__":
    main()
