"""Planning through the registry, the evaluator's check, evaluate() == parkbench_eval --json."""
import json
import subprocess

import numpy as np
import pytest

import parkbench as pb

FAST_SCENES = ["angled_slot", "narrow_aisle", "perpendicular_slot", "tight_corner"]


def without_times(report):
    """The report without its times and without how the run was made (the CLI's provenance
    stamp: command line, date, machine), which differ between two runs by design."""
    report = {k: v for k, v in report.items()
              if "time" not in k and k not in ("provenance", "schema", "schema_version")}
    report["cases"] = [{k: v for k, v in c.items() if k != "time_s"} for c in report["cases"]]
    return report


def test_registry_lists_every_planner_and_its_presets():
    names = [name for name, _ in pb.planners()]
    assert {"hybrid_astar", "primitive_astar", "rl", "rl_search"} <= set(names)
    assert "paper_new" in pb.planner_presets("hybrid_astar")
    assert "headroom" in pb.planner_presets("hybrid_astar")
    assert {"greedy", "shielded", "shielded_shot", "retry"} <= set(pb.planner_presets("rl"))
    assert pb.planner_presets("primitive_astar") == []
    assert pb.planner_presets("rl_search") == ["default", "clearance"]


def test_hybrid_astar_plan_is_judged_by_the_evaluator(scenario_dir):
    scene = pb.load_scenes(scenario_dir / "perpendicular_slot.json")[0]
    plan = pb.plan(scene, "hybrid_astar", preset="default")
    assert plan.status == "success" and plan.success and plan.collision_free and plan.reached
    assert plan.path.shape[1] == 5 and plan.path.shape[0] > 10
    assert tuple(plan.path[0, :3]) == pytest.approx(scene.start)
    assert plan.distance_m == pytest.approx(
        np.hypot(np.diff(plan.path[:, 0]), np.diff(plan.path[:, 1])).sum())
    assert set(np.unique(plan.path[:, 4])) <= {-1.0, 1.0}
    assert pb.score(scene, plan.path)["success"]
    # The same path turned by 0.3 rad misses the target heading: the evaluator says no.
    moved = pb.score(scene, plan.path + np.array([0.0, 0.0, 0.3, 0.0, 0.0]))
    assert not moved["success"]
    assert json.loads(plan.to_json())["path"][0]["x"] == plan.path[0, 0]


@pytest.mark.parametrize("planner, preset", [("hybrid_astar", None), ("primitive_astar", None),
                                             ("rl", "greedy"), ("rl", "shielded"),
                                             ("rl", "shielded_shot"), ("rl", "retry")])
def test_every_planner_runs(scenario_dir, planner, preset):
    scene = pb.load_scenes(scenario_dir / "angled_slot.json")[0]
    plan = pb.plan(scene, planner, preset=preset, time_budget_s=5.0)
    assert plan.planner == planner
    assert plan.status in {"success", "no_path", "timeout"}
    # Success is always the evaluator's verdict, never the planner's claim alone.
    assert plan.success == (plan.status == "success" and plan.reached and plan.collision_free)


def test_render_svg_with_a_plan(scenario_dir):
    scene = pb.load_scenes(scenario_dir / "angled_slot.json")[0]
    plan = pb.plan(scene)
    svg = pb.render_svg(scene, plan, title="angled", footprints_every_m=2.0)
    assert svg.count("<svg") == 1 and "angled" in svg
    assert len(svg) > len(pb.render_svg(scene))


@pytest.mark.parametrize("planner, preset, only", [("hybrid_astar", None, FAST_SCENES),
                                                   ("rl", "greedy", None)])
def test_evaluate_writes_parkbench_evals_json(scenario_dir, bin_dir, tmp_path, planner, preset,
                                              only):
    tool = bin_dir / "parkbench_eval"
    if not tool.exists():
        pytest.skip(f"{tool} not built")
    cli_json = tmp_path / "cli.json"
    command = [str(tool), "--planner", planner, "--scenarios", str(scenario_dir),
               "--json", str(cli_json)]
    if preset:
        command += ["--preset", preset]
    if only:
        command += ["--only", ",".join(only)]
    subprocess.run(command, check=True, capture_output=True, cwd=scenario_dir.parent)
    scenes = [s for s in pb.load_scenes(scenario_dir) if only is None or s.name in only]
    py_json = tmp_path / "py.json"
    report = pb.evaluate(scenes, planner, preset=preset, json_path=py_json,
                         csv_path=tmp_path / "py.csv")
    cli = json.loads(cli_json.read_text())
    assert without_times(report) == without_times(cli)
    assert json.loads(py_json.read_text()) == report
    assert (tmp_path / "py.csv").read_text().startswith("scenario,success,status")
    if planner == "rl":
        assert report["chunking"].startswith("✓ (h = ")  # the shipped policy's columns


def test_rl_search_parks_with_the_shipped_policy_and_the_evaluator_agrees(scenario_dir):
    for name in FAST_SCENES:
        scene = pb.load_scenes(scenario_dir / f"{name}.json")[0]
        plan = pb.plan(scene, "rl_search", time_budget_s=5.0)
        assert plan.status == "success", name
        assert pb.score(scene, plan.path)["success"], name
        again = pb.plan(scene, "rl_search", time_budget_s=5.0)
        assert np.array_equal(again.path, plan.path), name  # deterministic
    with pytest.raises(ValueError, match="children"):
        pb.plan(scene, "rl_search", config={"children": 0})
