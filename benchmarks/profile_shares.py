#!/usr/bin/env python3
"""Where a training run's CPU time goes: folds `perf script` call stacks, sorts every sample into
a stage of the training loop (collection: env step, observation, collision, inference; GAE;
update: forward, backward, Adam, cloning term; validation; logging), prints the shares as a
Markdown table and draws the folded stacks as a flame graph SVG (no external tool needed).

    perf record -F 150 --call-graph dwarf,4096 -o perf.data -- build/bin/parkbench_train ...
    perf script -i perf.data | benchmarks/profile_shares.py --svg flame.svg --folded out.folded

Only samples inside Trainer::train_with's loop and its worker threads count (scene generation,
demonstrations and cloning before it are left out): a sample counts when its stack holds a
frame of the loop (see STAGES), so the shares add up to 100 % of the loop's CPU time.
"""
import argparse
import collections
import html
import re
import sys

# (stage, frame substrings): the first stage any of whose substrings occurs in a stack wins, so
# the more specific stages come first. Stages are "phase/part".
STAGES = [
    ("validation", ["Trainer::run_validation"]),
    ("logging and checkpoints", ["on_checkpoint", "on_update", "on_train_end", "ProgressCsv",
                                 "save_checkpoint", "export_policy"]),
    ("update/cloning term (forward + backward)", ["Ppo::add_bc_gradient"]),
    ("update/Adam step", ["Adam::step"]),
    ("update/gradient clipping", ["clip_grad_norm"]),
    ("update/backward", ["BasicPolicyNetwork<float>::backward"]),
    ("update/forward", ["Ppo::run_shards"]),
    ("update/loss", ["ppo_loss"]),
    ("update/minibatch gather", ["RolloutBuffer::gather", "shuffled_indices"]),
    ("update/other", ["Ppo::update"]),
    ("collection/GAE", ["compute_returns_and_advantages"]),
    ("collection/collision check", ["CollisionChecker", "collides"]),
    ("collection/observation", ["ParkingEnv::observe", "World::sector_points",
                                "World::nearest_points", "sector_keys"]),
    ("collection/env step (dynamics, reward)", ["ParkingEnv", "ActionChunking", "VectorEnv::step",
                                                "bicycle_step"]),
    ("collection/inference (batched forward)", ["BasicPolicyNetwork<float>::forward",
                                                "forward_like_one_process"]),
    ("collection/action sampling", ["sample_actions"]),
    ("collection/other", ["Trainer::collect_rollout", "bootstrap_truncations", "VectorEnv"]),
    ("curriculum", ["AutoCurriculum", "Curriculum"]),
    ("loop/other", ["Trainer::train_with", "ThreadPool"]),
]


def parse_stacks(lines):
    """Yields (thread, [frames root..leaf]) per sample of `perf script` output."""
    header = None
    frames = []
    for line in lines:
        line = line.rstrip("\n")
        if not line.strip():
            if header is not None:
                yield header, list(reversed(frames))
            header, frames = None, []
            continue
        if header is None:
            header = line.split()[0]
            continue
        parts = line.strip().split(None, 1)
        if len(parts) < 2:
            continue
        symbol = re.sub(r"\+0x[0-9a-f]+$", "", parts[1].rsplit(" (", 1)[0])
        frames.append(symbol)
    if header is not None:
        yield header, list(reversed(frames))


def simplify(frame):
    """Short frame names for the flame graph: no argument lists or template arguments."""
    out, depth = [], 0
    for ch in frame:
        if ch in "(<":
            depth += 1
        elif ch in ")>":
            depth = max(0, depth - 1)
        elif depth == 0:
            out.append(ch)
    return "".join(out) or frame


def stage_of(frames):
    text = "\n".join(frames)
    for stage, needles in STAGES:
        if any(n in text for n in needles):
            return stage
    return None


def flame_svg(folded, width=1200, row=16, title="flame graph"):
    root = {"n": 0, "c": {}}
    for stack, count in folded.items():
        node = root
        node["n"] += count
        for f in stack.split(";"):
            node = node["c"].setdefault(f, {"n": 0, "c": {}})
            node["n"] += count
    total = max(root["n"], 1)
    rects = []
    max_depth = [0]

    def walk(node, x, depth):
        max_depth[0] = max(max_depth[0], depth)
        for name, child in sorted(node["c"].items()):
            w = child["n"] / total * width
            if w >= 0.3:
                rects.append((x, depth, w, name, child["n"]))
                walk(child, x, depth + 1)
            x += w

    walk(root, 0.0, 0)
    height = (max_depth[0] + 2) * row + 30
    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" '
           f'font-family="monospace" font-size="11">',
           f'<text x="4" y="14">{html.escape(title)} ({total} samples; hover for names)</text>']
    for x, depth, w, name, n in rects:
        y = height - (depth + 1) * row - 4
        hue = (sum(map(ord, name.split("::")[-1])) % 40) + 10  # stable across runs
        label = html.escape(name)
        out.append(f'<g><title>{label} ({n} samples, {100.0 * n / total:.1f} %)</title>'
                   f'<rect x="{x:.1f}" y="{y}" width="{max(w - 0.4, 0.1):.1f}" '
                   f'height="{row - 1}" fill="hsl({hue},85%,62%)"/>')
        chars = int(w / 6.6)
        if chars >= 3:
            text = label if len(name) <= chars else html.escape(name[: chars - 2]) + ".."
            out.append(f'<text x="{x + 2:.1f}" y="{y + row - 4}">{text}</text>')
        out.append("</g>")
    out.append("</svg>")
    return "\n".join(out)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--svg", help="write the flame graph of the loop's stacks here")
    ap.add_argument("--folded", help="write the folded stacks here (stage;frames count)")
    ap.add_argument("--title", default="training loop, CPU samples")
    args = ap.parse_args()
    shares = collections.Counter()
    folded = collections.Counter()
    for _, frames in parse_stacks(sys.stdin):
        stage = stage_of(frames)
        if stage is None:
            continue
        shares[stage] += 1
        short = [simplify(f) for f in frames if f != "[unknown]"]
        folded[";".join([stage.split("/")[0], stage] + short[-14:])] += 1
    total = sum(shares.values())
    if total == 0:
        sys.exit("no samples inside the training loop")
    phases = collections.Counter()
    for stage, n in shares.items():
        phases[stage.split("/")[0]] += n
    print(f"| stage | share of the loop's CPU samples ({total}) |")
    print("|---|---:|")
    for phase, pn in phases.most_common():
        print(f"| **{phase}** | **{100.0 * pn / total:.1f} %** |")
        for stage, n in shares.most_common():
            if stage.split("/")[0] == phase and "/" in stage:
                print(f"| {stage.split('/', 1)[1]} | {100.0 * n / total:.1f} % |")
    if args.folded:
        with open(args.folded, "w") as f:
            for stack, n in sorted(folded.items()):
                f.write(f"{stack} {n}\n")
    if args.svg:
        with open(args.svg, "w") as f:
            f.write(flame_svg(folded, title=args.title))


if __name__ == "__main__":
    main()
