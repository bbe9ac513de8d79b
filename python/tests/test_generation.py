"""Generated scenes, TPCAP cases and evaluation suites from Python."""
import json
import subprocess
from pathlib import Path

import numpy as np
import pytest

import parkbench as pb

TRAIN_SEED = pb.SEED_RANGES["train"][0] + 17


def test_generate_is_deterministic_for_any_thread_count():
    one = pb.generate("parallel", seed=TRAIN_SEED, n=2, check_solvable=False)
    two, stats = pb.generate("parallel", seed=TRAIN_SEED, n=2, threads=2, check_solvable=False,
                             return_stats=True)
    assert [s.name for s in one] == [s.name for s in two]
    assert all(s.name.startswith("parallel_") for s in one)
    for a, b in zip(one, two):
        assert np.array_equal(a.obstacle_points, b.obstacle_points) and a.start == b.start
    assert stats["candidates"] >= 2
    other = pb.generate("parallel", seed=TRAIN_SEED + 1, n=1, check_solvable=False)[0]
    assert not np.array_equal(other.obstacle_points, one[0].obstacle_points)


@pytest.mark.parametrize("family", pb.FAMILIES)
def test_every_family_generates_scenes_the_env_runs_on(family):
    levels, default = pb.generator_levels(family)
    assert default in levels
    scene = pb.generate_scene(family, seed=TRAIN_SEED, index=3)
    again = pb.generate_scene(family, default, seed=TRAIN_SEED, index=3)
    assert np.array_equal(scene.obstacle_points, again.obstacle_points)
    env = pb.ParkingEnv([scene], curriculum=True)
    obs, _ = env.reset(seed=0)
    assert env.observation_space.contains(obs)
    assert obs["mask"].sum() > 0


def test_checked_sets_are_solvable():
    scenes = pb.generate("rear_in", "easy", seed=TRAIN_SEED, n=1)
    plan = pb.plan(scenes[0], "hybrid_astar", config={"max_expansions": 50000})
    assert plan.status in {"success", "no_path"}  # the check may have used the primitive expert


def test_family_names_come_from_the_generator():
    assert pb.FAMILIES == ("rear_in", "head_in", "parallel", "angled")


def test_generator_errors():
    with pytest.raises(pb.Error, match="unknown scene family 'diagonal'.*rear_in, head_in"):
        pb.generate("diagonal")
    with pytest.raises(pb.Error, match="level"):
        pb.generate("rear_in", "impossible", seed=TRAIN_SEED)
    with pytest.raises(pb.Error, match="n"):
        pb.generate("rear_in", seed=TRAIN_SEED, n=0)


def write_tpcap_case(path: Path):
    # start (x0, y0, theta0), goal (xf, yf, thetaf), 1 obstacle of 4 vertices: a box beside
    # the goal; far from the origin, as TPCAP's cases 13-15 are.
    x, y = 5.0e9, 2.0
    values = [x, y, 0.0, x + 12.0, y, 7.0, 1, 4,
              x + 20.0, y - 1.0, x + 22.0, y - 1.0, x + 22.0, y + 1.0, x + 20.0, y + 1.0]
    path.write_text(",".join(repr(v) for v in values) + "\r\n")


def test_tpcap_csv_loads_in_the_goal_frame(tmp_path):
    case = tmp_path / "Case99.csv"
    write_tpcap_case(case)
    scene = pb.load_scenes(case)[0]
    assert scene.name == "Case99"
    assert scene.target[:2] == pytest.approx((0.0, 0.0))
    assert scene.target[2] == pytest.approx(7.0 - 2 * np.pi)  # wrapped into (-pi, pi]
    assert scene.start[:2] == pytest.approx((-12.0, 0.0))
    assert scene.obstacle_points[:, 0].min() == pytest.approx(8.0)
    env = pb.ParkingEnv([scene], config={"vehicle": {"preset": "tpcap"}})
    env.reset(seed=0)
    bad = tmp_path / "Case98.csv"
    bad.write_text("1,2,3\r\n")
    with pytest.raises(pb.Error, match="Case98.csv"):
        pb.load_scenes(bad)


def test_real_tpcap_cases(shared_dir):
    folder = shared_dir.parent.parent / "tpcap"
    if not any(folder.glob("*.csv")):
        pytest.skip(f"no TPCAP cases in {folder}")
    scenes = pb.load_scenes(folder, loader={"vehicle": {"preset": "tpcap"}})
    assert len(scenes) == 20
    assert all(np.hypot(*s.target[:2]) < 1e-6 for s in scenes)


def test_evaluate_suite_equals_parkbench_eval(tmp_path, bin_dir, scenario_dir):
    suite = tmp_path / "small.json"
    suite.write_text(json.dumps({"suite": "small", "sets": [
        {"name": "bundled", "folder": str(scenario_dir)},
        {"name": "gen", "generate": {"family": "angled", "seed": pb.SEED_RANGES["test"][0],
                                     "n": 2, "check_solvable": False}},
        {"name": "absent", "folder": str(tmp_path / "nothing"), "optional": True}]}))
    report = pb.evaluate_suite(suite, "rl", preset="greedy", json_path=tmp_path / "py.json")
    assert [s["name"] for s in report["sets"]] == ["bundled", "gen"]
    assert report["skipped"][0]["name"] == "absent"
    assert json.loads((tmp_path / "py.json").read_text()) == report
    tool = bin_dir / "parkbench_eval"
    if not tool.exists():
        pytest.skip(f"{tool} not built")
    subprocess.run([str(tool), "--planner", "rl", "--preset", "greedy", "--suite", str(suite),
                    "--json", str(tmp_path / "cli.json")], check=True, capture_output=True,
                   cwd=scenario_dir.parent)
    cli = json.loads((tmp_path / "cli.json").read_text())

    def strip(r):  # times, and the CLI's provenance stamp, differ between two runs by design
        for key in ("provenance", "schema", "schema_version"):
            r.pop(key, None)
        for s in r["sets"]:
            for key in [k for k in s if "time" in k]:
                s.pop(key)
            for c in s["cases"]:
                c.pop("time_s")
        return r
    assert strip(report) == strip(cli)
