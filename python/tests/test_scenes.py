"""Scenes from files, folders and lists; their fields; JSON round trips."""
import numpy as np
import pytest

import parkbench as pb


def test_load_folder_file_and_list(scenario_dir):
    scenes = pb.load_scenes(scenario_dir)
    assert [s.name for s in scenes] == sorted(p.stem for p in scenario_dir.glob("*.json"))
    one = pb.load_scenes(scenario_dir / "tight_corner.json")
    assert len(one) == 1 and one[0].name == "tight_corner"
    mixed = pb.load_scenes([scenario_dir / "tight_corner.json", scenes[0], str(scenario_dir)])
    assert len(mixed) == 2 + len(scenes)


def test_scene_fields(scenario_dir):
    scene = pb.load_scenes(scenario_dir / "tight_corner.json")[0]
    assert len(scene.start) == 3 and len(scene.target) == 3
    assert scene.obstacle_points.shape[1] == 2 and scene.obstacle_points.shape[0] > 10
    assert all(p.shape[1] == 2 for p in scene.obstacles)
    assert scene.source_path.endswith("tight_corner.json")
    assert "tight_corner" in repr(scene)
    moved = scene.copy()
    moved.start = (1.0, 2.0, 0.5)
    assert moved.start == (1.0, 2.0, 0.5) and scene.start != moved.start
    with pytest.raises(ValueError, match="expected \\(x, y, heading_rad\\)"):
        moved.start = (1.0, 2.0)


def test_json_round_trip(scenario_dir, tmp_path):
    scene = pb.load_scenes(scenario_dir / "angled_slot.json")[0]
    again = pb.parse_scene(scene.to_json(), "round trip")
    assert again.start == scene.start and again.target == scene.target
    assert np.array_equal(again.obstacle_points, scene.obstacle_points)
    scene.save(tmp_path / "copy.json")
    assert pb.load_scenes(tmp_path / "copy.json")[0].target == scene.target


def test_real_parkbench_scenes_load(shared_dir):
    scenes = pb.load_scenes(shared_dir)
    assert len(scenes) == 51
    env = pb.ParkingEnv(scenes)
    obs, info = env.reset(seed=0)
    assert env.observation_space.contains(obs)
