"""Seeding as Gymnasium's: unseeded envs draw their seed from the OS (so they differ), seeded
ones repeat bit for bit, and a VectorEnv seeded s equals N ParkingEnvs seeded
derive_env_seed(s, i). Bad seeds raise errors that name the seed."""
import numpy as np
import pytest

import parkbench as pb


def start_errors(infos_or_info):
    return np.atleast_1d(infos_or_info["position_error_m"]).tolist()


def test_derive_env_seed_is_the_documented_hash():
    # Pinned: seeded VectorEnv runs depend on these values (splitmix64 of (seed, index)).
    assert [pb.derive_env_seed(0, i) for i in range(3)] == DERIVED_0
    assert pb.derive_env_seed(21, 3) == DERIVED_21_3
    assert pb.derive_env_seed(np.int64(21), np.int32(3)) == DERIVED_21_3


def start_streams(env, resets=6):
    """Per env, the start errors of its first `resets` episodes (one value per env and reset).
    A curriculum start takes one of a few dozen values, so one episode alone may repeat by
    chance; six in a row from two independent streams almost never do."""
    rows = [start_errors(env.reset()[1]) for _ in range(resets)]
    return [tuple(column) for column in zip(*rows)]


def test_unseeded_parking_envs_differ(scenario_dir):
    streams = [start_streams(pb.ParkingEnv(scenario_dir, curriculum=True))[0] for _ in range(4)]
    assert len(set(streams)) == 4, streams
    seeded = []
    for _ in range(2):
        env = pb.ParkingEnv(scenario_dir, curriculum=True)
        env.reset(seed=0)
        seeded.append(start_streams(env)[0])
    assert seeded[0] == seeded[1]


def test_unseeded_reset_draws_a_seed_and_then_continues_the_stream(scenario_dir):
    env = pb.ParkingEnv(scenario_dir, curriculum=True)
    first, _ = env.reset()
    second, _ = env.reset()
    drawn = env.np_random_seed
    assert 0 <= drawn < 2**64
    again = pb.ParkingEnv(scenario_dir, curriculum=True)
    a, _ = again.reset(seed=drawn)
    b, _ = again.reset()
    assert np.array_equal(a["ego"], first["ego"]) and np.array_equal(b["ego"], second["ego"])
    # The stream goes on: later resets differ. Two resets alone may meet the same start (5
    # scenes, early curriculum stages), so ten are drawn; all ten alike would be a stuck stream.
    later = [env.reset()[0]["ego"] for _ in range(10)]
    assert any(not np.array_equal(later[0], other) for other in later[1:])
    assert again.np_random_seed == drawn
    assert isinstance(env.np_random, np.random.Generator)
    assert env.np_random.integers(2**32) == again.np_random.integers(2**32)


def test_np_random_follows_the_seed(scenario_dir):
    env = pb.ParkingEnv(scenario_dir)
    env.reset(seed=3)
    assert env.np_random_seed == 3
    x = env.np_random.random(4)
    expected = np.random.Generator(np.random.PCG64(np.random.SeedSequence(3))).random(4)
    assert np.array_equal(x, expected)  # gymnasium.utils.seeding.np_random(3)'s generator


def test_unseeded_vector_env_rows_differ(scenario_dir):
    venv = pb.VectorEnv(scenario_dir, 8, curriculum=True)
    streams = start_streams(venv)
    assert len(set(streams)) == 8, streams
    other = start_streams(pb.VectorEnv(scenario_dir, 8, curriculum=True))
    assert not set(streams) & set(other)


def test_unseeded_vector_env_is_its_drawn_seed(scenario_dir):
    n = 4
    venv = pb.VectorEnv(scenario_dir, n, curriculum=True, chunking=4)
    obs, _ = venv.reset()
    s = venv.np_random_seed
    again = pb.VectorEnv(scenario_dir, n, curriculum=True, chunking=4)
    same, _ = again.reset(seed=s)
    for key in obs:
        assert np.array_equal(obs[key], same[key])
    # A later unseeded reset continues every env's stream (no new draw from the OS).
    later, _ = venv.reset()
    later_again, _ = again.reset()
    assert np.array_equal(later["ego"], later_again["ego"])
    assert venv.np_random_seed == s


def test_n_single_envs_equal_one_vector_env_seeded_s(scenario_dir):
    n, s = 3, 2**63 + 11  # a seed past int64 too
    kwargs = {"curriculum": True, "promote": False, "chunking": 2}
    venv = pb.VectorEnv(scenario_dir, n, **kwargs)
    envs = [pb.ParkingEnv(scenario_dir, **kwargs) for _ in range(n)]
    obs, _ = venv.reset(seed=s)
    singles = [env.reset(seed=pb.derive_env_seed(s, i))[0] for i, env in enumerate(envs)]
    rng = np.random.default_rng(5)
    ended = 0
    for _ in range(150):
        for i in range(n):
            for key in obs:
                assert np.array_equal(obs[key][i], singles[i][key]), key
        actions = rng.integers(8, size=(n, 2))
        obs, rewards, terminated, truncated, _ = venv.step(actions)
        for i, env in enumerate(envs):
            o, r, te, tr, _ = env.step(actions[i])
            assert (rewards[i], terminated[i], truncated[i]) == (r, te, tr)
            if te or tr:
                o, _ = env.reset()
                ended += 1
            singles[i] = o
    assert ended > 0


@pytest.mark.parametrize("seed, error, message", [
    (-1, ValueError, r"seed = -1 is out of range \[0, 2\*\*64\)"),
    (2**64, ValueError, r"seed = 18446744073709551616 is out of range"),
    (5.0, TypeError, r"seed: expected an int or None, got float"),
    ("5", TypeError, r"seed: expected an int or None, got str"),
    (True, TypeError, r"seed: expected an int or None, got bool"),
])
def test_bad_seeds_name_the_seed(scenario_dir, seed, error, message):
    env = pb.ParkingEnv(scenario_dir)
    with pytest.raises(error, match=message):
        env.reset(seed=seed)
    venv = pb.VectorEnv(scenario_dir, 2)
    with pytest.raises(error, match=message):
        venv.reset(seed=seed)
    env.reset(seed=np.uint64(2**64 - 1))  # the largest seed works


def test_other_seed_arguments_name_the_seed(scenario_dir):
    with pytest.raises(TypeError, match="got a sequence of per-env seeds"):
        pb.VectorEnv(scenario_dir, 2).reset(seed=[1, 2])
    with pytest.raises(ValueError, match=r"seed = -5 is out of range"):
        pb.generate("rear_in", seed=-5)
    with pytest.raises(ValueError, match=r"seed = -1 is out of range"):
        pb.generate_scene("rear_in", seed=-1)
    with pytest.raises(ValueError, match=r"seed = -1 is out of range"):
        pb.derive_env_seed(-1, 0)


# derive_env_seed(0, 0..2) and derive_env_seed(21, 3), as VectorEnv.reset(seed) has used them.
DERIVED_0 = [17393240832000593394, 1608702970740390539, 3655160976064435703]
DERIVED_21_3 = 9545083723015895265
