"""The Gymnasium-facing API, checked in a fresh interpreter: `python3 gym_api_checks.py MODE
SCENES`, MODE "fallback" (no gymnasium importable), "stand-in" (the minimal stand-in package
of test_gymnasium.py first on sys.path) or "real" (an installed gymnasium). Prints "ok"."""
import sys

import numpy as np

import parkbench as pb

mode, scenes = sys.argv[1], sys.argv[2]
assert pb.HAVE_GYMNASIUM == (mode != "fallback"), pb.HAVE_GYMNASIUM

env = pb.ParkingEnv(scenes)
venv = pb.VectorEnv(scenes, 3)
autoreset = None
if pb.HAVE_GYMNASIUM:
    import gymnasium

    assert isinstance(env, gymnasium.Env)
    assert isinstance(venv, gymnasium.vector.VectorEnv)
    assert isinstance(env.action_space, gymnasium.spaces.Discrete)
    assert isinstance(env.observation_space, gymnasium.spaces.Dict)
    autoreset = getattr(gymnasium.vector, "AutoresetMode", None)
    assert set(pb.ENV_IDS) <= set(gymnasium.registry)
    made = gymnasium.make("parkbench/ParkingChunked-v0")
    assert made.spec.id == "parkbench/ParkingChunked-v0", made.spec
    assert made.unwrapped.spec is made.spec
    assert made.action_space.shape == (4,)
    made.reset(seed=0)
    made.step(np.zeros(4, np.int64))
    if mode == "stand-in":  # the real make_vec's signature differs between versions
        vec = gymnasium.make_vec("parkbench/ParkingCurriculum-v0", num_envs=2,
                                 vectorization_mode="vector_entry_point")
        assert isinstance(vec, pb.VectorEnv) and vec.num_envs == 2 and vec.curriculum_stage == 1
    pb.register_envs()  # again: ids already there are left alone
if autoreset is not None:
    assert venv.metadata["autoreset_mode"] is autoreset.SAME_STEP
    assert pb.AutoresetMode is autoreset
else:
    assert venv.metadata["autoreset_mode"] is pb.AutoresetMode.SAME_STEP
    assert pb.AutoresetMode.SAME_STEP == "SameStep"

# Ids and specs without gymnasium.make.
e = pb.make("parkbench/Parking-v0")
assert e.spec.id == "parkbench/Parking-v0" and e.spec.kwargs["scenarios"] == pb.DEFAULT_SCENARIOS
assert len(e.scenes) == 5  # the bundled scenes
v = pb.make_vec("parkbench/ParkingCurriculum-v0", 2, curriculum_stage=3)
assert v.spec.id == "parkbench/ParkingCurriculum-v0" and v.single_action_space.shape == (4,)
assert v.curriculum_stage == 3
try:
    pb.make("parkbench/Nope-v0")
    raise AssertionError("unknown id accepted")
except ValueError as error:
    assert "unknown id 'parkbench/Nope-v0' (known: parkbench/Parking-v0" in str(error), error
assert env.spec is None and venv.spec is None  # built directly, not from an id
assert env.unwrapped is env and venv.unwrapped is venv

# np_random / np_random_seed.
env.reset(seed=3)
assert env.np_random_seed == 3 and isinstance(env.np_random, np.random.Generator)
venv.reset(seed=1)
assert venv.np_random_seed == 1

# The _key masks of the vector infos.
obs, rewards, terminated, truncated, infos = venv.step(np.zeros(3, np.int64))
for key in ("outcome", "is_success", "steps", "position_error_m", "scenario_index"):
    assert infos["_" + key].dtype == np.bool_ and infos["_" + key].all(), key
for key in ("outcome", "episode_return"):
    assert infos["final_info"]["_" + key].shape == (3,)

# call / get_attr / set_attr.
svgs = venv.call("render")
assert len(svgs) == 3 and all("<svg" in s for s in svgs)
assert venv.get_attr("action_space") == (venv.single_action_space,) * 3
assert venv.get_attr("render_mode") == ("svg",) * 3
v.set_attr("curriculum_stage", [2, 2])
assert v.get_attr("curriculum_stage") == (2, 2)
for bad, error in ((lambda: v.set_attr("curriculum_stage", [1, 2]), ValueError),
                   (lambda: venv.set_attr("render_mode", None), AttributeError),
                   (lambda: venv.get_attr("nope"), AttributeError)):
    try:
        bad()
        raise AssertionError("accepted")
    except error:
        pass

# close() and context-manager use: a closed env refuses to step.
with pb.ParkingEnv(scenes) as c:
    c.reset(seed=0)
    c.step(0)
with venv:
    pass
assert venv.closed
for closed in (lambda: c.step(0), lambda: venv.step(np.zeros(3, np.int64))):
    try:
        closed()
        raise AssertionError("a closed env stepped")
    except RuntimeError as error:
        assert "the env is closed" in str(error), error
c.close()  # twice is fine
print("ok")
