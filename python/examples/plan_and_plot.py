#!/usr/bin/env python3
"""Plans a parking manoeuvre with Hybrid A* and with the shipped RL policy, and draws both.

Loads a bundled scene, runs two planners of the registry through parkbench.plan (each result
judged by the evaluator's own collision and goal check), prints the metrics and writes one
SVG per planner (obstacles red, start magenta, target cyan, path blue: solid forward, dashed
reverse, grey footprints every 2 m).

    PYTHONPATH=build/python python3 python/examples/plan_and_plot.py --out plan.svg
"""
import argparse
from pathlib import Path

import parkbench as pb

ROOT = Path(__file__).resolve().parents[2]


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    # The first ParkBench scene when the data is there (the shipped policy was trained on
    # ParkBench), else a bundled scene.
    parkbench_dir = ROOT.parent / "shared" / "parkbench" / "rear_in"
    default = (sorted(parkbench_dir.glob("*.json")) or [ROOT / "scenarios" / "perpendicular_slot.json"])[0]
    parser.add_argument("--scene", default=str(default))
    parser.add_argument("--out", default="plan.svg",
                        help="SVG file; the RL planner's goes next to it as *_rl.svg")
    args = parser.parse_args()

    scene = pb.load_scenes(args.scene)[0]
    out = Path(args.out)
    for planner, preset, file in [("hybrid_astar", None, out),
                                  ("rl", "shielded_shot", out.with_name(out.stem + "_rl.svg"))]:
        plan = pb.plan(scene, planner, preset=preset, time_budget_s=10.0)
        verdict = "success" if plan.success else "failed"
        print(f"{planner:13s} {verdict:8s} status {plan.status:10s} {plan.time_s * 1e3:8.1f} ms  "
              f"{plan.distance_m:5.1f} m  {plan.pivots} pivots  {len(plan.path)} poses")
        title = f"{planner}{' (' + preset + ')' if preset else ''}: {scene.name}, {verdict}"
        file.write_text(pb.render_svg(scene, plan, title=title, footprints_every_m=2.0,
                                      draw_points=False))
        print(f"  wrote {file}")


if __name__ == "__main__":
    main()
