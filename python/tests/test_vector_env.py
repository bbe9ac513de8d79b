"""VectorEnv: equal to N single envs stepped by hand, same-step auto-reset, batched arrays,
copies or zero-copy views, thread-count independence."""
import numpy as np
import pytest

import parkbench as pb


def single_env_streams(scenario_dir, n, seed, actions, **kwargs):
    """What N ParkingEnvs give when seeded as VectorEnv seeds them and auto-reset by hand."""
    envs = [pb.ParkingEnv(scenario_dir, **kwargs) for _ in range(n)]
    obs = [env.reset(seed=pb.derive_env_seed(seed, i))[0] for i, env in enumerate(envs)]
    out = []
    for step_actions in actions:
        row = []
        for i, env in enumerate(envs):
            o, r, te, tr, info = env.step(step_actions[i])
            final = None
            if te or tr:
                final = (o, info)
                o, _ = env.reset()
            row.append((o, r, te, tr, final))
        out.append(row)
    return obs, out


@pytest.mark.parametrize("kwargs", [{"config": {"max_episode_steps": 120}},
                                    {"config": {"max_episode_steps": 120}, "chunking": 4},
                                    {"curriculum": True, "promote": False}])
def test_vector_env_equals_n_single_envs(scenario_dir, kwargs):
    n, seed = 4, 21
    chunked = "chunking" in kwargs
    rng = np.random.default_rng(seed)
    actions = rng.integers(8, size=(300, n, 4) if chunked else (300, n))
    venv = pb.VectorEnv(scenario_dir, n, **kwargs)
    obs, _ = venv.reset(seed=seed)
    first, expected = single_env_streams(scenario_dir, n, seed, actions, **kwargs)
    for i in range(n):
        assert np.array_equal(obs["ego"][i], first[i]["ego"])
    ended = 0
    for t, row in enumerate(expected):
        obs, rewards, terminated, truncated, infos = venv.step(actions[t])
        for i, (o, r, te, tr, final) in enumerate(row):
            for key in ("ego", "points", "mask"):
                assert np.array_equal(obs[key][i], o[key]), (t, i, key)
            assert rewards[i] == r and terminated[i] == te and truncated[i] == tr
            assert infos["_final_obs"][i] == (final is not None)
            if final is not None:
                ended += 1
                f_obs, f_info = final
                assert np.array_equal(infos["final_obs"]["points"][i], f_obs["points"])
                assert pb.OUTCOMES[infos["final_info"]["outcome"][i]] == f_info["outcome"]
                assert infos["final_info"]["steps"][i] == f_info["steps"]
                assert infos["final_info"]["is_success"][i] == f_info["is_success"]
    assert ended > 0  # auto-resets happened
    assert venv.episodes == ended


def test_batched_shapes_dtypes_and_spaces(scenario_dir):
    venv = pb.VectorEnv(scenario_dir, 5, chunking=2)
    assert venv.num_envs == 5
    assert venv.single_action_space.nvec.tolist() == [8, 8]
    assert venv.action_space.shape == (5, 2)
    assert venv.observation_space["points"].shape == (5, 64, 2)
    obs, infos = venv.reset(seed=0)
    assert venv.observation_space.contains(obs)
    obs, rewards, terminated, truncated, infos = venv.step(venv.action_space.sample())
    assert venv.observation_space.contains(obs)
    assert rewards.dtype == np.float64 and rewards.shape == (5,)
    assert terminated.dtype == np.bool_ and truncated.dtype == np.bool_
    assert infos["steps"].tolist() == [2] * 5
    assert infos["primitive_steps"].dtype == np.int32
    assert venv.env_steps == 10


def test_episode_statistics_in_final_info(scenario_dir):
    venv = pb.VectorEnv(scenario_dir, 3, curriculum=True, promote=False)
    venv.reset(seed=4)
    returns = np.zeros(3)
    rng = np.random.default_rng(4)
    checked = 0
    for _ in range(400):
        _, rewards, terminated, truncated, infos = venv.step(rng.integers(8, size=3))
        returns += rewards
        for i in np.flatnonzero(infos["_final_info"]):
            assert infos["final_info"]["episode_return"][i] == pytest.approx(returns[i])
            assert infos["final_info"]["episode_length"][i] == infos["final_info"]["steps"][i]
            returns[i] = 0.0
            checked += 1
    assert checked > 0


def test_copy_false_returns_views_copy_true_fresh_arrays(scenario_dir):
    views = pb.VectorEnv(scenario_dir, 2, copy=False)
    obs0, _ = views.reset(seed=1)
    obs1, r1, *_ = views.step(np.array([1, 1]))
    obs2, r2, *_ = views.step(np.array([1, 1]))
    assert obs1["ego"] is obs2["ego"] and r1 is r2
    assert not r1.flags.writeable  # a view of the C++ buffer
    copies = pb.VectorEnv(scenario_dir, 2)
    copies.reset(seed=1)
    c1, q1, *_ = copies.step(np.array([1, 1]))
    c2, q2, *_ = copies.step(np.array([1, 1]))
    assert c1["ego"] is not c2["ego"] and not np.array_equal(c1["ego"], c2["ego"])
    assert np.array_equal(c2["ego"], obs2["ego"]) and np.array_equal(q2, r2)
    del views  # the views outlive the env
    assert np.array_equal(r1, q2)


@pytest.mark.parametrize("threads", [2, 3])
def test_thread_count_does_not_change_results(scenario_dir, threads):
    def run(num_threads):
        venv = pb.VectorEnv(scenario_dir, 6, num_threads=num_threads)
        venv.reset(seed=77)
        rng = np.random.default_rng(77)
        out = []
        for _ in range(200):
            obs, rewards, terminated, truncated, _ = venv.step(rng.integers(8, size=6))
            out.append((obs["points"].copy(), rewards.copy(), terminated | truncated))
        return out
    for a, b in zip(run(1), run(threads)):
        for x, y in zip(a, b):
            assert np.array_equal(x, y)


def test_observe_false(scenario_dir):
    fast = pb.VectorEnv(scenario_dir, 4, observe=False)
    full = pb.VectorEnv(scenario_dir, 4)
    fast.reset(seed=2)
    full.reset(seed=2)
    rng = np.random.default_rng(2)
    for _ in range(300):
        a = rng.integers(8, size=4)
        f, g = fast.step(a), full.step(a)
        assert f[0] is None
        for x, y in zip(f[1:4], g[1:4]):
            assert np.array_equal(x, y)
        assert np.array_equal(f[4]["final_obs"]["points"][f[4]["_final_obs"]],
                              g[4]["final_obs"]["points"][g[4]["_final_obs"]])


def test_vector_render(scenario_dir):
    venv = pb.VectorEnv(scenario_dir, 2)
    venv.reset(seed=0)
    venv.step(np.array([1, 4]))
    assert "env 1" in venv.render(1)
    with pytest.raises(IndexError, match="env index 2"):
        venv.render(2)
    assert pb.VectorEnv(scenario_dir, 2, render_mode=None).render() is None
    image = pb.VectorEnv(scenario_dir, 2, render_mode="rgb_array")
    image.reset(seed=0)
    assert image.render(1).dtype == np.uint8 and image.render(1).shape[2] == 3
    with pytest.raises(ValueError, match="render_mode: 'png' is not one of None, 'svg', 'rgb_array'"):
        pb.VectorEnv(scenario_dir, 2, render_mode="png")
