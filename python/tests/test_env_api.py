"""ParkingEnv against the Gymnasium API: the checks of gymnasium.utils.env_checker, written as
our own tests (gymnasium itself is not needed), plus seeding, chunking, curriculum, options."""
import numpy as np
import pytest

import parkbench as pb


@pytest.fixture()
def env(scenario_dir):
    return pb.ParkingEnv(scenario_dir)


def random_rollout(env, seed, steps, actions_seed=None):
    """Observations, rewards and flags of `steps` random steps with resets on episode ends."""
    rng = np.random.default_rng(seed if actions_seed is None else actions_seed)
    obs, info = env.reset(seed=seed)
    out = [obs, info]
    for _ in range(steps):
        obs, reward, terminated, truncated, info = env.step(int(rng.integers(8)))
        out += [obs, reward, terminated, truncated, info]
        if terminated or truncated:
            out += list(env.reset())
    return out


def test_outcome_names():
    assert pb.OUTCOMES == ("running", "goal", "collision", "out_of_bounds", "truncated", "stuck")


def assert_same(a, b):
    assert len(a) == len(b)
    for x, y in zip(a, b):
        if isinstance(x, dict):
            assert x.keys() == y.keys()
            for k in x:
                assert np.array_equal(x[k], y[k]), k
        else:
            assert x == y


def test_spaces(env):
    assert isinstance(env.action_space, pb.envs._spaces.Discrete)
    assert env.action_space.n == 8
    space = env.observation_space
    assert set(space.keys()) == {"ego", "points", "mask"}
    assert space["ego"].shape == (6,) and space["ego"].dtype == np.float32
    assert space["points"].shape == (64, 2) and space["mask"].shape == (64,)
    assert env.metadata["render_modes"] == ["svg", "rgb_array"]


def test_reset_and_step_return_gymnasium_tuples(env):
    obs, info = env.reset(seed=0)
    assert env.observation_space.contains(obs)
    assert isinstance(info, dict)
    result = env.step(env.action_space.sample())
    assert len(result) == 5
    obs, reward, terminated, truncated, info = result
    assert env.observation_space.contains(obs)
    assert isinstance(reward, float)
    assert isinstance(terminated, bool) and isinstance(truncated, bool)
    assert {"outcome", "is_success", "steps", "path_length_m", "pivots"} <= info.keys()
    assert info["steps"] == 1


def test_observations_stay_in_the_space_over_random_rollouts(env):
    rng = np.random.default_rng(3)
    obs, _ = env.reset(seed=3)
    seen_points = 0
    for _ in range(3000):
        obs, _, terminated, truncated, _ = env.step(int(rng.integers(8)))
        assert env.observation_space.contains(obs), obs
        seen_points += int(obs["mask"].sum())
        if terminated or truncated:
            obs, _ = env.reset()
            assert env.observation_space.contains(obs)
    assert seen_points > 0  # the observation shows obstacles, not only padding


def test_same_seed_same_episode_other_seed_other(env, scenario_dir):
    a = random_rollout(env, 11, 600)
    b = random_rollout(pb.ParkingEnv(scenario_dir), 11, 600)
    assert_same(a, b)
    # Reseeding the same env gives the same stream again (the env checker's reset(seed) check).
    assert_same(random_rollout(env, 11, 600), a)
    starts = {pb.ParkingEnv(scenario_dir).reset(seed=s)[1]["scenario_index"] for s in range(20)}
    assert len(starts) > 1  # the seed draws the scene


def test_reset_without_seed_continues_the_stream(scenario_dir):
    env = pb.ParkingEnv(scenario_dir, curriculum=True)
    first, _ = env.reset(seed=5)
    second, _ = env.reset()
    again, _ = env.reset(seed=5)
    assert np.array_equal(first["ego"], again["ego"])
    assert not np.array_equal(first["ego"], second["ego"])


def test_observations_are_not_aliased(env):
    obs, _ = env.reset(seed=1)
    kept = {k: v.copy() for k, v in obs.items()}
    env.step(1)
    env.step(1)
    for k in obs:
        assert np.array_equal(obs[k], kept[k])


def test_reset_options(env):
    scene = env.scenes[3]
    obs, info = env.reset(seed=1, options={"scenario_index": 3})
    assert info["scenario_index"] == 3
    assert env.state[:3] == pytest.approx(scene.start)
    start = (scene.target[0] + 1.0, scene.target[1], scene.target[2])
    env.reset(options={"scenario_index": 3, "start": start, "start_steer_rad": 0.1})
    assert env.state == pytest.approx(start + (0.1,))
    with pytest.raises(ValueError, match="unknown key 'scenario'"):
        env.reset(options={"scenario": 1})
    with pytest.raises(pb.Error, match=r"scenario_index = 9: must be in \[0, 5\)"):
        env.reset(options={"scenario_index": 9})


def test_render_returns_the_episode_as_svg(env):
    env.reset(seed=2)
    for _ in range(20):
        env.step(4)
    svg = env.render()
    assert svg.lstrip().startswith("<svg") or svg.lstrip().startswith("<?xml")
    assert env.scene.name in svg and "step 20" in svg
    assert pb.ParkingEnv(env.scenes, render_mode=None).render() is None
    env.close()


