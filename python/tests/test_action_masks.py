"""ParkingEnv.action_masks(): sb3-contrib's mask for the next head, each chunk head in the state
the earlier heads reach, all allowed with the mask off, and bad prefixes refused."""
import numpy as np
import pytest

import parkbench as pb


def test_plain_env_gives_one_bool_per_primitive(scenario_dir):
    env = pb.ParkingEnv(scenario_dir)
    env.reset(seed=0)
    mask = env.action_masks()
    assert mask.dtype == np.bool_ and mask.shape == (8,)
    assert mask.any()
    assert "stuck" in pb.OUTCOMES


def test_masked_steps_never_crash(scenario_dir):
    env = pb.ParkingEnv(scenario_dir, chunking=4)
    rng = np.random.default_rng(3)
    env.reset(seed=1)
    for _ in range(200):
        action = []
        for head in range(4):
            allowed = np.flatnonzero(env.action_masks(action))
            action.append(int(rng.choice(allowed)) if allowed.size else 0)
        _, _, terminated, truncated, info = env.step(action)
        assert info["outcome"] not in ("collision", "out_of_bounds")
        if terminated or truncated:
            env.reset()


def test_off_allows_everything_and_bad_prefixes_are_refused(scenario_dir):
    env = pb.ParkingEnv(scenario_dir, config={"action_mask": "off"}, chunking=4)
    env.reset(seed=0)
    assert env.action_masks([1, 2]).all()
    with pytest.raises(ValueError, match="prefix"):
        env.action_masks([0, 0, 0, 0])
    with pytest.raises(ValueError, match="outside"):
        env.action_masks([9])
