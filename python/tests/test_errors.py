"""Bad input raises a Python exception with a clear message, never a crash or a clamp."""
import numpy as np
import pytest

import parkbench as pb


@pytest.fixture()
def env(scenario_dir):
    e = pb.ParkingEnv(scenario_dir)
    e.reset(seed=0)
    return e


@pytest.mark.parametrize("action, message", [
    (8, r"action = 8 is out of range \[0, 8\)"),
    (-1, r"action = -1 is out of range \[0, 8\)"),
    (2**70, r"is out of range \[0, 8\)"),
    (np.int64(100), r"action = 100 is out of range \[0, 8\)"),
    (np.uint64(2**63 + 5), r"is out of range \[0, 8\)"),
    (1.0, r"expected an integer dtype, got float64"),
    (np.float32(2), r"expected an integer dtype, got float32"),
    (True, r"expected an integer, got bool"),
    (None, r"got None"),
    ("1", r"expected an integer dtype"),
    (np.array([1, 2]), r"expected shape \(\) or a scalar, got \(2,\)"),
    (np.array([3]), r"expected shape \(\) or a scalar, got \(1,\)"),
    ([3], r"expected shape \(\) or a scalar, got \(1,\)"),
    (np.zeros((1, 1), np.int64), r"got \(1, 1\)"),
    (np.zeros((1, 1, 1), np.int64), r"got \(1, 1, 1\)"),
])
def test_wrong_action_raises_value_error(env, action, message):
    with pytest.raises(ValueError, match=message):
        env.step(action)
    env.step(1)  # the env is still usable


def test_accepted_action_forms(env):
    for action in (3, np.int64(3), np.int32(3), np.uint8(3), np.array(3), np.array(3, np.int8)):
        env.step(action)


def candidate_actions(shape):
    """Actions of many forms around `shape` (the space's), in range or not."""
    zeros = np.zeros(shape, np.int64)
    out = [0, 7, 8, -1, True, None, 1.0, "1", np.int64(2), np.uint64(2**63), np.array(3),
           zeros, zeros.astype(np.int8), zeros.astype(np.uint64), zeros.astype(np.float32),
           zeros + 8, zeros.tolist(), zeros[None], zeros.reshape(-1), zeros.reshape(1, -1),
           np.zeros((1,), np.int64), np.zeros((1, 1), np.int64), np.zeros((2,) + shape, np.int64)]
    if zeros.ndim:
        out.append(np.zeros(shape[:-1] + (2 * shape[-1],), np.int64)[..., ::2])  # strided
    return out


@pytest.mark.parametrize("kwargs, batch", [({}, None), ({"chunking": 4}, None), ({}, 3),
                                           ({"chunking": 4}, 3), ({}, 1), ({"chunking": 2}, 1)])
def test_step_accepts_exactly_what_the_action_space_contains(scenario_dir, kwargs, batch):
    env = (pb.ParkingEnv(scenario_dir, **kwargs) if batch is None
           else pb.VectorEnv(scenario_dir, batch, **kwargs))
    env.reset(seed=0)
    for action in candidate_actions(env.action_space.shape):
        contained = env.action_space.contains(action)
        try:
            *_, terminated, truncated, _ = env.step(action)
            stepped = True
        except ValueError:
            stepped = False
        assert stepped == contained, (action, contained)
        if batch is None and stepped and (terminated or truncated):
            env.reset()


def test_chunked_action_shape_and_range(scenario_dir):
    env = pb.ParkingEnv(scenario_dir, chunking=4)
    env.reset(seed=0)
    with pytest.raises(ValueError, match=r"expected an integer array of shape \(4,\), got a scalar"):
        env.step(1)
    with pytest.raises(ValueError, match=r"expected shape \(4,\), got \(3,\)"):
        env.step(np.array([1, 2, 3]))
    with pytest.raises(ValueError, match=r"action\[2\] = 9 is out of range \[0, 8\)"):
        env.step(np.array([1, 2, 9, 3]))
    with pytest.raises(ValueError, match="integer dtype"):
        env.step(np.array([1.0, 2.0, 3.0, 4.0]))
    env.step([1, 2, 3, 4])
    with pytest.raises(ValueError, match=r"expected shape \(4,\), got \(1, 4\)"):
        env.step(np.zeros((1, 4), np.int64))


