"""parkbench.sb3.VecEnv against Stable-Baselines3's VecEnv contract (SB3 2.x), without SB3
(not packaged here): the method signatures, reset() -> obs, step_async / step_wait with
dones, terminal_observation and TimeLimit.truncated as DummyVecEnv gives them, seeding,
get_attr / set_attr / env_method / env_is_wrapped; and, with a stand-in stable_baselines3
package, that the adapter derives from SB3's VecEnv."""
import inspect
import os
import subprocess
import sys

import numpy as np
import pytest

import parkbench as pb
from parkbench.sb3 import VecEnv

# SB3 2.x's VecEnv methods and their parameters (stable_baselines3/common/vec_env/base_vec_env.py).
SB3_METHODS = {
    "reset": [],
    "step_async": ["actions"],
    "step_wait": [],
    "step": ["actions"],
    "close": [],
    "get_attr": ["attr_name", "indices"],
    "set_attr": ["attr_name", "value", "indices"],
    "env_method": ["method_name", "method_args", "indices", "method_kwargs"],
    "env_is_wrapped": ["wrapper_class", "indices"],
    "seed": ["seed"],
    "set_options": ["options"],
    "render": ["mode"],
    "get_images": [],
    "getattr_depth_check": ["name", "already_found"],
}


def test_the_interface_has_sb3s_methods_and_attributes(scenario_dir):
    for name, params in SB3_METHODS.items():
        signature = inspect.signature(getattr(VecEnv, name))
        assert list(signature.parameters)[1:] == params, (name, signature)
    env = VecEnv(scenario_dir, 3, chunking=2)
    assert env.num_envs == 3
    assert env.observation_space == env.venv.single_observation_space
    assert env.action_space.nvec.tolist() == [8, 8]
    assert env.render_mode == "svg" and env.metadata["render_modes"] == ["svg", "rgb_array"]
    assert env.reset_infos == [{}, {}, {}] and env.unwrapped is env
    assert env.getattr_depth_check("num_envs", True).endswith("sb3.VecEnv")
    assert env.getattr_depth_check("num_envs", False) is None


def single_envs(scenario_dir, n, seed, **kwargs):
    envs = [pb.ParkingEnv(scenario_dir, **kwargs) for _ in range(n)]
    return envs, [env.reset(seed=pb.derive_env_seed(seed, i)) for i, env in enumerate(envs)]


def test_steps_as_dummy_vec_env_over_n_parking_envs(scenario_dir):
    """What DummyVecEnv([ParkingEnv ...]) would return, entry for entry."""
    n, seed = 3, 9
    kwargs = {"config": {"max_episode_steps": 40}}
    env = VecEnv(scenario_dir, n, **kwargs)
    assert env.seed(seed) == [pb.derive_env_seed(seed, i) for i in range(n)]
    obs = env.reset()
    assert isinstance(obs, dict) and obs["ego"].shape == (n, 6)
    singles, first = single_envs(scenario_dir, n, seed, **kwargs)
    for i in range(n):
        assert np.array_equal(obs["points"][i], first[i][0]["points"])
        assert env.reset_infos[i] == first[i][1]
    rng = np.random.default_rng(9)
    returns, ends, truncations = np.zeros(n), 0, 0
    for _ in range(200):
        actions = rng.integers(8, size=n)
        env.step_async(actions)
        obs, rewards, dones, infos = env.step_wait()
        assert rewards.dtype == np.float32 and dones.dtype == np.bool_
        assert isinstance(infos, list) and len(infos) == n
        for i, single in enumerate(singles):
            o, r, te, tr, info = single.step(int(actions[i]))
            returns[i] += r
            assert rewards[i] == np.float32(r) and dones[i] == (te or tr)
            assert infos[i]["TimeLimit.truncated"] == (tr and not te)
            assert infos[i]["outcome"] == info["outcome"] and infos[i]["steps"] == info["steps"]
            if te or tr:
                ends += 1
                truncations += tr
                terminal = infos[i]["terminal_observation"]
                for key in o:
                    assert np.array_equal(terminal[key], o[key]), key
                assert infos[i]["episode"]["r"] == pytest.approx(returns[i])
                assert infos[i]["episode"]["l"] == info["steps"]
                o, reset_info = single.reset()
                assert env.reset_infos[i] == reset_info
                returns[i] = 0.0
            else:
                assert "terminal_observation" not in infos[i]
            assert np.array_equal(obs["ego"][i], o["ego"])
    assert ends > 0 and truncations > 0