def test_render_rgb_array_is_the_same_picture_in_pixels(scenario_dir):
    env = pb.ParkingEnv(scenario_dir, render_mode="rgb_array")
    env.reset(seed=2, options={"scenario_index": 0})
    for _ in range(20):
        env.step(1)
    image = env.render()
    assert image.dtype == np.uint8 and image.ndim == 3 and image.shape[2] == 3
    assert max(image.shape[:2]) == 600
    # White ground, the obstacles' red, the path's blue: each drawn somewhere.
    colours = {tuple(c) for c in image.reshape(-1, 3)[::7]}
    assert (255, 255, 255) in colours and (0xe4, 0x1a, 0x1c) in colours
    assert (0x1f, 0x4f, 0xd8) in colours
    assert np.array_equal(env.render(), image)  # the same episode, the same picture
    with pytest.raises(ValueError, match="render_mode: 'png' is not one of None, 'svg', 'rgb_array'"):
        pb.ParkingEnv(scenario_dir, render_mode="png")


def test_trajectory_and_state_follow_the_steps(env):
    env.reset(seed=4, options={"scenario_index": 0})
    for _ in range(10):
        env.step(1)  # straight forward, 0.08 m a step
    t = env.trajectory
    assert t.shape == (11, 5)
    assert np.allclose(np.hypot(np.diff(t[:, 0]), np.diff(t[:, 1])), 0.08)
    assert tuple(t[-1, :4]) == pytest.approx(env.state)


def test_chunking_sums_the_primitive_steps(scenario_dir):
    chunked = pb.ParkingEnv(scenario_dir, chunking=4)
    plain = pb.ParkingEnv(scenario_dir)
    assert chunked.action_space.nvec.tolist() == [8] * 4
    chunked.reset(seed=9, options={"scenario_index": 1})
    plain.reset(seed=9, options={"scenario_index": 1})
    rng = np.random.default_rng(9)
    for _ in range(30):
        action = rng.integers(8, size=4)
        obs, reward, terminated, truncated, info = chunked.step(action)
        total, ended = 0.0, False
        for a in action:
            p_obs, r, te, tr, p_info = plain.step(int(a))
            total += r
            if te or tr:
                ended = True
                break
        assert reward == pytest.approx(total, abs=1e-12)
        assert info["steps"] == p_info["steps"]
        assert np.array_equal(obs["ego"], p_obs["ego"])
        if ended:
            assert terminated or truncated
            break
    repeat = pb.ParkingEnv(scenario_dir, chunking={"horizon": 3, "mode": "repeat"})
    repeat.reset(seed=1)
    assert repeat.step(1)[4]["primitive_steps"] == 3


def test_curriculum_starts_and_step_limit(scenario_dir):
    env = pb.ParkingEnv(scenario_dir, curriculum=True, promote=False)
    assert env.curriculum_stage == 1
    obs, info = env.reset(seed=3)
    scene = env.scenes[info["scenario_index"]]
    # Stage 1 spawns 0.5 .. 1.5 m from the target (rear axle), not at the logged start.
    distance = np.hypot(env.state[0] - scene.target[0], env.state[1] - scene.target[1])
    assert 0.5 <= distance <= 1.5
    for k in range(200):  # steering at standstill until the stage's 100-step limit
        obs, reward, terminated, truncated, info = env.step(6 + k % 2)
        if terminated or truncated:
            break
    assert truncated and info["steps"] == 100 and info["outcome"] == "truncated"
    env.set_curriculum_stage(8)  # the logged starts
    env.reset(seed=3, options={"scenario_index": 0})
    assert env.state[:3] == pytest.approx(env.scenes[0].start)
    with pytest.raises(pb.Error, match="stage"):
        env.set_curriculum_stage(9)


def test_curriculum_promotes_by_its_rule(scenario_dir):
    # A window of 1 episode at threshold 0: every finished episode promotes.
    env = pb.ParkingEnv(scenario_dir, curriculum={"window_episodes": 1, "min_episodes_per_stage": 1,
                                                  "success_threshold": 0.0})
    env.reset(seed=1)
    while True:
        *_, terminated, truncated, _ = env.step(0)
        if terminated or truncated:
            break
    assert env.curriculum_stage == 2


def test_observe_false_skips_observations_but_not_the_dynamics(scenario_dir):
    fast = pb.ParkingEnv(scenario_dir, observe=False)
    full = pb.ParkingEnv(scenario_dir)
    fast.reset(seed=8)
    full.reset(seed=8)
    for k in range(400):
        a = (k * 7) % 8
        f, g = fast.step(a), full.step(a)
        assert f[1:] == g[1:]
        if f[2] or f[3]:
            assert np.array_equal(f[0]["points"], g[0]["points"])  # the end is observed
            fast.reset()
            full.reset()
        else:
            assert f[0] is None


@pytest.mark.skipif(not pb.HAVE_GYMNASIUM, reason="gymnasium is not installed")
def test_gymnasium_env_checker(scenario_dir):  # pragma: no cover - only with gymnasium
    import gymnasium
    from gymnasium.utils.env_checker import check_env

    env = pb.ParkingEnv(scenario_dir)
    assert isinstance(env, gymnasium.Env)
    check_env(env, skip_render_check=True)