def test_vector_action_errors(scenario_dir):
    venv = pb.VectorEnv(scenario_dir, 3)
    with pytest.raises(RuntimeError, match=r"call reset\(\) before the first step\(\)"):
        venv.step(np.zeros(3, np.int64))
    venv.reset(seed=0)
    with pytest.raises(ValueError, match=r"expected shape \(3,\), got \(2,\)"):
        venv.step(np.zeros(2, np.int64))
    with pytest.raises(ValueError, match=r"action\[1\] = 8 is out of range"):
        venv.step(np.array([0, 8, 0]))
    with pytest.raises(ValueError, match="integer dtype"):
        venv.step(np.zeros(3))
    with pytest.raises(ValueError, match=r"expected shape \(3,\), got \(1, 3\)"):
        venv.step(np.zeros((1, 3), np.int64))
    with pytest.raises(ValueError, match="options are not supported"):
        venv.reset(options={"scenario_index": 0})
    venv.step(np.zeros(3, np.int32))


def test_step_before_reset_and_after_the_end(scenario_dir):
    env = pb.ParkingEnv(scenario_dir, config={"max_episode_steps": 3})
    with pytest.raises(RuntimeError, match=r"call reset\(\) before the first step\(\)"):
        env.step(0)
    env.reset(seed=0)
    for _ in range(3):
        *_, truncated, _ = env.step(6)
    assert truncated
    with pytest.raises(RuntimeError, match=r"the episode has ended .* call reset\(\) first"):
        env.step(6)
    env.reset()
    env.step(6)


def test_bad_config_names_the_key(scenario_dir, tmp_path):
    with pytest.raises(pb.Error, match="max_stear_deg") as e:
        pb.ParkingEnv(scenario_dir, config={"vehicle": {"max_stear_deg": 30}})
    assert isinstance(e.value, ValueError)
    with pytest.raises(pb.Error, match=r"max_episode_steps = 0"):
        pb.ParkingEnv(scenario_dir, config={"max_episode_steps": 0})
    bad = tmp_path / "env.json"
    bad.write_text('{"reward": {"goal": "high"}}')
    with pytest.raises(pb.Error, match=r"env.json: config key 'reward/goal': expected a finite number, got \"high\""):
        pb.ParkingEnv(scenario_dir, config=bad)
    with pytest.raises(pb.Error, match="not valid JSON"):
        pb.ParkingEnv(scenario_dir, config="{oops")
    with pytest.raises(pb.Error, match="horizon"):
        pb.ParkingEnv(scenario_dir, chunking=0)
    with pytest.raises(pb.Error, match="window_episodes"):
        pb.VectorEnv(scenario_dir, 2, curriculum={"window_episodes": -1})
    with pytest.raises(pb.Error, match="num_envs = 0"):
        pb.VectorEnv(scenario_dir, 0)
    with pytest.raises(RuntimeError, match="no curriculum"):
        pb.ParkingEnv(scenario_dir).set_curriculum_stage(2)


def test_bad_scenes_name_the_file(tmp_path):
    with pytest.raises(pb.Error, match="missing.json"):
        pb.ParkingEnv(tmp_path / "missing.json")
    broken = tmp_path / "broken.json"
    broken.write_text('{"Start": [0, 0]}')
    with pytest.raises(pb.Error, match="broken.json"):
        pb.load_scenes(broken)
    with pytest.raises(ValueError, match="the list is empty"):
        pb.ParkingEnv([])
    with pytest.raises(TypeError, match="expected a folder"):
        pb.ParkingEnv(42)


def test_unknown_planner_and_preset(scenario_dir):
    scene = pb.load_scenes(scenario_dir)[0]
    with pytest.raises(pb.Error, match=r"unknown planner 'a_star' \(known: hybrid_astar, "):
        pb.plan(scene, planner="a_star")
    with pytest.raises(pb.Error, match="config key 'preset'.*fastest"):
        pb.plan(scene, planner="hybrid_astar", preset="fastest")
    with pytest.raises(pb.Error, match="planner 'rl' config.*preset.*greedy"):
        pb.plan(scene, planner="rl", preset="fastest")
    with pytest.raises(pb.Error, match="xy_resolution"):
        pb.plan(scene, config={"xy_resolution": 1.0})
    with pytest.raises(pb.Error, match="nope.pbck"):
        pb.plan(scene, planner="rl", policy="nope.pbck")
    with pytest.raises(pb.Error, match="unknown planner"):
        pb.evaluate(scene, planner="a_star")
    with pytest.raises(pb.Error, match="unknown planner"):
        pb.planner_presets("a_star")


def test_score_of_an_empty_path_raises(scenario_dir):
    scene = pb.load_scenes(scenario_dir)[0]
    for empty in (np.zeros((0, 5)), np.zeros((0, 3)), []):
        with pytest.raises(ValueError, match=r"path: no poses .*score needs at least one"):
            pb.score(scene, empty)
    assert not pb.score(scene, np.array([[*scene.start, 0.0, 1.0]]))["reached"]