def test_seed_then_reset_repeats_and_reset_returns_obs_only(scenario_dir):
    env = VecEnv(scenario_dir, 4, curriculum=True)
    env.seed(5)
    a = env.reset()
    env.seed(5)
    b = env.reset()
    same = pb.VectorEnv(scenario_dir, 4, curriculum=True).reset(seed=5)[0]
    for key in a:
        assert np.array_equal(a[key], b[key]) and np.array_equal(a[key], same[key])
    np.random.seed(0)  # seed() without an argument draws from NumPy's global generator
    first = env.seed()
    np.random.seed(0)
    assert env.seed() == first
    with pytest.raises(ValueError, match=r"seed = -1 is out of range"):
        env.seed(-1)


def test_attributes_methods_and_wrappers(scenario_dir):
    env = VecEnv(scenario_dir, 3, curriculum=True)
    env.reset()
    assert env.get_attr("render_mode") == ["svg"] * 3
    assert env.get_attr("action_space", indices=[0]) == [env.action_space]
    assert env.get_attr("curriculum_stage", indices=2) == [1]
    env.set_attr("curriculum_stage", 3)
    assert env.get_attr("curriculum_stage") == [3, 3, 3]
    with pytest.raises(ValueError, match="shared by all envs"):
        env.set_attr("curriculum_stage", 2, indices=[0])
    with pytest.raises(AttributeError, match="no attribute 'nope'"):
        env.get_attr("nope")
    svg = env.env_method("render", indices=1)
    assert len(svg) == 1 and "env 1" in svg[0]
    env.env_method("set_curriculum_stage", 2)
    assert env.get_attr("curriculum_stage") == [2, 2, 2]
    with pytest.raises(TypeError, match="not a method"):
        env.env_method("render_mode")
    assert env.env_is_wrapped(object) == [False] * 3
    assert env.env_is_wrapped(object, indices=[1]) == [False]
    images = env.get_images()
    assert len(images) == 3 and all(i.dtype == np.uint8 and i.shape[2] == 3 for i in images)
    assert "<svg" in env.render() and np.array_equal(env.render("rgb_array"), images[0])
    env.set_options(None)
    with pytest.raises(ValueError, match="takes no options"):
        env.set_options({"scenario_index": 0})


def test_bad_use_raises(scenario_dir):
    with pytest.raises(TypeError, match="always returns fresh arrays"):
        VecEnv(scenario_dir, 2, copy=False)
    env = VecEnv(scenario_dir, 2)
    with pytest.raises(RuntimeError, match=r"call step_async\(actions\) first"):
        env.step_wait()
    env.reset()
    with pytest.raises(ValueError, match=r"expected shape \(2,\), got \(3,\)"):
        env.step(np.zeros(3, np.int64))
    env.step(np.zeros(2, np.int64))
    env.close()
    with pytest.raises(RuntimeError, match="the env is closed"):
        env.step(np.zeros(2, np.int64))


def test_derives_from_sb3s_vec_env_when_importable(tmp_path, scenario_dir):
    package = tmp_path / "stable_baselines3" / "common" / "vec_env"
    package.mkdir(parents=True)
    for folder in (tmp_path / "stable_baselines3", tmp_path / "stable_baselines3" / "common"):
        (folder / "__init__.py").write_text("")
    # SB3's VecEnv is an ABC: instantiating the adapter fails if one abstract method is missing.
    abstract = ("reset", "step_async", "step_wait", "close", "get_attr", "set_attr", "env_method",
                "env_is_wrapped")
    (package / "__init__.py").write_text(
        "import abc\nclass VecEnv(abc.ABC):\n" + "".join(
            f"    @abc.abstractmethod\n    def {name}(self, *args, **kwargs): ...\n"
            for name in abstract))
    code = ("import stable_baselines3.common.vec_env as v, parkbench.sb3 as s\n"
            "assert s.HAVE_SB3 and issubclass(s.VecEnv, v.VecEnv)\n"
            f"e = s.VecEnv({str(scenario_dir)!r}, 2)\n"
            "assert isinstance(e, v.VecEnv) and e.reset()['ego'].shape == (2, 6)\n"
            "print('ok')\n")
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(tmp_path)] + [p for p in sys.path if p])
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True,
                         timeout=120)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "ok"
